#include "estimators/world_model.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/errors.hpp"
#include "core/rng.hpp"
#include "estimators/assignment.hpp"
#include "estimators/ball_kf.hpp"
#include "estimators/ball_pf.hpp"
#include "estimators/lag_buffer.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/pose_pf.hpp"
#include "estimators/pose_twist_pf.hpp"
#include "estimators/sensor_model.hpp"
#include "estimators/teammate_pf.hpp"

namespace wmsim {

// ---- Variants and components --------------------------------------------------------------------

Components make_components(std::string_view v) {
  using L = LocalizationKind;
  using B = BallKind;
  using T = TeammateKind;
  // SPEC §5: each builds on the one before it.
  if (v == "O") return {L::naive, B::raw, T::raw, false};
  if (v == "P") return {L::pose_pf, B::kf, T::raw, true};
  if (v == "Q") return {L::pose_twist_pf, B::kf, T::raw, true};
  if (v == "R") return {L::pose_twist_pf, B::pf, T::raw, true};
  if (v == "RB") return {L::pose_twist_pf, B::pf, T::raw, false};
  if (v == "S") return {L::pose_twist_pf, B::oosm_pf, T::raw, true};
  if (v == "SB") return {L::pose_twist_pf, B::oosm_pf_optional, T::raw, true};
  if (v == "SC") return {L::pose_twist_pf, B::oosm_kf, T::raw, true};
  if (v == "SD") return {L::pose_twist_pf, B::oosm_kf_combined, T::raw, true};
  if (v == "T") return {L::pose_twist_pf, B::oosm_pf, T::vision_pf, true};
  throw InputError("estimators.variant: unknown variant '" + std::string(v) +
                   "'; allowed: one of O, P, Q, R, RB, S, SB, SC, SD or T");
}

namespace {

[[noreturn]] void bad_choice(const std::string& key, const std::string& value, const char* allowed) {
  throw InputError(key + ": unknown value '" + value + "'; allowed: " + allowed);
}

}  // namespace

Components resolve_components(const EstimatorParams& p) {
  Components c = make_components(p.variant);
  const std::string& l = p.localization;
  if (l == "naive") c.localization = LocalizationKind::naive;
  else if (l == "pose_pf") c.localization = LocalizationKind::pose_pf;
  else if (l == "pose_twist_pf") c.localization = LocalizationKind::pose_twist_pf;
  else if (l != "preset") bad_choice("estimators.localization", l, "one of preset, naive, pose_pf or pose_twist_pf");
  const std::string& b = p.ball;
  if (b == "raw") c.ball = BallKind::raw;
  else if (b == "kf") c.ball = BallKind::kf;
  else if (b == "pf") c.ball = BallKind::pf;
  else if (b == "oosm_pf") c.ball = BallKind::oosm_pf;
  else if (b == "oosm_pf_optional") c.ball = BallKind::oosm_pf_optional;
  else if (b == "oosm_kf") c.ball = BallKind::oosm_kf;
  else if (b == "oosm_kf_combined") c.ball = BallKind::oosm_kf_combined;
  else if (b != "preset") bad_choice("estimators.ball", b, "one of preset, raw, kf, pf, oosm_pf, oosm_pf_optional, oosm_kf or oosm_kf_combined");
  const std::string& t = p.teammates;
  if (t == "raw") c.teammates = TeammateKind::raw;
  else if (t == "vision_pf") c.teammates = TeammateKind::vision_pf;
  else if (t != "preset") bad_choice("estimators.teammates", t, "one of preset, raw or vision_pf");
  const std::string& tc = p.time_compensation;
  if (tc == "on") c.time_compensation = true;
  else if (tc == "off") c.time_compensation = false;
  else if (tc != "preset") bad_choice("estimators.time_compensation", tc, "one of preset, on or off");
  return c;
}

std::string_view to_string(LocalizationKind k) {
  switch (k) {
    case LocalizationKind::naive: return "naive";
    case LocalizationKind::pose_pf: return "pose_pf";
    case LocalizationKind::pose_twist_pf: return "pose_twist_pf";
  }
  return "?";
}

std::string_view to_string(BallKind k) {
  switch (k) {
    case BallKind::raw: return "raw";
    case BallKind::kf: return "kf";
    case BallKind::pf: return "pf";
    case BallKind::oosm_pf: return "oosm_pf";
    case BallKind::oosm_pf_optional: return "oosm_pf_optional";
    case BallKind::oosm_kf: return "oosm_kf";
    case BallKind::oosm_kf_combined: return "oosm_kf_combined";
  }
  return "?";
}

std::string_view to_string(TeammateKind k) {
  switch (k) {
    case TeammateKind::raw: return "raw";
    case TeammateKind::vision_pf: return "vision_pf";
  }
  return "?";
}

// ---- Validation ---------------------------------------------------------------------------------

namespace {

void check_recovery(const RecoveryParams& r, const std::string& key) {
  if (r.slow_rate > 0.0 && r.fast_rate <= r.slow_rate) {
    std::ostringstream os;
    os << key << ".fast_rate: " << r.fast_rate << " must exceed slow_rate (" << r.slow_rate
       << ") for the recovery to work; set slow_rate to 0 to switch it off";
    throw InputError(os.str());
  }
}

}  // namespace

void validate(const EstimatorParams& params, std::string_view path) {
  // Ranges and choices as the scenario loader checks them, for params built in code.
  validate_fields(params, std::string(path));
  const std::string p(path);
  check_recovery(params.pose_pf.recovery, p + ".pose_pf.recovery");
  check_recovery(params.pose_twist_pf.recovery, p + ".pose_twist_pf.recovery");
  check_recovery(params.ball_pf.recovery, p + ".ball_pf.recovery");
  check_recovery(params.teammate_pf.recovery, p + ".teammate_pf.recovery");
  resolve_components(params);
}

// ---- The world model ----------------------------------------------------------------------------

namespace {

// A ball position measurement for the Kalman histories: the sum of `count` sightings with the same
// stamp (SPEC §4.3, OOSM-KF with combined data); count 1 otherwise.
struct KfSightings {
  Vec2 sum;
  int count = 0;
};

// The raw ball of variant O: the newest sighting, velocity from the one before.
struct RawBall {
  Vec2 position, velocity;
  TimeNs t = 0;
  bool valid = false;
};

// A teammate's own broadcast motion (raw teammates).
struct RawMate {
  Pose2 pose;
  Twist2 twist;
  TimeNs t = 0;
  bool valid = false;
};

void check_setup(const WorldModelSetup& s) {
  auto fail = [](const std::string& m) { throw InputError("world model setup: " + m); };
  if (s.n_robots < 1) fail("n_robots must be at least 1, got " + std::to_string(s.n_robots));
  if (s.self < 0 || s.self >= s.n_robots) fail("self " + std::to_string(s.self) + " is not a robot of the team");
  if (!(s.period_s > 0.0)) fail("period_s must be positive");
  if (!(s.robot_radius > 0.0) || !(s.ball_radius > 0.0)) fail("robot_radius and ball_radius must be positive");
  if (!(s.field_half_extent_walls.x > s.robot_radius) || !(s.field_half_extent_walls.y > s.robot_radius)) {
    fail("field_half_extent_walls must exceed the robot radius");
  }
}

std::string stream_name(RobotId self, const std::string& what) {
  return "world_model/" + std::to_string(self) + "/" + what;
}

}  // namespace

std::vector<MemoryCost> world_model_memory(const EstimatorParams& p, int n_robots) {
  const Components c = resolve_components(p);
  // A cloud of k arrays of doubles: the arrays, as many spares for resampling, three weight arrays
  // and a 32-bit index per particle (estimators/particles.hpp).
  const auto cloud = [](double particles, double k) { return particles * (8.0 * (2.0 * k + 3.0) + 4.0); };
  const double slots = static_cast<double>(p.history.max_count) + 1.0;  // the ring and its spare
  const double n = n_robots;
  std::vector<MemoryCost> out;
  if (c.localization == LocalizationKind::pose_pf) {
    out.push_back({"estimators.pose_pf.particles", cloud(p.pose_pf.particles, 5)});
  } else if (c.localization == LocalizationKind::pose_twist_pf) {
    out.push_back({"estimators.pose_twist_pf.particles", cloud(p.pose_twist_pf.particles, 8)});
  }
  if (c.ball == BallKind::pf) {
    out.push_back({"estimators.ball_pf.particles", cloud(p.ball_pf.particles, 4)});
  } else if (c.ball == BallKind::oosm_pf || c.ball == BallKind::oosm_pf_optional) {
    out.push_back({"estimators.ball_pf.particles x estimators.history.max_count",
                   cloud(p.ball_pf.particles, 4) + slots * p.ball_pf.particles * 4.0 * 8.0});
  }
  if (c.teammates == TeammateKind::vision_pf) {
    // One filter and one history per robot of the team.
    out.push_back({"estimators.teammate_pf.particles x estimators.history.max_count x robots.team",
                   n * (cloud(p.teammate_pf.particles, 8) + slots * p.teammate_pf.particles * 8.0 * 8.0)});
  }
  return out;
}

struct WorldModel::Impl {
  using BallPfBuffer = LagBuffer<BallPf::State, BallPf::Measurement>;
  using BallKfBuffer = LagBuffer<BallKf::State, KfSightings>;
  using MateBuffer = LagBuffer<TeammatePf::State, TeammatePf::Measurement>;

