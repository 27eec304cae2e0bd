// The built-in teammate trackers (docs/thesis.md §4.4): the teammates as they broadcast themselves (raw), and
// the vision-corrected filters per teammate, a particle filter (vision_pf) or a Kalman filter
// (vision_kf), fed by the broadcasts and by the own unlabeled sightings assigned to identities,
// over the out-of-sequence lag buffer.
#include <algorithm>
#include <utility>

#include "base/assignment.hpp"
#include "estimators/builtin_components.hpp"
#include "estimators/lag_buffer.hpp"
#include "estimators/teammate_kf.hpp"
#include "estimators/teammate_pf.hpp"

namespace wmsim::builtin {
namespace {

class RawTeammates final : public TeammateTracker {
 public:
  // Its covariance: the assumed error of a teammate's own broadcast estimate.
  explicit RawTeammates(const ComponentContext& c)
      : mates_(static_cast<std::size_t>(c.setup.n_robots)),
        var_xy_(c.params.teammate_pf.broadcast_sigma_xy * c.params.teammate_pf.broadcast_sigma_xy),
        var_theta_(c.params.teammate_pf.broadcast_sigma_theta * c.params.teammate_pf.broadcast_sigma_theta) {}
  void message(const TeammateMessage& m) override {
    Mate& r = mates_[static_cast<std::size_t>(m.sender)];
    if (r.valid && m.stamp <= r.t) {
      ++stale_;
      return;
    }
    r = {m.pose, m.twist, m.stamp, true};
  }
  void sightings(const SensorFrame&, const Pose2&) override {}
  bool estimate(RobotId j, Pose2& pose, Twist2& twist, TimeNs& t, Covariance* cov) const override {
    const Mate& r = mates_[static_cast<std::size_t>(j)];
    pose = r.pose;
    twist = r.twist;
    t = r.t;
    if (cov) {
      *cov = {};
      cov->xx = cov->yy = var_xy_;
      cov->theta = var_theta_;
    }
    return r.valid;
  }
  void add_counters(Counters& c) const override { add_count(c, "teammate_stale_ignored", stale_); }

 private:
  // A teammate's own broadcast motion.
  struct Mate {
    Pose2 pose;
    Twist2 twist;
    TimeNs t = 0;
    bool valid = false;
  };
  std::vector<Mate> mates_;
  double var_xy_, var_theta_;
  std::uint64_t stale_ = 0;
};

// Own sightings assigned to identities by minimum total squared distance to their positions
// predicted to the frame's time (docs/thesis.md §4.4), a sighting farther than the gate from its
// identity left unused: what both vision-corrected trackers share.
class SightingAssignment {
 public:
  SightingAssignment(RobotId self, int n_robots, double gate) : self_(self), n_(n_robots), gate_sq_(gate * gate) {
    cost_.reserve(static_cast<std::size_t>(n_) * 16);
    sighting_to_mate_.reserve(16);
    identities_.reserve(static_cast<std::size_t>(n_));
    predicted_.reserve(static_cast<std::size_t>(n_));
  }

  // predicted(j, t, position) gives teammate j's position at t, false while it has none;
  // take(j, sighting index) feeds a kept pair to j's filter.
  template <class Predicted, class Take>
  void assign(const SensorFrame& f, const Pose2& self, Predicted&& predicted, Take&& take) {
    if (f.teammates.empty()) return;
    identities_.clear();
    predicted_.clear();
    for (int j = 0; j < n_; ++j) {
      if (j == self_) continue;
      Vec2 p;
      if (!predicted(j, f.t, p)) continue;
      identities_.push_back(j);
      predicted_.push_back(p);
    }
    const int rows = static_cast<int>(f.teammates.size()), cols = static_cast<int>(identities_.size());
    if (cols == 0) {
      unassigned_ += static_cast<std::uint64_t>(rows);
      return;
    }
    cost_.resize(static_cast<std::size_t>(rows) * cols);
    sighting_to_mate_.resize(static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r) {
      const Vec2 abs = to_parent(self, f.teammates[static_cast<std::size_t>(r)]);
      for (int c = 0; c < cols; ++c) {
        cost_[static_cast<std::size_t>(r) * cols + c] = norm_sq(abs - predicted_[static_cast<std::size_t>(c)]);
      }
    }
    solver_.solve(cost_.data(), rows, cols, sighting_to_mate_.data());
    for (int r = 0; r < rows; ++r) {
      const int c = sighting_to_mate_[static_cast<std::size_t>(r)];
      if (c < 0 || cost_[static_cast<std::size_t>(r) * cols + c] > gate_sq_) {
        ++unassigned_;
        continue;
      }
      ++assigned_;
      take(identities_[static_cast<std::size_t>(c)], r);
    }
  }

