#include "estimators/world_model.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "base/errors.hpp"
#include "base/rng.hpp"
#include "model/variants.hpp"
#include "base/phase_clock.hpp"
#include "model/run_phases.hpp"
#include "estimators/ball_kf.hpp"
#include "estimators/ball_walls.hpp"
#include "estimators/components.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/opponent_tracker.hpp"
#include "estimators/pose_twist_pf.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

// ---- Variants and components --------------------------------------------------------------------

namespace {

template <class Interface>
std::string names_of(const std::vector<ComponentEntry<Interface>>& registry, bool with_preset) {
  std::vector<std::string> words = component_names(registry);
  if (with_preset) words.insert(words.begin(), "preset");
  return Choices(std::move(words)).describe();
}

template <class Interface>
void check_component(const std::vector<ComponentEntry<Interface>>& registry, const std::string& key,
                     const std::string& value) {
  if (!find_component(registry, value)) {
    throw InputError(key + ": '" + value + "' is not allowed; allowed: " + names_of(registry, true));
  }
}

}  // namespace

Components make_components(std::string_view variant) {
  const VariantPreset* p = find_variant(variant);
  if (!p) {
    throw InputError("estimators.variant: '" + std::string(variant) +
                     "' is not allowed; allowed: " + Choices(variant_names()).describe() + kPluginVariantHint);
  }
  return {p->localization, p->ball, p->teammates, p->time_compensation, p->ball_walls, "gnn"};
}

Components resolve_components(const EstimatorParams& p) {
  Components c = make_components(p.variant);
  if (p.localization != "preset") c.localization = p.localization;
  if (p.ball != "preset") c.ball = p.ball;
  if (p.teammates != "preset") c.teammates = p.teammates;
  c.opponents = p.opponents;
  c.time_compensation = overridden(p.time_compensation, c.time_compensation);
  c.ball_walls = overridden(p.ball_walls, c.ball_walls);
  check_component(localizers(), "estimators.localization", c.localization);
  check_component(ball_trackers(), "estimators.ball", c.ball);
  check_component(teammate_trackers(), "estimators.teammates", c.teammates);
  if (!find_component(opponent_trackers(), c.opponents)) {
    throw InputError("estimators.opponents: '" + c.opponents + "' is not allowed; allowed: " +
                     names_of(opponent_trackers(), false) + " (a plugin's tracker needs its plugin: --plugin PATH.so)");
  }
  return c;
}

bool has_components(std::string_view variant) {
  const VariantPreset* v = find_variant(variant);
  return v && !v->localization.empty();
}

std::vector<MemoryCost> world_model_memory(const EstimatorParams& p, int n_robots) {
  if (!has_components(p.variant)) return {};  // a plugin's world model: its own business
  const Components c = resolve_components(p);
  std::vector<MemoryCost> out;
  const auto add = [&](const auto* entry) {
    if (!entry->memory) return;  // a plugin's component: its own business
    const double bytes = entry->memory(p, n_robots);
    if (bytes > 0) out.push_back({std::string(entry->memory_keys), bytes});
  };
  add(find_component(localizers(), c.localization));
  add(find_component(ball_trackers(), c.ball));
  add(find_component(teammate_trackers(), c.teammates));
  return out;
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
  check_kld(params.pose_twist_pf.kld, p + ".pose_twist_pf.kld");
  if (find_variant(params.variant) && !has_components(params.variant)) {
    // A plugin's world model is whole: there are no components to override.
    for (const auto& [key, value] : {std::pair{".localization", &params.localization}, std::pair{".ball", &params.ball},
                                     std::pair{".teammates", &params.teammates}}) {
      if (*value != "preset") {
        throw InputError(p + key + ": '" + *value + "' cannot override a component of variant " + params.variant +
                         ", which a plugin provides whole; allowed: preset");
      }
    }
    return;
  }
  resolve_components(params);
}

// ---- The registry of world models ---------------------------------------------------------------

namespace {

std::unique_ptr<WorldModelInterface> make_composed(const EstimatorParams& params, const WorldModelSetup& setup) {
  return std::make_unique<WorldModel>(params, setup);
}

std::vector<WorldModelEntry>& world_models() {
  static std::vector<WorldModelEntry> r = [] {
    std::vector<WorldModelEntry> builtins;
    for (const VariantPreset& v : variant_presets()) {
      if (!v.localization.empty()) builtins.push_back({v.name, v.description, make_composed});
    }
    return builtins;
  }();
  return r;
}

}  // namespace