  Impl(const EstimatorParams& p, const WorldModelSetup& s)
      : params(p),
        setup(s),
        comp(resolve_components(p)),
        sensor_model(p.sensor_model),
        landmarks(sensor_model, s.landmarks, s.field_half_extent_walls),
        robot_bounds{s.field_half_extent_walls.x - s.robot_radius, s.field_half_extent_walls.y - s.robot_radius},
        ball_bounds{s.field_half_extent_walls.x - s.ball_radius, s.field_half_extent_walls.y - s.ball_radius},
        loc_rng(s.seed, stream_name(s.self, "localization")),
        ball_rng(s.seed, stream_name(s.self, "ball")),
        mates_rng(s.seed, stream_name(s.self, "teammates")),
        pose_pf(p.pose_pf, sensor_model, landmarks, robot_bounds),
        twist_pf(p.pose_twist_pf, sensor_model, landmarks, robot_bounds),
        kf(p.ball_kf),
        ball_pf(p.ball_pf, sensor_model, ball_bounds),
        raw_mates(static_cast<std::size_t>(s.n_robots)),
        mate_pf(p.teammate_pf, sensor_model, robot_bounds) {
    self.pose = s.initial_pose;
    switch (comp.ball) {
      case BallKind::oosm_pf:
      case BallKind::oosm_pf_optional: {
        // Slots with particle arrays of full size, so the history never allocates while running.
        BallPf::State blank;
        for (auto* v : {&blank.x, &blank.y, &blank.vx, &blank.vy}) v->resize(static_cast<std::size_t>(p.ball_pf.particles));
        ball_pf_buffer.emplace(p.history, blank);
        ball_pf_buffer->reset(BallPf::State{});
        break;
      }
      case BallKind::oosm_kf:
      case BallKind::oosm_kf_combined:
        ball_kf_buffer.emplace(p.history, BallKf::State{});
        break;
      default:
        break;
    }
    if (comp.teammates == TeammateKind::vision_pf) {
      TeammatePf::State blank;
      for (auto* v : {&blank.x, &blank.y, &blank.theta, &blank.cos_theta, &blank.sin_theta, &blank.vx, &blank.vy,
                      &blank.omega}) {
        v->resize(static_cast<std::size_t>(p.teammate_pf.particles));
      }
      mate_buffers.reserve(static_cast<std::size_t>(s.n_robots));
      for (int i = 0; i < s.n_robots; ++i) {
        mate_buffers.emplace_back(p.history, blank);
        mate_buffers.back().reset(TeammatePf::State{});
      }
      cost.reserve(static_cast<std::size_t>(s.n_robots) * 16);
      sighting_to_mate.reserve(16);
      identities.reserve(static_cast<std::size_t>(s.n_robots));
      predicted.reserve(static_cast<std::size_t>(s.n_robots));
    }
  }