  void add_counters(Counters& c) const {
    add_count(c, "sightings_assigned", assigned_);
    add_count(c, "sightings_unassigned", unassigned_);
  }

 private:
  RobotId self_;
  int n_;
  double gate_sq_;
  AssignmentSolver solver_;
  std::vector<double> cost_;
  std::vector<int> sighting_to_mate_, identities_;
  std::vector<Vec2> predicted_;
  std::uint64_t assigned_ = 0, unassigned_ = 0;
};

// What both vision-corrected trackers are: a filter per teammate inside an out-of-sequence lag
// buffer, fed with the teammate's broadcasts and the own sightings assigned to it, and their
// counters. Filter supplies the State; Prepared, what a history keeps of a measurement, made by
// prepare(const Measurement&) once; apply(State&, const Prepared&, TimeNs); and
// position_at(const State&, TimeNs t, Vec2&) (the teammate's position at t, false while it has
// none).
template <class Filter>
class LaggedTeammates : public TeammateTracker {
 public:
  using State = typename Filter::State;
  using Measurement = TeammatePf::Measurement;
  using Stored = typename Filter::Prepared;          ///< what a history keeps of a measurement
  LaggedTeammates(const LaggedTeammates&) = delete;  // apply_ points into the object
  LaggedTeammates& operator=(const LaggedTeammates&) = delete;

  void message(const TeammateMessage& m) override {
    Measurement meas;
    meas.kind = Measurement::Kind::broadcast;
    meas.pose = m.pose;
    meas.twist = m.twist;
    buffers_[static_cast<std::size_t>(m.sender)].insert(m.stamp, filter_.prepare(meas), apply_);
  }

  // Own sightings are assigned to identities by minimum total squared distance to their
  // time-compensated estimates (docs/thesis.md §4.4), then fed to the identities' filters.
  void sightings(const SensorFrame& f, const Pose2& self) override {
    assignment_.assign(
        f, self,
        [&](int j, TimeNs t, Vec2& p) {
          return filter_.position_at(buffers_[static_cast<std::size_t>(j)].latest(), t, p);
        },
        [&](int j, int r) {
          Measurement meas;
          meas.kind = Measurement::Kind::sighting;
          meas.pose = self;
          meas.in_observer = f.teammates[static_cast<std::size_t>(r)];
          buffers_[static_cast<std::size_t>(j)].insert(f.t, filter_.prepare(meas), apply_);
        });
  }

  void add_counters(Counters& c) const override {
    for (const auto& b : buffers_) {
      add_count(c, "teammate_late_inserted", b.stats().late);
      add_count(c, "teammate_late_dropped", b.stats().dropped);
      add_count(c, "teammate_replayed", b.stats().replayed);
    }
    assignment_.add_counters(c);
  }

 protected:
  // `slot`: the state every history slot starts as (a particle filter's at full size, so the
  // history never allocates while running); each history starts from a default State.
  LaggedTeammates(const ComponentContext& c, Filter filter, const State& slot)
      : filter_(std::move(filter)),
        self_(c.setup.self),
        assignment_(c.setup.self, c.setup.n_robots, c.params.teammate_pf.assignment_gate) {
    buffers_.reserve(static_cast<std::size_t>(c.setup.n_robots));
    for (int i = 0; i < c.setup.n_robots; ++i) {
      buffers_.emplace_back(c.params.history, slot);
      buffers_.back().reset(State{});
    }
  }

  const State& latest(RobotId j) const { return buffers_[static_cast<std::size_t>(j)].latest(); }

  Filter filter_;
  RobotId self_;
  std::vector<LagBuffer<State, Stored>> buffers_;

 private:
  struct Apply {
    Filter* filter;
    void operator()(State& s, const Stored& m, TimeNs t) const { filter->apply(s, m, t); }
  };
  Apply apply_{&filter_};
  SightingAssignment assignment_;
};

// TeammatePf with the tracker's random stream, as LaggedTeammates takes a filter.
class TeammatePfFilter {
 public:
  using State = TeammatePf::State;
  using Prepared = TeammatePf::Measurement;  // nothing to derive ahead: kept as it came
  TeammatePfFilter(TeammatePf pf, Rng& rng) : pf_(std::move(pf)), rng_(&rng) {}
  const Prepared& prepare(const Prepared& m) const { return m; }
  void apply(State& s, const TeammatePf::Measurement& m, TimeNs t) { pf_.apply(s, m, t, *rng_); }
  bool position_at(const State& s, TimeNs t, Vec2& p) const {
    if (!s.initialized) return false;
    p = integrate_twist(s.pose, s.twist, std::max(0.0, to_seconds(t - s.t))).p;
    return true;
  }