void register_world_model(WorldModelRegistration registration) {
  world_models();  // the built-ins first
  if (!registration.make) throw InputError("world model " + registration.name + ": no factory");
  register_variant({registration.name, "", "", "", true, registration.description, false});
  WorldModelEntry entry{registration.name, registration.description, {}, std::move(registration.check_params)};
  entry.make = [make = std::move(registration.make), name = registration.name](const EstimatorParams& params,
                                                                               const WorldModelSetup& setup) {
    // The context owns nothing; make_variant keeps copies, so a model may call it at any time.
    const WorldModelContext context{
        setup, params.sensor_model, params.plugin_params_of(name), name,
        [params, setup, name](const std::string& variant) {
          if (variant == name) {
            throw InputError("world model " + name + ": make_variant cannot make its own variant");
          }
          EstimatorParams p = params;
          p.variant = variant;
          return make_world_model(p, setup);
        }};
    return make(context);
  };
  world_models().push_back(std::move(entry));
}

void register_variant_line(const VariantRegistration& line) {
  world_models();  // the built-ins first
  const VariantPreset* like = find_variant(line.like);
  if (!like || !like->builtin || like->localization.empty()) {
    std::vector<std::string> builtins;
    for (const VariantPreset& v : variant_presets())
      if (v.builtin) builtins.push_back(v.name);
    throw InputError("variant " + line.name + ": like '" + line.like +
                     "' is not allowed; allowed: a built-in variant, " + Choices(std::move(builtins)).describe());
  }
  VariantPreset preset = *like;
  preset.name = line.name;
  preset.description = line.description;
  preset.builtin = false;
  preset.thesis = false;
  if (!line.localization.empty()) preset.localization = line.localization;
  if (!line.ball.empty()) preset.ball = line.ball;
  if (!line.teammates.empty()) preset.teammates = line.teammates;
  const std::string where = "variant " + line.name;
  check_component(localizers(), where + ": localization", preset.localization);
  check_component(ball_trackers(), where + ": ball", preset.ball);
  check_component(teammate_trackers(), where + ": teammates", preset.teammates);
  register_variant(preset);
  world_models().push_back({line.name, line.description, make_composed});
}

const WorldModelEntry* find_world_model(std::string_view name) {
  for (const WorldModelEntry& r : world_models())
    if (r.name == name) return &r;
  return nullptr;
}

std::unique_ptr<WorldModelInterface> make_world_model(const EstimatorParams& params, const WorldModelSetup& setup) {
  for (const WorldModelEntry& r : world_models()) {
    if (r.name == params.variant) return r.make(params, setup);
  }
  make_components(params.variant);  // the error naming the variants there are
  throw InputError("estimators.variant: '" + params.variant + "' has no world model");
}

// ---- The world model ----------------------------------------------------------------------------

namespace {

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

// The (x, vx, y, vy) covariance of a ball estimate, row-major: the tracker's whole covariance if
// it keeps one, else the estimate's position and velocity blocks (no position-velocity terms).
std::array<double, 16> ball_covariance(const BallTracker& tracker, const ObjectEstimate& e) {
  std::array<double, 16> P;
  if (tracker.full_covariance(P)) return P;
  const Covariance& c = e.covariance;
  return {c.xx, 0, c.xy, 0, 0, c.vxvx, 0, c.vxvy, c.xy, 0, c.yy, 0, 0, c.vxvy, 0, c.vyvy};
}

// A robot estimate's covariance after dt of its motion model: the pose gains the twist's
// uncertainty integrated over dt and, like the twist, white-noise acceleration of intensities
// sigma_a^2 (linear) and sigma_alpha^2 (angular). The blocks have no cross terms, so a
// first-order propagation of each.
void predict_robot_covariance(Covariance& c, double dt, double sigma_a, double sigma_alpha) {
  const double dt2 = dt * dt, dt3 = dt2 * dt / 3.0, qa = sigma_a * sigma_a, qw = sigma_alpha * sigma_alpha;
  c.xx += dt2 * c.vxvx + qa * dt3;
  c.xy += dt2 * c.vxvy;
  c.yy += dt2 * c.vyvy + qa * dt3;
  c.theta += dt2 * c.omega + qw * dt3;
  c.vxvx += qa * dt;
  c.vyvy += qa * dt;
  c.omega += qw * dt;
}

std::string stream_name(RobotId self, const std::string& what) {
  return "world_model/" + std::to_string(self) + "/" + what;
}

}  // namespace