  // ---- localization ----
  void localize(const SensorFrame& f) {
    const double dt = has_frame ? to_seconds(f.t - self.t) : setup.period_s;
    const TimeNs start = f.t - seconds_to_ns(setup.period_s);
    switch (comp.localization) {
      case LocalizationKind::naive:
        if (!has_frame) OdometryLocalizer::initialize(naive, setup.initial_pose, start);
        OdometryLocalizer::update(naive, f, dt);
        self = naive.estimate;
        break;
      case LocalizationKind::pose_pf:
        if (!has_frame) pose_pf.initialize(pose_state, setup.initial_pose, start, loc_rng);
        pose_pf.update(pose_state, f, loc_rng);
        self = pose_state.estimate;
        break;
      case LocalizationKind::pose_twist_pf:
        if (!has_frame) twist_pf.initialize(twist_state, setup.initial_pose, start, loc_rng);
        twist_pf.update(twist_state, f, loc_rng);
        self = twist_state.estimate;
        break;
    }
    has_frame = true;
  }

  // ---- ball ----
  // One observer's look at the ball at t (own frame or a teammate's message).
  void ball_data(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) {
    auto pf_apply = [this](BallPf::State& s, const BallPf::Measurement& m, TimeNs tm) { ball_pf.apply(s, m, tm, ball_rng); };
    auto kf_apply = [this](BallKf::State& s, const KfSightings& m, TimeNs tm) {
      kf.apply(s, {m.sum / static_cast<double>(m.count)}, tm);
    };
    switch (comp.ball) {
      case BallKind::raw: {
        if (!seen) return;
        if (raw_ball.valid && t <= raw_ball.t) {
          ++counters.ball_stale_ignored;
          return;
        }
        const Vec2 p = to_parent(observer, ball_in_observer);
        raw_ball.velocity = raw_ball.valid ? (p - raw_ball.position) / to_seconds(t - raw_ball.t) : Vec2{};
        raw_ball.position = p;
        raw_ball.t = t;
        raw_ball.valid = true;
        ++counters.ball_used;
        return;
      }
      case BallKind::kf:
        if (!seen) return;
        if (kf_state.initialized && t <= kf_state.t) {
          ++counters.ball_stale_ignored;
          return;
        }
        kf.apply(kf_state, {to_parent(observer, ball_in_observer)}, t);
        ++counters.ball_used;
        return;
      case BallKind::pf:
        if (!seen) return;
        if (pf_state.initialized && t <= pf_state.t) {
          ++counters.ball_stale_ignored;
          return;
        }
        ball_pf.apply(pf_state, {observer, true, ball_in_observer}, t, ball_rng);
        ++counters.ball_used;
        return;
      case BallKind::oosm_pf:
        if (!seen) return;
        ball_pf_buffer->insert(t, {observer, true, ball_in_observer}, pf_apply);
        return;
      case BallKind::oosm_pf_optional:
        ball_pf_buffer->insert(t, {observer, seen, ball_in_observer}, pf_apply);
        return;
      case BallKind::oosm_kf:
        if (!seen) return;
        ball_kf_buffer->insert(t, {to_parent(observer, ball_in_observer), 1}, kf_apply);
        return;
      case BallKind::oosm_kf_combined: {
        if (!seen) return;
        auto merge = [](KfSightings& stored, const KfSightings& m) {
          stored.sum += m.sum;
          stored.count += m.count;
        };
        ball_kf_buffer->insert_or_merge(t, {to_parent(observer, ball_in_observer), 1}, merge, kf_apply);
        return;
      }
    }
  }

