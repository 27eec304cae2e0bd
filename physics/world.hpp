#pragma once
// The Box2D world of SPEC §1: a walled field, robots driven by the random target-pose planner, and
// the random-walk ball. It produces the ground truth every other component is scored against.
//
// Robots are Box2D kinematic bodies following the planner exactly, within their speed and
// acceleration limits; the ball is a dynamic body that bounces off walls and robots. Robot-robot
// and robot-wall collisions are detected geometrically before each step: a robot that would
// collide stops where it is and picks a new target leading out of the collision. Robots keep a
// ball's width away from the walls, so the ball can never be pinned into a wall.

#include <memory>
#include <vector>

#include "core/geometry.hpp"
#include "core/params.hpp"
#include "core/rng.hpp"
#include "core/time.hpp"

namespace wmsim {

struct BodyState {
  Pose2 pose;              ///< pose in the field (the ball's theta is 0)
  Vec2 velocity_in_field;  ///< m/s
  double omega = 0.0;      ///< rad/s
};

class World {
 public:
  explicit World(const Scenario& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Advances by one physics step (scenario.physics_step).
  void step();
  // The ball's random-walk increment (SPEC §1), applied once per period by the run loop.
  void apply_ball_random_walk(double period_s);

  TimeNs time() const { return t_ns_; }
  int robot_count() const { return static_cast<int>(robots_.size()); }
  BodyState robot(int i) const;
  BodyState ball() const;

  // The planner's current target of robot i, and a way to set it (tests, scripted scenarios).
  // A held robot stays at its target once there instead of drawing a new one (until it collides).
  Pose2 target(int i) const { return robots_[static_cast<std::size_t>(i)].target; }
  void set_target(int i, const Pose2& target, bool hold = false);
  // How many times robot i has stopped for a collision so far.
  int collision_stops(int i) const { return robots_[static_cast<std::size_t>(i)].collision_stops; }
  // Total ball contacts (with walls or robots) so far, counted at the start of each contact.
  int ball_contacts() const;
  // Teleports the ball (tests).
  void set_ball(Vec2 position, Vec2 velocity);

 private:
  struct Robot {
    Pose2 target;
    Vec2 velocity;        // commanded, field frame
    double omega = 0.0;   // commanded
    double leg_time = 0.0;
    int collision_stops = 0;
    bool hold = false;
    Rng rng;
    void* body = nullptr;  // b2Body*
  };
  struct Impl;

  void plan(Robot& r, double dt);
  void new_random_target(Robot& r);
  void escape(Robot& r, Vec2 away);
  // Where a robot centre may be: the walls less the robot radius and a ball's width.
  Vec2 free_half_extent() const;

  const Scenario& scenario_;
  std::unique_ptr<Impl> impl_;
  std::vector<Robot> robots_;
  Rng ball_rng_;
  TimeNs t_ns_ = 0;
  TimeNs step_ns_;
  double step_s_;
};

}  // namespace wmsim
