// The built-in ball trackers (docs/thesis.md §4.2, §4.3): the newest sighting (raw), the Kalman and the
// particle filter, and their out-of-sequence versions over one generic lag buffer.
#include "estimators/ball_imm.hpp"
#include "estimators/ball_kf.hpp"
#include "estimators/ball_pf.hpp"
#include "estimators/ball_retrodiction.hpp"
#include "estimators/ball_walls.hpp"
#include "estimators/builtin_components.hpp"
#include "estimators/lag_buffer.hpp"

namespace wmsim::builtin {
namespace {

// The particles' sample covariance.
ObjectEstimate from_pf(const BallPf::State& s, bool with_covariance) {
  ObjectEstimate e;
  e.pose.p = s.position;
  e.velocity_in_field = s.velocity;
  e.data_t = s.t;
  e.valid = s.initialized;
  e.has_covariance = s.initialized && with_covariance;
  if (e.has_covariance) {
    e.covariance = cloud_covariance(s.x.size(), s.x.data(), s.y.data(), nullptr, nullptr, nullptr, s.vx.data(),
                                    s.vy.data(), nullptr, {s.position, 0.0}, s.velocity, 0.0);
  }
  return e;
}

// The trackers that take sightings in order: a sighting not newer than the estimate is counted
// and ignored; a look that did not see the ball carries nothing for them.
class InOrderBall : public BallTracker {
 public:
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) final {
    if (!seen) return;
    if (TimeNs held = 0; holds(held) && t <= held) {
      ++stale_;
      return;
    }
    sighting(t, observer, ball_in_observer);
    ++used_;
  }
  void add_counters(Counters& c) const final {
    add_count(c, "ball_stale_ignored", stale_);
    add_count(c, "ball_used", used_);
  }

 protected:
  // Whether there is an estimate yet, and its time.
  virtual bool holds(TimeNs& t) const = 0;
  virtual void sighting(TimeNs t, const Pose2& observer, Vec2 ball_in_observer) = 0;

 private:
  std::uint64_t stale_ = 0, used_ = 0;
};

// Variant O's ball: the newest sighting, its velocity from the one before; its covariance the
// assumed vision noise of that sighting (and, for the velocity, of the two sightings over their
// time apart).
class RawBall final : public InOrderBall {
 public:
  explicit RawBall(const ComponentContext& c) : sm_(c.sensor_model) {}
  ObjectEstimate estimate(bool cov) const override {
    ObjectEstimate e;
    e.pose.p = position_;
    e.velocity_in_field = velocity_;
    e.data_t = t_;
    e.valid = valid_;
    e.has_covariance = valid_ && cov;
    e.covariance = cov_;
    return e;
  }

 private:
  bool holds(TimeNs& t) const override {
    t = t_;
    return valid_;
  }
  void sighting(TimeNs t, const Pose2& observer, Vec2 ball_in_observer) override {
    const Vec2 p = to_parent(observer, ball_in_observer);
    Covariance c;
    sighting_covariance(sm_, ball_in_observer, observer.theta, 0.0, c.xx, c.xy, c.yy);
    if (valid_) {
      const double dt = to_seconds(t - t_), k = 1.0 / (dt * dt);
      c.vxvx = k * (c.xx + cov_.xx);
      c.vxvy = k * (c.xy + cov_.xy);
      c.vyvy = k * (c.yy + cov_.yy);
    }
    cov_ = c;
    velocity_ = valid_ ? (p - position_) / to_seconds(t - t_) : Vec2{};
    position_ = p;
    t_ = t;
    valid_ = true;
  }

  const SensorModel& sm_;
  Covariance cov_;
  Vec2 position_, velocity_;
  TimeNs t_ = 0;
  bool valid_ = false;
};

// The Kalman filter on sightings in order.
class KfBall final : public InOrderBall {
 public:
  explicit KfBall(const ComponentContext& c) : kf_(c.params.ball_kf, c.walls()) {}
  ObjectEstimate estimate(bool cov) const override { return from_kf(state_, cov); }
  bool full_covariance(std::array<double, 16>& P) const override { return kf_covariance(state_, P); }
  double process_noise() const override { return kf_.params().process_noise; }

 private:
  bool holds(TimeNs& t) const override {
    t = state_.t;
    return state_.initialized;
  }
  void sighting(TimeNs t, const Pose2& observer, Vec2 ball_in_observer) override {
    kf_.apply(state_, {to_parent(observer, ball_in_observer)}, t);
  }