  // The ball as last estimated, at its data time.
  ObjectEstimate ball_estimate() const {
    ObjectEstimate e;
    switch (comp.ball) {
      case BallKind::raw:
        e.pose.p = raw_ball.position;
        e.velocity_in_field = raw_ball.velocity;
        e.data_t = raw_ball.t;
        e.valid = raw_ball.valid;
        break;
      case BallKind::kf:
        e = from_kf(kf_state);
        break;
      case BallKind::pf:
        e = from_pf(pf_state);
        break;
      case BallKind::oosm_pf:
      case BallKind::oosm_pf_optional:
        e = from_pf(ball_pf_buffer->latest());
        break;
      case BallKind::oosm_kf:
      case BallKind::oosm_kf_combined:
        e = from_kf(ball_kf_buffer->latest());
        break;
    }
    return e;
  }
  static ObjectEstimate from_kf(const BallKf::State& s) {
    ObjectEstimate e;
    e.pose.p = BallKf::position(s);
    e.velocity_in_field = BallKf::velocity(s);
    e.data_t = s.t;
    e.valid = s.initialized;
    return e;
  }
  static ObjectEstimate from_pf(const BallPf::State& s) {
    ObjectEstimate e;
    e.pose.p = s.position;
    e.velocity_in_field = s.velocity;
    e.data_t = s.t;
    e.valid = s.initialized;
    return e;
  }