// One robot's world model: a localizer, a ball tracker and a teammate tracker from the registry,
// each with its own random stream.
struct WorldModel::Impl {
  Impl(const EstimatorParams& p, const WorldModelSetup& s)
      : params(p),
        setup(s),
        comp(resolve_components(p)),
        sensor_model(p.sensor_model),
        landmarks(shared_landmark_model(sensor_model, s.landmarks, s.field_half_extent_walls)),
        loc_rng(s.seed, stream_name(s.self, "localization")),
        ball_rng(s.seed, stream_name(s.self, "ball")),
        mates_rng(s.seed, stream_name(s.self, "teammates")),
        opponents_rng(s.seed, stream_name(s.self, "opponents")) {
    const ComponentContext context = ComponentContext::of(params, setup, sensor_model, *landmarks, comp.ball_walls);
    ball_walls = context.walls();
    localizer = find_component(localizers(), comp.localization)->make(context, loc_rng);
    ball = find_component(ball_trackers(), comp.ball)->make(context, ball_rng);
    mates = find_component(teammate_trackers(), comp.teammates)->make(context, mates_rng);
    opponents = find_component(opponent_trackers(), comp.opponents)->make(context, opponents_rng);
    self.pose = s.initial_pose;
  }

  void localize(const SensorFrame& f) {
    const double dt = has_frame ? to_seconds(f.t - self.t) : setup.period_s;
    const TimeNs start = f.t - seconds_to_ns(setup.period_s);
    localizer->update(f, !has_frame, dt, start);
    self = localizer->estimate();
    has_frame = true;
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

  // The teammates' estimated positions, but `skip`'s: the robots that may hide the ball from the
  // observer `skip` (a look by a teammate also has the own robot in it, `with_self`).
  void give_occluders(RobotId skip, bool with_self) {
    if (!ball->wants_occluders()) return;
    occluders.clear();
    if (with_self) occluders.push_back(self.pose.p);
    for (RobotId j = 0; j < setup.n_robots; ++j) {
      if (j == setup.self || j == skip) continue;
      Pose2 pose;
      Twist2 twist;
      TimeNs t = 0;
      if (mates->estimate(j, pose, twist, t, nullptr)) occluders.push_back(pose.p);
    }
    ball->occluders(occluders);
  }

  EstimatorParams params;
  WorldModelSetup setup;
  Components comp;
  BallWalls ball_walls;  ///< as the ball tracker has them, for the report-time prediction
  std::vector<Vec2> occluders;
  SensorModel sensor_model;
  std::shared_ptr<const LandmarkModel> landmarks;  ///< the run's map, shared by its robots
  Rng loc_rng, ball_rng, mates_rng, opponents_rng;
  std::unique_ptr<Localizer> localizer;
  std::unique_ptr<BallTracker> ball;
  std::unique_ptr<TeammateTracker> mates;
  std::unique_ptr<OpponentTracker> opponents;
  SelfEstimate self;
  bool has_frame = false;
  std::uint64_t frames = 0, messages = 0, messages_ignored = 0;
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
  ++m.frames;
  const ScopedPhase phase(run_phase::world_model);
  {
    const ScopedPhase p(run_phase::localization);
    m.localize(frame);
  }
  m.give_occluders(m.setup.self, false);
  {
    const ScopedPhase p(run_phase::ball);
    m.ball->take(frame.t, m.self.pose, frame.ball_seen, frame.ball);
  }
  {
    const ScopedPhase p(run_phase::teammates);
    m.mates->sightings(frame, m.self.pose);
  }
  {
    const ScopedPhase p(run_phase::opponents);
    m.opponents->look(frame.t, m.self.pose, frame.opponents, true);
  }
  broadcast.sender = m.setup.self;
  broadcast.stamp = frame.t;
  broadcast.pose = m.self.pose;
  broadcast.twist = m.self.twist;
  broadcast.ball_seen = frame.ball_seen;
  broadcast.ball = frame.ball;
  broadcast.ball_belief = BallBelief{};
  broadcast.opponents = frame.opponents;
  if (m.ball->fuses_beliefs()) {
    const ScopedPhase p(run_phase::ball);
    const ObjectEstimate e = m.ball->estimate(true);
    BallBelief& b = broadcast.ball_belief;
    b.valid = e.valid;
    b.t = e.data_t;
    b.x = {e.pose.p.x, e.velocity_in_field.x, e.pose.p.y, e.velocity_in_field.y};
    b.P = ball_covariance(*m.ball, e);
  }
}

void WorldModel::on_message(const TeammateMessage& message) {
  Impl& m = *impl_;
  ++m.messages;
  if (message.sender == m.setup.self || message.sender < 0 || message.sender >= m.setup.n_robots) {
    ++m.messages_ignored;
    return;
  }
  const ScopedPhase phase(run_phase::world_model);
  {
    const ScopedPhase p(run_phase::teammates);
    m.mates->message(message);
  }
  m.give_occluders(message.sender, true);
  {
    const ScopedPhase p(run_phase::ball);
    m.ball->message(message);
  }
  const ScopedPhase p(run_phase::opponents);
  m.opponents->look(message.stamp, message.pose, message.opponents, false);
}

void WorldModel::report(TimeNs now, bool with_covariance, Report& out) {
  const Impl& m = *impl_;
  const ScopedPhase phase(run_phase::world_model);
  out.self = m.robot_estimate(m.self.pose, m.self.twist, m.self.t, m.has_frame, now);
  if (m.has_frame && with_covariance) {
    const ScopedPhase p(run_phase::localization);
    out.self.has_covariance = true;
    out.self.covariance = m.localizer->covariance();
  }
  out.teammates.resize(static_cast<std::size_t>(m.setup.n_robots));
  for (int j = 0; j < m.setup.n_robots; ++j) {
    ObjectEstimate& e = out.teammates[static_cast<std::size_t>(j)];
    if (j == m.setup.self) {
      e = ObjectEstimate{};
      continue;
    }
    Pose2 pose;
    Twist2 twist;
    TimeNs t = 0;
    Covariance cov;
    bool valid = false;
    {
      const ScopedPhase p(run_phase::teammates);
      valid = m.mates->estimate(j, pose, twist, t, with_covariance ? &cov : nullptr);
    }
    e = m.robot_estimate(pose, twist, t, valid, now);
    e.has_covariance = valid && with_covariance;
    e.covariance = cov;
    if (e.has_covariance && m.comp.time_compensation && now > t) {
      const TeammatePfParams& tp = m.params.teammate_pf;
      predict_robot_covariance(e.covariance, to_seconds(now - t), tp.linear_acceleration_sigma,
                               tp.angular_acceleration_sigma);
    }
  }
  {
    const ScopedPhase p(run_phase::opponents);
    m.opponents->report(now, m.comp.time_compensation, with_covariance, out.opponents);
  }
  {
    const ScopedPhase p(run_phase::ball);
    out.ball = m.ball->estimate(with_covariance);
  }
  // Constant velocity from the data time to now (docs/thesis.md §4), the covariance with it.
  if (out.ball.valid && m.comp.time_compensation && now > out.ball.data_t) {
    const double dt = to_seconds(now - out.ball.data_t);
    ObjectEstimate& b = out.ball;
    b.pose.p += dt * b.velocity_in_field;
    const BallWalls& w = m.ball_walls;
    if (b.has_covariance) {
      const std::array<double, 16> full = ball_covariance(*m.ball, b);
      Eigen::Matrix4d P = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(full.data());
      const Eigen::Matrix4d A = BallKf::transition(dt);
      P = A * P * A.transpose() + BallKf::process_noise(m.ball->process_noise(), dt);
      Eigen::Vector4d x(b.pose.p.x, b.velocity_in_field.x, b.pose.p.y, b.velocity_in_field.y);
      if (w.on) bounce_state(x, P, w.bounds, w.restitution);
      b.pose.p = {x(0), x(2)};
      b.velocity_in_field = {x(1), x(3)};
      b.covariance.xx = P(0, 0), b.covariance.xy = P(0, 2), b.covariance.yy = P(2, 2);
      b.covariance.vxvx = P(1, 1), b.covariance.vxvy = P(1, 3), b.covariance.vyvy = P(3, 3);
    } else if (w.on) {
      bounce_point(b.pose.p, b.velocity_in_field, w.bounds, w.restitution);
    }
  }
}

void WorldModel::particles(std::vector<ParticleSample>& out) const {
  const Impl& m = *impl_;
  out.clear();
  if (m.has_frame) m.localizer->particles(out);
  m.ball->particles(out);
  m.mates->particles(out);
}

void WorldModel::add_counters(Counters& c) const {
  const Impl& m = *impl_;
  add_count(c, "frames", m.frames);
  add_count(c, "messages", m.messages);
  add_count(c, "messages_ignored", m.messages_ignored);
  m.localizer->add_counters(c);
  m.ball->add_counters(c);
  m.mates->add_counters(c);
  m.opponents->add_counters(c);
}

RobotId WorldModel::self() const { return impl_->setup.self; }

}  // namespace wmsim