  BallKf kf_;
  BallKf::State state_;
};

// The particle filter on sightings in order.
class PfBall final : public InOrderBall {
 public:
  PfBall(const ComponentContext& c, Rng& rng)
      : pf_(c.params.ball_pf, c.sensor_model, c.ball_bounds), q_(c.params.ball_pf.process_noise), rng_(rng) {}
  ObjectEstimate estimate(bool cov) const override { return from_pf(state_, cov); }
  double process_noise() const override { return q_; }
  void particles(std::vector<ParticleSample>& out) const override {
    if (state_.initialized) append_cloud(ParticleSample::kBall, state_.x, state_.y, out);
  }

 private:
  bool holds(TimeNs& t) const override {
    t = state_.t;
    return state_.initialized;
  }
  void sighting(TimeNs t, const Pose2& observer, Vec2 ball_in_observer) override {
    pf_.apply(state_, {observer, true, ball_in_observer, {}, 0.0}, t, rng_);
  }

  BallPf pf_;
  double q_;
  BallPf::State state_;
  Rng& rng_;
};

template <class Stats>
void add_buffer_stats(const Stats& s, Counters& c) {
  add_count(c, "ball_late_inserted", s.late);
  add_count(c, "ball_late_dropped", s.dropped);
  add_count(c, "ball_replayed", s.replayed);
  add_count(c, "ball_used", s.accepted);
}

// OOSM-PF: the particle filter over the lag buffer; with `optional`, the looks that did not see
// the ball enter as negative information (SB); with `occlusion` as well, that information spares
// the particles a robot hides from the observer.
class OosmPfBall final : public BallTracker {
 public:
  OosmPfBall(const ComponentContext& c, Rng& rng, bool optional, bool occlusion = false)
      : pf_(c.params.ball_pf, c.sensor_model, c.ball_bounds),
        q_(c.params.ball_pf.process_noise),
        rng_(rng),
        optional_(optional),
        occlusion_(occlusion),
        buffer_(c.params.history, blank(c.params.ball_pf.particles)) {
    buffer_.reset(BallPf::State{});
    look_.occluder_radius = c.setup.robot_radius;
  }
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen && !optional_) return;
    auto apply = [this](BallPf::State& s, const BallPf::Measurement& m, TimeNs tm) { pf_.apply(s, m, tm, rng_); };
    look_.observer = observer;
    look_.seen = seen;
    look_.ball_in_observer = ball_in_observer;
    if (seen) look_.occluders.clear();
    buffer_.insert(t, look_, apply);
  }
  bool wants_occluders() const override { return occlusion_; }
  void occluders(const std::vector<Vec2>& robots) override { look_.occluders = robots; }
  double process_noise() const override { return q_; }
  ObjectEstimate estimate(bool cov) const override { return from_pf(buffer_.latest(), cov); }
  void particles(std::vector<ParticleSample>& out) const override {
    const BallPf::State& s = buffer_.latest();
    if (s.initialized) append_cloud(ParticleSample::kBall, s.x, s.y, out);
  }
  void add_counters(Counters& c) const override { add_buffer_stats(buffer_.stats(), c); }

 private:
  // Slots with particle arrays of full size, so the history never allocates while running.
  static BallPf::State blank(int particles) {
    BallPf::State b;
    for (auto* v : {&b.x, &b.y, &b.vx, &b.vy}) v->resize(static_cast<std::size_t>(particles));
    return b;
  }
  BallPf pf_;
  double q_;
  Rng& rng_;
  bool optional_, occlusion_;
  BallPf::Measurement look_;  ///< the look being taken, its occluders' storage kept between looks
  LagBuffer<BallPf::State, BallPf::Measurement> buffer_;
};

// A ball position measurement for the Kalman histories: the sum of `count` sightings with the same
// stamp (docs/thesis.md §4.3, OOSM-KF with combined data); count 1 otherwise.
struct KfSightings {
  Vec2 sum;
  int count = 0;
};

// OOSM-KF: the Kalman filter over the lag buffer; with `combined`, sightings with the same stamp
// are averaged into one measurement (SD).
class OosmKfBall final : public BallTracker {
 public:
  OosmKfBall(const ComponentContext& c, bool combined)
      : kf_(c.params.ball_kf, c.walls()), combined_(combined), buffer_(c.params.history, BallKf::State{}) {}
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    auto apply = [this](BallKf::State& s, const KfSightings& m, TimeNs tm) {
      kf_.apply(s, {m.sum / static_cast<double>(m.count)}, tm);
    };
    const KfSightings m{to_parent(observer, ball_in_observer), 1};
    if (combined_) {
      auto merge = [](KfSightings& stored, const KfSightings& more) {
        stored.sum += more.sum;
        stored.count += more.count;
      };
      buffer_.insert_or_merge(t, m, merge, apply);
    } else {
      buffer_.insert(t, m, apply);
    }
  }
  ObjectEstimate estimate(bool cov) const override { return from_kf(buffer_.latest(), cov); }
  bool full_covariance(std::array<double, 16>& P) const override { return kf_covariance(buffer_.latest(), P); }
  double process_noise() const override { return kf_.params().process_noise; }
  void add_counters(Counters& c) const override { add_buffer_stats(buffer_.stats(), c); }

 private:
  BallKf kf_;
  bool combined_;
  LagBuffer<BallKf::State, KfSightings> buffer_;
};