  // ---- teammates ----
  void teammate_message(const TeammateMessage& m) {
    if (comp.teammates == TeammateKind::raw) {
      RawMate& r = raw_mates[static_cast<std::size_t>(m.sender)];
      if (r.valid && m.stamp <= r.t) {
        ++counters.teammate_stale_ignored;
        return;
      }
      r = {m.pose, m.twist, m.stamp, true};
      return;
    }
    auto apply = [this](TeammatePf::State& s, const TeammatePf::Measurement& mm, TimeNs t) {
      mate_pf.apply(s, mm, t, mates_rng);
    };
    TeammatePf::Measurement meas;
    meas.kind = TeammatePf::Measurement::Kind::broadcast;
    meas.pose = m.pose;
    meas.twist = m.twist;
    mate_buffers[static_cast<std::size_t>(m.sender)].insert(m.stamp, meas, apply);
  }

  // Own sightings of teammates: assigned to identities by minimum total squared distance to their
  // time-compensated estimates (SPEC §4.4), then fed to the identities' filters.
  void teammate_sightings(const SensorFrame& f) {
    if (comp.teammates != TeammateKind::vision_pf || f.teammates.empty()) return;
    identities.clear();
    predicted.clear();
    for (int j = 0; j < setup.n_robots; ++j) {
      if (j == setup.self) continue;
      const TeammatePf::State& s = mate_buffers[static_cast<std::size_t>(j)].latest();
      if (!s.initialized) continue;
      identities.push_back(j);
      predicted.push_back(integrate_twist(s.pose, s.twist, std::max(0.0, to_seconds(f.t - s.t))).p);
    }
    const int rows = static_cast<int>(f.teammates.size()), cols = static_cast<int>(identities.size());
    if (cols == 0) {
      counters.sightings_unassigned += static_cast<std::uint64_t>(rows);
      return;
    }
    cost.resize(static_cast<std::size_t>(rows) * cols);
    sighting_to_mate.resize(static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r) {
      const Vec2 abs = to_parent(self.pose, f.teammates[static_cast<std::size_t>(r)]);
      for (int c = 0; c < cols; ++c) cost[static_cast<std::size_t>(r) * cols + c] = norm_sq(abs - predicted[static_cast<std::size_t>(c)]);
    }
    solver.solve(cost.data(), rows, cols, sighting_to_mate.data());
    auto apply = [this](TeammatePf::State& s, const TeammatePf::Measurement& mm, TimeNs t) {
      mate_pf.apply(s, mm, t, mates_rng);
    };
    const double gate_sq = params.teammate_pf.assignment_gate * params.teammate_pf.assignment_gate;
    for (int r = 0; r < rows; ++r) {
      const int c = sighting_to_mate[static_cast<std::size_t>(r)];
      if (c < 0 || cost[static_cast<std::size_t>(r) * cols + c] > gate_sq) {
        ++counters.sightings_unassigned;
        continue;
      }
      ++counters.sightings_assigned;
      TeammatePf::Measurement meas;
      meas.kind = TeammatePf::Measurement::Kind::sighting;
      meas.pose = self.pose;
      meas.in_observer = f.teammates[static_cast<std::size_t>(r)];
      mate_buffers[static_cast<std::size_t>(identities[static_cast<std::size_t>(c)])].insert(f.t, meas, apply);
    }
  }