 private:
  TeammatePf pf_;
  Rng* rng_;
};

// A particle filter per teammate (estimators/teammate_pf.hpp).
class VisionPfTeammates final : public LaggedTeammates<TeammatePfFilter> {
 public:
  VisionPfTeammates(const ComponentContext& c, Rng& rng)
      : LaggedTeammates(c, TeammatePfFilter(TeammatePf(c.params.teammate_pf, c.sensor_model, c.robot_bounds), rng),
                        full_size(c.params.teammate_pf.particles)) {}

  bool estimate(RobotId j, Pose2& pose, Twist2& twist, TimeNs& t, Covariance* cov) const override {
    const TeammatePf::State& s = latest(j);
    pose = s.pose;
    twist = s.twist;
    t = s.t;
    if (cov && s.initialized)
      *cov = cloud_covariance(s.x.size(), s.x.data(), s.y.data(), s.theta.data(), s.cos_theta.data(),
                              s.sin_theta.data(), s.vx.data(), s.vy.data(), s.omega.data(), s.pose,
                              velocity_in_field(s.twist, s.pose.theta), s.twist.omega);
    return s.initialized;
  }

  void particles(std::vector<ParticleSample>& out) const override {
    for (std::size_t j = 0; j < buffers_.size(); ++j) {
      if (static_cast<int>(j) == self_) continue;
      const TeammatePf::State& s = buffers_[j].latest();
      if (s.initialized) append_cloud(static_cast<int>(j), s.x, s.y, out);
    }
  }

 private:
  static TeammatePf::State full_size(int particles) {
    TeammatePf::State blank;
    for (auto* v :
         {&blank.x, &blank.y, &blank.theta, &blank.cos_theta, &blank.sin_theta, &blank.vx, &blank.vy, &blank.omega}) {
      v->resize(static_cast<std::size_t>(particles));
    }
    return blank;
  }
};

// The same tracker with a Kalman filter per teammate (estimators/teammate_kf.hpp): the particle
// filter's assumptions, its cost a small fraction of it (docs/performance.md).
class VisionKfTeammates final : public LaggedTeammates<TeammateKf> {
 public:
  explicit VisionKfTeammates(const ComponentContext& c)
      : LaggedTeammates(c, TeammateKf(c.params.teammate_pf, c.sensor_model, c.robot_bounds), TeammateKf::State{}) {}

  bool estimate(RobotId j, Pose2& pose, Twist2& twist, TimeNs& t, Covariance* cov) const override {
    const TeammateKf::State& s = latest(j);
    pose = s.pose();
    twist = s.twist();
    t = s.t();
    if (cov && s.initialized()) *cov = TeammateKf::covariance(s);
    return s.initialized();
  }
};

}  // namespace

extern const BuiltinComponent<TeammateTracker> kRawTeammates{
    "raw", "each teammate as it last broadcast itself",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<TeammateTracker> {
      return std::make_unique<RawTeammates>(c);
    },
    [](const EstimatorParams&, int) { return 0.0; }, ""};

extern const BuiltinComponent<TeammateTracker> kVisionPfTeammates{
    "vision_pf", "a particle filter per teammate, corrected by the own unlabeled sightings",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<TeammateTracker> {
      return std::make_unique<VisionPfTeammates>(c, rng);
    },
    [](const EstimatorParams& p, int n_robots) {
      // One filter and one history per robot of the team.
      const double slots = static_cast<double>(p.history.max_count) + 1.0;
      return n_robots * (cloud_bytes(p.teammate_pf.particles, 8) + slots * p.teammate_pf.particles * 8.0 * 8.0);
    },
    "estimators.teammate_pf.particles x estimators.history.max_count x robots.team"};

extern const BuiltinComponent<TeammateTracker> kVisionKfTeammates{
    "vision_kf", "a Kalman filter per teammate, corrected by the own unlabeled sightings (vision_pf's assumptions)",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<TeammateTracker> {
      return std::make_unique<VisionKfTeammates>(c);
    },
    [](const EstimatorParams& p, int n_robots) {
      // One history of small states per robot of the team.
      const double slots = static_cast<double>(p.history.max_count) + 1.0;
      return n_robots * slots * static_cast<double>(sizeof(TeammateKf::State) + sizeof(TeammateKf::Prepared));
    },
    "estimators.history.max_count x robots.team"};

}  // namespace wmsim::builtin