// OOSM-KF with the vision noise: the Kalman filter over the lag buffer as oosm_kf, but each
// sighting's R is the anisotropic, distance-dependent vision noise rotated into the field plus
// ball_kf.observer_variance, and the first sighting's position covariance is that R.
class OosmKfVisionBall final : public BallTracker {
 public:
  explicit OosmKfVisionBall(const ComponentContext& c)
      : kf_(c.params.ball_kf, c.walls()),
        sm_(c.sensor_model),
        extra_(c.params.ball_kf.observer_variance),
        buffer_(c.params.history, BallKf::State{}) {}
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    auto apply = [this](BallKf::State& s, const BallKf::VisionMeasurement& m, TimeNs tm) {
      kf_.apply_vision(s, m, tm);
    };
    const BallKf::VisionMeasurement m = vision_sighting(sm_, observer, ball_in_observer, extra_);
    buffer_.insert(t, m, apply);
  }
  ObjectEstimate estimate(bool cov) const override { return from_kf(buffer_.latest(), cov); }
  bool full_covariance(std::array<double, 16>& P) const override { return kf_covariance(buffer_.latest(), P); }
  double process_noise() const override { return kf_.params().process_noise; }
  void add_counters(Counters& c) const override { add_buffer_stats(buffer_.stats(), c); }

 private:
  BallKf kf_;
  const SensorModel& sm_;
  double extra_;
  LagBuffer<BallKf::State, BallKf::VisionMeasurement> buffer_;
};

// OOSM-KF by retrodiction: the vision-noise Kalman filter of oosm_kf_vision, with a late sighting
// applied in one step by Bar-Shalom's algorithm A1 (estimators/ball_retrodiction.hpp) instead of
// a history replay; one more than history.max_age behind the newest is dropped, and so is one
// whose retrodicted covariance is not positive definite (both counted as ball_late_dropped).
class OosmKfRetrodictionBall final : public BallTracker {
 public:
  explicit OosmKfRetrodictionBall(const ComponentContext& c)
      : filter_(c.params.ball_kf, c.params.history.max_age, c.walls()),
        sm_(c.sensor_model),
        extra_(c.params.ball_kf.observer_variance) {}
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    const BallKf::VisionMeasurement m = vision_sighting(sm_, observer, ball_in_observer, extra_);
    switch (filter_.take(state_, m, t)) {
      case BallRetrodiction::Outcome::in_sequence:
        ++used_;
        break;
      case BallRetrodiction::Outcome::retrodicted:
        ++used_, ++late_;
        break;
      case BallRetrodiction::Outcome::dropped:
      case BallRetrodiction::Outcome::rejected:
        ++dropped_;
        break;
    }
  }
  ObjectEstimate estimate(bool cov) const override { return from_kf(state_.kf, cov); }
  bool full_covariance(std::array<double, 16>& P) const override { return kf_covariance(state_.kf, P); }
  double process_noise() const override { return filter_.params().process_noise; }
  void add_counters(Counters& c) const override {
    add_count(c, "ball_used", used_);
    add_count(c, "ball_late_inserted", late_);
    add_count(c, "ball_late_dropped", dropped_);
  }

 private:
  BallRetrodiction filter_;
  const SensorModel& sm_;
  double extra_;
  BallRetrodiction::State state_;
  std::uint64_t used_ = 0, late_ = 0, dropped_ = 0;
};