  ObjectEstimate robot_estimate(const Pose2& pose, const Twist2& twist, TimeNs t, bool valid, TimeNs now) const {
    ObjectEstimate e;
    e.valid = valid;
    e.data_t = t;
    e.pose = pose;
    e.omega = twist.omega;
    if (valid && comp.time_compensation && now > t) e.pose = integrate_twist(pose, twist, to_seconds(now - t));
    e.velocity_in_field = velocity_in_field(twist, e.pose.theta);
    return e;
  }

  EstimatorParams params;
  WorldModelSetup setup;
  Components comp;
  SensorModel sensor_model;
  LandmarkModel landmarks;
  Vec2 robot_bounds, ball_bounds;
  Rng loc_rng, ball_rng, mates_rng;

  OdometryLocalizer::State naive;
  PosePf pose_pf;
  PosePf::State pose_state;
  PoseTwistPf twist_pf;
  PoseTwistPf::State twist_state;
  SelfEstimate self;
  bool has_frame = false;

  BallKf kf;
  BallKf::State kf_state;
  BallPf ball_pf;
  BallPf::State pf_state;
  RawBall raw_ball;
  std::optional<BallPfBuffer> ball_pf_buffer;
  std::optional<BallKfBuffer> ball_kf_buffer;

  std::vector<RawMate> raw_mates;
  TeammatePf mate_pf;
  std::vector<MateBuffer> mate_buffers;
  AssignmentSolver solver;
  std::vector<double> cost;
  std::vector<int> sighting_to_mate, identities;
  std::vector<Vec2> predicted;

  WorldModelCounters counters;
};

WorldModel::WorldModel(const EstimatorParams& params, const WorldModelSetup& setup) {
  validate(params);
  check_setup(setup);
  impl_ = std::make_unique<Impl>(params, setup);
}

WorldModel::~WorldModel() = default;
WorldModel::WorldModel(WorldModel&&) noexcept = default;
WorldModel& WorldModel::operator=(WorldModel&&) noexcept = default;

void WorldModel::on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) {
  Impl& m = *impl_;
  if (frame.robot != m.setup.self) {
    throw std::logic_error("WorldModel::on_sensor_frame: a frame of robot " + std::to_string(frame.robot) +
                           " given to the world model of robot " + std::to_string(m.setup.self));
  }
  if (m.has_frame && frame.t <= m.self.t) {
    throw std::logic_error("WorldModel::on_sensor_frame: sensor stamps must increase");
  }
  ++m.counters.frames;
  m.localize(frame);
  m.ball_data(frame.t, m.self.pose, frame.ball_seen, frame.ball);
  m.teammate_sightings(frame);
  broadcast.sender = m.setup.self;
  broadcast.stamp = frame.t;
  broadcast.pose = m.self.pose;
  broadcast.twist = m.self.twist;
  broadcast.ball_seen = frame.ball_seen;
  broadcast.ball = frame.ball;
}

void WorldModel::on_message(const TeammateMessage& message) {
  Impl& m = *impl_;
  ++m.counters.messages;
  if (message.sender == m.setup.self || message.sender < 0 || message.sender >= m.setup.n_robots) {
    ++m.counters.messages_ignored;
    return;
  }
  m.teammate_message(message);
  m.ball_data(message.stamp, message.pose, message.ball_seen, message.ball);
}

