#pragma once
// The parts a world model is composed of, each behind a small interface, and the registry that
// makes them by name (docs/thesis.md §4, §5). A variant (model/variants.hpp) names one localizer, one ball
// tracker and one teammate tracker; `estimators.localization`, `.ball` and `.teammates` override
// single choices by these names. Adding a ball filter is one new file with its class and factory
// plus one line in ball_trackers() (estimators/registry.cpp).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "model/messages.hpp"
#include "base/rng.hpp"
#include "base/time.hpp"
#include "estimators/ball_walls.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/sensor_model.hpp"
#include "estimators/world_model.hpp"

namespace wmsim {

// What every component of one robot's world model is built from.
struct ComponentContext {
  const EstimatorParams& params;
  const WorldModelSetup& setup;
  const SensorModel& sensor_model;
  const LandmarkModel& landmarks;  ///< the map, shared by the localizers of one world model
  Vec2 robot_bounds;               ///< m: half extents a robot's centre stays within
  Vec2 ball_bounds;                ///< m: the same for the ball's centre
  bool ball_walls = false;         ///< the ball's predictions respect the walls (estimators/ball_walls.hpp)

  // The walls as the ball filters take them.
  BallWalls walls() const { return {ball_walls, ball_bounds, params.ball_wall_restitution}; }

  // The context of one robot's world model: the bounds are the setup's walls less the robot's and
  // the ball's radius.
  static ComponentContext of(const EstimatorParams& params, const WorldModelSetup& setup,
                             const SensorModel& sensor_model, const LandmarkModel& landmarks, bool ball_walls = false) {
    const Vec2 w = setup.field_half_extent_walls;
    return {params,
            setup,
            sensor_model,
            landmarks,
            {w.x - setup.robot_radius, w.y - setup.robot_radius},
            {w.x - setup.ball_radius, w.y - setup.ball_radius},
            ball_walls};
  }
};

// Own localization from the own sensor frames.
class Localizer {
 public:
  virtual ~Localizer() = default;
  // The first frame of the match (first == true) starts the estimate at the setup's initial pose
  // at `start`; dt is the time since the previous frame.
  virtual void update(const SensorFrame& frame, bool first, double dt, TimeNs start) = 0;
  virtual const SelfEstimate& estimate() const = 0;
  // The estimate's covariance at its data time (field frame).
  virtual Covariance covariance() const = 0;
  // Appends the particles (filter ParticleSample::kSelf), if it has any.
  virtual void particles(std::vector<ParticleSample>&) const {}
};

// The ball, from every observer's look at it (the own frames and the teammates' messages).
class BallTracker {
 public:
  virtual ~BallTracker() = default;
  // One observer's look at the ball at t: seen or not, and where in the observer's frame.
  virtual void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) = 0;
  // A teammate's message: by default its look at the ball (take); a tracker that fuses the
  // teammates' estimates instead reads message.ball_belief.
  virtual void message(const TeammateMessage& m) { take(m.stamp, m.pose, m.ball_seen, m.ball); }
  // Whether take() wants the robots that may hide the ball from the next look's observer; if so,
  // the world model calls occluders() before each take() with their estimated positions.
  virtual bool wants_occluders() const { return false; }
  virtual void occluders(const std::vector<Vec2>& /*robots_in_field*/) {}
  // The whole (x, vx, y, vy) covariance of the newest estimate, row-major, if the tracker keeps it
  // (a Kalman filter); false leaves the world model to the estimate's position and velocity blocks.
  virtual bool full_covariance(std::array<double, 16>& /*P*/) const { return false; }
  // The white-noise acceleration intensity q of the tracker's motion model, (m/s)^2/s: the world
  // model predicts the covariance with it from the data time to the report time.
  virtual double process_noise() const { return 0.0; }
  // Whether it fuses the teammates' estimates (message.ball_belief), which the world models then
  // broadcast.
  virtual bool fuses_beliefs() const { return false; }
  // The newest estimate, at its data time, with its covariance if `with_covariance`.
  virtual ObjectEstimate estimate(bool with_covariance) const = 0;
  virtual void particles(std::vector<ParticleSample>&) const {}
  virtual void add_counters(WorldModelCounters&) const {}
};

// The teammates, from their messages and the own sightings of them.
class TeammateTracker {
 public:
  virtual ~TeammateTracker() = default;
  virtual void message(const TeammateMessage& m) = 0;
  // The own frame's (unlabeled) teammate sightings, seen from `self`.
  virtual void sightings(const SensorFrame& frame, const Pose2& self) = 0;
  // Teammate j's newest pose and twist (body frame) at its data time t, and, if `covariance` is
  // not null, their covariance (field frame); false if none yet.
  virtual bool estimate(RobotId j, Pose2& pose, Twist2& twist, TimeNs& t, Covariance* covariance) const = 0;
  virtual void particles(std::vector<ParticleSample>&) const {}
  virtual void add_counters(WorldModelCounters&) const {}
};

// A registered component: its name (as estimators.* keys give it), what it is, how to make it
// (with the world model's random stream for it) and what it allocates (sim/memory.cpp).
template <class Interface>
struct ComponentEntry {
  std::string_view name;
  std::string_view description;
  std::unique_ptr<Interface> (*make)(const ComponentContext& context, Rng& rng);
  // Bytes of one robot's component, for a team of n_robots; keys: the scenario keys behind it.
  double (*memory)(const EstimatorParams& params, int n_robots);
  std::string_view memory_keys;
};

const std::vector<ComponentEntry<Localizer>>& localizers();
const std::vector<ComponentEntry<BallTracker>>& ball_trackers();
const std::vector<ComponentEntry<TeammateTracker>>& teammate_trackers();

// The names of a registry's components, in its order.
template <class Interface>
std::vector<std::string> component_names(const std::vector<ComponentEntry<Interface>>& registry) {
  std::vector<std::string> names;
  for (const auto& e : registry) names.emplace_back(e.name);
  return names;
}

template <class Interface>
const ComponentEntry<Interface>* find_component(const std::vector<ComponentEntry<Interface>>& registry,
                                                std::string_view name) {
  for (const auto& e : registry)
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace wmsim
