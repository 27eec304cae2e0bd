#pragma once
// One robot's planner (docs/thesis.md §1): it drives to random target poses inside the walls,
// within the robot's speed and acceleration limits, and heads away from whatever it ran into;
// with behaviour play it also chases the ball and kicks it towards a random point of the field.
// It decides the commanded motion only: physics::World executes it in Box2D, detects the
// collisions and tells the planner of them.

#include <optional>

#include "base/rng.hpp"
#include "model/params.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

// What a planner knows of the field: the walls and the lines, and the ball's size.
struct PlannerField {
  double wall_half_x = 0.0, wall_half_y = 0.0;  ///< m
  double length = 0.0, width = 0.0;             ///< m, inside the lines
  double ball_radius = 0.0;                     ///< m

  static PlannerField of(const Scenario& s) {
    return {s.field.wall_half_x(), s.field.wall_half_y(), s.field.length, s.field.width, s.ball.radius};
  }
  // Where the centre of a body of this radius may be: the walls less the radius and a ball's width
  // (so the ball is never pinned into a wall).
  Vec2 free_half_extent(double radius) const;
  Vec2 clamp_to_free(Vec2 p, double radius) const;
};

class Planner {
 public:
  // A robot of `params` (its team's) starting at `start`, drawing from `rng` (its own stream).
  Planner(const RobotsParams& params, const PlannerField& field, const Pose2& start, Rng rng);

  // A new leg: a random target or, playing, a chase of the ball at `ball`.
  void new_leg(Vec2 ball);
  // One physics step of dt seconds from the body's pose (its angle as Box2D has it, not wrapped)
  // and motion: updates the commanded velocity and yaw rate. `touching`: the body touched
  // something at the end of the previous step (a dynamic body's wheels then keep their command).
  // Returns the ball's new velocity if the robot kicked it.
  std::optional<Vec2> plan(const Pose2& body, Vec2 body_velocity, double body_omega, bool touching, Vec2 ball,
                           double dt);
  // A collision at `position`: head off within +-60 degrees of `away`, at once (`stop_dead`: the
  // command drops to rest first).
  void escape(Vec2 position, Vec2 away, bool stop_dead);
  // A target of its own (tests, scripted scenarios); `hold` keeps the robot there once reached.
  void set_target(const Pose2& target, bool hold);
  // Carried to a new place, at rest: the command drops to rest and a new leg starts.
  void carried(Vec2 ball);

  bool dynamic() const { return params_->dynamics == Dynamics::dynamic; }
  const RobotsParams& params() const { return *params_; }
  const Pose2& target() const { return target_; }
  Vec2 velocity() const { return velocity_; }  ///< commanded, field frame, m/s
  double omega() const { return omega_; }      ///< commanded, rad/s
  int collision_stops() const { return collision_stops_; }

 private:
  enum class Mode { roam, chase };
  bool play() const { return params_->behaviour == Behaviour::play; }
  void chase(Vec2 ball);

  const RobotsParams* params_;
  PlannerField field_;
  Rng rng_;
  Pose2 target_;
  Mode mode_ = Mode::roam;
  Vec2 kick_target_;
  Vec2 velocity_;
  double omega_ = 0.0;
  double leg_time_ = 0.0;
  int collision_stops_ = 0;
  bool hold_ = false;
};

}  // namespace wmsim