void WorldModel::report(TimeNs now, Report& out) const {
  const Impl& m = *impl_;
  out.self = m.robot_estimate(m.self.pose, m.self.twist, m.self.t, m.has_frame, now);
  out.teammates.resize(static_cast<std::size_t>(m.setup.n_robots));
  for (int j = 0; j < m.setup.n_robots; ++j) {
    ObjectEstimate& e = out.teammates[static_cast<std::size_t>(j)];
    if (j == m.setup.self) {
      e = ObjectEstimate{};
      continue;
    }
    if (m.comp.teammates == TeammateKind::raw) {
      const RawMate& r = m.raw_mates[static_cast<std::size_t>(j)];
      e = m.robot_estimate(r.pose, r.twist, r.t, r.valid, now);
    } else {
      const TeammatePf::State& s = m.mate_buffers[static_cast<std::size_t>(j)].latest();
      e = m.robot_estimate(s.pose, s.twist, s.t, s.initialized, now);
    }
  }
  out.ball = m.ball_estimate();
  // Constant velocity from the data time to now (SPEC §4).
  if (out.ball.valid && m.comp.time_compensation && now > out.ball.data_t) {
    out.ball.pose.p += to_seconds(now - out.ball.data_t) * out.ball.velocity_in_field;
  }
}

namespace {

void append_cloud(int filter, const std::vector<double>& x, const std::vector<double>& y,
                  std::vector<ParticleSample>& out) {
  const std::size_t n = std::min(x.size(), y.size());
  const double w = n ? 1.0 / static_cast<double>(n) : 0.0;
  for (std::size_t i = 0; i < n; ++i) out.push_back({filter, x[i], y[i], w});
}

}  // namespace

void WorldModel::particles(std::vector<ParticleSample>& out) const {
  const Impl& m = *impl_;
  out.clear();
  if (m.has_frame) {
    if (m.comp.localization == LocalizationKind::pose_pf) {
      append_cloud(ParticleSample::kSelf, m.pose_state.x, m.pose_state.y, out);
    } else if (m.comp.localization == LocalizationKind::pose_twist_pf) {
      append_cloud(ParticleSample::kSelf, m.twist_state.x, m.twist_state.y, out);
    }
  }
  const BallPf::State* ball = nullptr;
  if (m.comp.ball == BallKind::pf) ball = &m.pf_state;
  if (m.ball_pf_buffer) ball = &m.ball_pf_buffer->latest();
  if (ball && ball->initialized) append_cloud(ParticleSample::kBall, ball->x, ball->y, out);
  for (std::size_t j = 0; j < m.mate_buffers.size(); ++j) {
    if (static_cast<int>(j) == m.setup.self) continue;
    const TeammatePf::State& s = m.mate_buffers[j].latest();
    if (s.initialized) append_cloud(static_cast<int>(j), s.x, s.y, out);
  }
}

WorldModelCounters WorldModel::counters() const {
  const Impl& m = *impl_;
  WorldModelCounters c = m.counters;
  auto add = [](const auto& stats, std::uint64_t& late, std::uint64_t& dropped, std::uint64_t& replayed) {
    late += stats.late;
    dropped += stats.dropped;
    replayed += stats.replayed;
  };
  if (m.ball_pf_buffer) {
    add(m.ball_pf_buffer->stats(), c.ball_late_inserted, c.ball_late_dropped, c.ball_replayed);
    c.ball_used += m.ball_pf_buffer->stats().accepted;
  }
  if (m.ball_kf_buffer) {
    add(m.ball_kf_buffer->stats(), c.ball_late_inserted, c.ball_late_dropped, c.ball_replayed);
    c.ball_used += m.ball_kf_buffer->stats().accepted;
  }
  for (const auto& b : m.mate_buffers) add(b.stats(), c.teammate_late_inserted, c.teammate_late_dropped, c.teammate_replayed);
  return c;
}

RobotId WorldModel::self() const { return impl_->setup.self; }

}  // namespace wmsim