// OOSM-IMM: the two-mode (rolling, kicked) interacting multiple model filter over the lag buffer
// with history replay, each sighting with the vision noise of oosm_kf_vision; the estimate is
// the combined mean and the mixture covariance.
class OosmImmBall final : public BallTracker {
 public:
  explicit OosmImmBall(const ComponentContext& c)
      : imm_(c.params.ball_kf, c.params.ball_imm, c.walls()),
        sm_(c.sensor_model),
        extra_(c.params.ball_kf.observer_variance),
        q_(mixture_q(c.params.ball_imm)),
        buffer_(c.params.history, BallImm::State{}) {}
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    auto apply = [this](BallImm::State& s, const BallKf::VisionMeasurement& m, TimeNs tm) { imm_.apply(s, m, tm); };
    const BallKf::VisionMeasurement m = vision_sighting(sm_, observer, ball_in_observer, extra_);
    buffer_.insert(t, m, apply);
  }
  ObjectEstimate estimate(bool cov) const override { return from_kf(buffer_.latest().combined, cov); }
  bool full_covariance(std::array<double, 16>& P) const override { return kf_covariance(buffer_.latest().combined, P); }
  // The report-time prediction takes the modes' q weighted by the stationary mode probabilities.
  double process_noise() const override { return q_; }
  void add_counters(Counters& c) const override { add_buffer_stats(buffer_.stats(), c); }

 private:
  static double mixture_q(const BallImmParams& p) {
    const double rates = p.rate_to_kick + p.rate_to_roll;
    const double kick = rates > 0.0 ? p.rate_to_kick / rates : 0.0;
    return (1.0 - kick) * p.q_roll + kick * p.q_kick;
  }
  BallImm imm_;
  const SensorModel& sm_;
  double extra_, q_;
  LagBuffer<BallImm::State, BallKf::VisionMeasurement> buffer_;
};

double pf_bytes(const EstimatorParams& p, int) { return cloud_bytes(p.ball_pf.particles, 4); }
double oosm_pf_bytes(const EstimatorParams& p, int) {
  const double slots = static_cast<double>(p.history.max_count) + 1.0;  // the ring and its spare
  return cloud_bytes(p.ball_pf.particles, 4) + slots * p.ball_pf.particles * 4.0 * 8.0;
}
double no_bytes(const EstimatorParams&, int) { return 0.0; }

}  // namespace

extern const BuiltinComponent<BallTracker> kRawBall{
    "raw", "the newest sighting; velocity from the one before",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> { return std::make_unique<RawBall>(c); },
    no_bytes, ""};
extern const BuiltinComponent<BallTracker> kKfBall{
    "kf", "Kalman filter, white-noise acceleration, data in order",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> { return std::make_unique<KfBall>(c); },
    no_bytes, ""};
extern const BuiltinComponent<BallTracker> kPfBall{
    "pf", "particle filter, data in order",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<BallTracker> {
      return std::make_unique<PfBall>(c, rng);
    },
    pf_bytes, "estimators.ball_pf.particles"};
extern const BuiltinComponent<BallTracker> kOosmPfBall{
    "oosm_pf", "particle filter with out-of-sequence replay of late data",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmPfBall>(c, rng, false);
    },
    oosm_pf_bytes, "estimators.ball_pf.particles x estimators.history.max_count"};
extern const BuiltinComponent<BallTracker> kOosmPfOptionalBall{
    "oosm_pf_optional", "oosm_pf with negative information when the ball is not seen",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmPfBall>(c, rng, true);
    },
    oosm_pf_bytes, "estimators.ball_pf.particles x estimators.history.max_count"};
extern const BuiltinComponent<BallTracker> kOosmPfOcclusionBall{
    "oosm_pf_occlusion",
    "oosm_pf_optional whose negative information spares the particles a robot hides from the observer",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmPfBall>(c, rng, true, true);
    },
    oosm_pf_bytes, "estimators.ball_pf.particles x estimators.history.max_count"};
extern const BuiltinComponent<BallTracker> kOosmKfBall{
    "oosm_kf", "Kalman filter with out-of-sequence replay of late data",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmKfBall>(c, false);
    },
    no_bytes, ""};
extern const BuiltinComponent<BallTracker> kOosmKfCombinedBall{
    "oosm_kf_combined", "oosm_kf with sightings of the same time averaged",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmKfBall>(c, true);
    },
    no_bytes, ""};

extern const BuiltinComponent<BallTracker> kOosmKfVisionBall{
    "oosm_kf_vision", "oosm_kf with each sighting's vision noise (along/across the line of sight, by distance) as R",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmKfVisionBall>(c);
    },
    no_bytes, ""};

extern const BuiltinComponent<BallTracker> kOosmKfRetrodictionBall{
    "oosm_kf_retrodiction", "oosm_kf_vision with late data applied in one step by retrodiction (Bar-Shalom A1)",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> {
      return std::make_unique<OosmKfRetrodictionBall>(c);
    },
    no_bytes, ""};

extern const BuiltinComponent<BallTracker> kOosmImmBall{
    "oosm_imm", "two-mode (rolling, kicked) IMM Kalman filter, vision noise, out-of-sequence replay",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> { return std::make_unique<OosmImmBall>(c); },
    no_bytes, ""};

}  // namespace wmsim::builtin
