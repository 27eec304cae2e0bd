#pragma once
// The parts a world model is composed of, each behind a small interface: own localization, the
// ball, the teammates and the opponents. The built-in variants are compositions of wmsim's own
// components; a plugin may bring any one of them (wmsim/world_model.hpp, PluginRegistry) and
// compose it with the built-ins by a variant line, or set it with estimators.localization, .ball,
// .teammates or .opponents.
//
// A component is called for its robot from one thread, in the order its world model receives the
// data (wmsim/world_model.hpp); it must be deterministic given its seed.

#include <array>
#include <cstdint>
#include <vector>

#include "wmsim/types.hpp"

namespace wmsim {

// Own localization from the own sensor frames.
class Localizer {
 public:
  virtual ~Localizer() = default;
  // The first frame of the match (first == true) starts the estimate at the setup's initial pose
  // at `start`; dt is the time since the previous frame, s.
  virtual void update(const SensorFrame& frame, bool first, double dt, TimeNs start) = 0;
  virtual const SelfEstimate& estimate() const = 0;
  // The estimate's covariance at its data time (field frame).
  virtual Covariance covariance() const = 0;
  // Appends the particles (filter ParticleSample::kSelf), if it has any.
  virtual void particles(std::vector<ParticleSample>&) const {}
  virtual void add_counters(Counters&) const {}
};

// The ball, from every observer's look at it (the own frames and the teammates' messages).
class BallTracker {
 public:
  virtual ~BallTracker() = default;
  // One observer's look at the ball at t: seen or not, and where in the observer's frame; the
  // observer's pose is its own estimate (the own localization's, or the teammate's message's).
  virtual void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) = 0;
  // A teammate's message: by default its look at the ball (take); a tracker that fuses the
  // teammates' estimates instead reads message.ball_belief.
  virtual void message(const TeammateMessage& m) { take(m.stamp, m.pose, m.ball_seen, m.ball); }
  // Whether take() wants the robots that may hide the ball from the next look's observer; if so,
  // the world model calls occluders() before each take() with their estimated positions. Asked
  // before each look.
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
  // The newest estimate, at its data time, with its covariance if `with_covariance`. The world
  // model predicts it to the report time (constant velocity) where its variant does that.
  virtual ObjectEstimate estimate(bool with_covariance) const = 0;
  // Appends the particles (filter ParticleSample::kBall), if it has any.
  virtual void particles(std::vector<ParticleSample>&) const {}
  virtual void add_counters(Counters&) const {}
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
  // Appends the particles (filter: the teammate's RobotId), if it has any.
  virtual void particles(std::vector<ParticleSample>&) const {}
  virtual void add_counters(Counters&) const {}
};

// The opponents as a set of tracks, from unlabeled sightings of robots in the other team's
// colour, the own and the teammates'.
class OpponentTracker {
 public:
  virtual ~OpponentTracker() = default;
  // One look by one observer at time t: its estimated pose (field frame) and the opponents it saw
  // (its robot frame; possibly none: a look that saw nothing is evidence too). `own`: the robot's
  // own look, stamps increasing; otherwise a teammate's, which may be late and out of order.
  virtual void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings_in_observer, bool own) = 0;
  // The tracks to report at `now`: predicted from their data time to now if `predict`, with their
  // covariances if `with_covariance`. `out` keeps its capacity between calls.
  virtual void report(TimeNs now, bool predict, bool with_covariance, std::vector<OpponentTrack>& out) const = 0;
  virtual void add_counters(Counters&) const {}
};

// What a plugin's component is made from. The references are valid during the factory call only:
// a component copies what it keeps.
struct ComponentSetup {
  const WorldModelSetup& setup;
  const AssumedSensorModel& sensor_model;  ///< the scenario's estimators.sensor_model
  const PluginParams& params;              ///< its plugins.NAME section, accepted by its check_params
  std::uint64_t seed;                      ///< of its own random stream, derived from setup.seed and its role
  Vec2 robot_bounds;                       ///< m: half extents a robot's centre stays within
  Vec2 ball_bounds;                        ///< m: the same for the ball's centre
};

}  // namespace wmsim
