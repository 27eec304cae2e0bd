#pragma once
// The Box2D world of docs/thesis.md §1: a walled field, robots driven by their planners
// (physics/planner.hpp), and the ball. It produces the ground truth every other component is
// scored against: it executes each planner's command, detects collisions and contacts, and tells
// the planners of them.
//
// The thesis world (the defaults): robots are kinematic bodies following the planner exactly,
// within their speed and acceleration limits; robot-robot and robot-wall collisions are detected
// geometrically before each step, and a robot that would collide stops dead and picks a new target
// leading out of the collision. Robots keep a ball's width away from the walls, so the ball can
// never be pinned into a wall. The ball is a dynamic body on a random walk, bouncing off walls and
// robots.
//
// Realism switches (each independent): robots.dynamics = dynamic makes robots bodies with mass,
// driven by impulses within their acceleration limits, so they push each other and the ball and are
// re-planned on contact; robots.behaviour = play makes them chase, dribble and kick the ball;
// ball.model = physical makes the ball roll freely under rolling resistance. The wheel odometry
// (take_wheel_odometry) is the motion the drive commanded, which differs from the true motion
// exactly when a robot is pushed or blocked.
//
// Opponents (scenario.opponents, none in the thesis world) are bodies like the robots, created
// after them and moved by the same planner with their own parameters (radius, mass, limits,
// planner, dynamics, behaviour, starts). Every check between bodies covers both teams: kinematic
// bodies stop before touching a body of either team (their radii summed), a contact re-plans
// each dynamic body involved, and kicks by opponents that play count in kicks(). The robots keep
// indices 0 to robot_count() - 1 everywhere; opponents have opponent_* functions of their own.

#include <memory>
#include <vector>

#include "base/geometry.hpp"
#include "base/rng.hpp"
#include "model/params.hpp"
#include "physics/planner.hpp"
#include "wmsim/types.hpp"

class b2Body;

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
  // The per-period part of the ball model, called by the run loop at every period tick after the
  // first: the random walk's velocity increment (docs/thesis.md §1). The physical ball has none.
  void tick_period(double period_s);

  TimeNs time() const { return t_ns_; }
  int robot_count() const { return n_team_; }
  BodyState robot(int i) const;
  BodyState ball() const;
  // The opposing team: opponent k of scenario.opponents.team.
  int opponent_count() const { return static_cast<int>(robots_.size()) - n_team_; }
  BodyState opponent(int k) const;

  // The displacement robot i's wheels were driven through since the previous call, in the robot
  // frame of then, as wheel odometry measures it (dead reckoning of the commanded motion).
  Pose2 take_wheel_odometry(int i);

  // The planner's current target of robot i, and a way to set it (tests, scripted scenarios).
  // A held robot stays at its target once there instead of drawing a new one (until it collides).
  Pose2 target(int i) const { return robots_[static_cast<std::size_t>(i)].planner.target(); }
  void set_target(int i, const Pose2& target, bool hold = false);
  Pose2 opponent_target(int k) const { return robots_[opponent_index(k)].planner.target(); }
  void set_opponent_target(int k, const Pose2& target, bool hold = false);
  // How many times robot i (opponent k) has been re-planned for a collision so far.
  int collision_stops(int i) const { return robots_[static_cast<std::size_t>(i)].planner.collision_stops(); }
  int opponent_collision_stops(int k) const { return robots_[opponent_index(k)].planner.collision_stops(); }
  // Contacts begun by robot i (opponent k) with anything (walls, bodies of either team, the ball),
  // and by the ball.
  int robot_contacts(int i) const { return robots_[static_cast<std::size_t>(i)].contacts; }
  int opponent_contacts(int k) const { return robots_[opponent_index(k)].contacts; }
  // Physics steps so far at whose end robot i was touching something.
  long long robot_touching_steps(int i) const { return robots_[static_cast<std::size_t>(i)].touching_steps; }
  int ball_contacts() const { return ball_contacts_; }
  // Kicks made so far (behaviour play), by robots and opponents.
  int kicks() const { return kicks_; }
  // Teleports the ball / sets a robot's velocity (tests).
  void set_ball(Vec2 position, Vec2 velocity);
  void set_robot_velocity(int i, Vec2 velocity_in_field);
  // Moves robot i to `pose`, at rest, as if carried there (a kidnapped robot); its wheels do not
  // turn, and it picks a new target.
  void teleport_robot(int i, const Pose2& pose);
  void teleport_opponent(int k, const Pose2& pose);
  // The place nearest to `want` where body `who` fits: inside the walls and clear of every other
  // body of both teams and the ball. `who` is robot i's index i, opponent_body(k) for opponent k,
  // or -1 for the ball. `want` itself when it is free; otherwise the first free point on rings
  // around it (deterministic), so a scripted teleport never merges two bodies.
  Vec2 free_position(Vec2 want, int who) const;
  int opponent_body(int k) const { return n_team_ + k; }

 private:
  // A body of either team and its planner.
  struct Robot {
    Planner planner;  // with its team's parameters: scenario_.robots or scenario_.opponents
    b2Body* body = nullptr;
    int contacts = 0;
    long long touching_steps = 0;
    bool touching = false;  // at the end of the last step
    Pose2 wheel_pose;       // dead reckoning of the commanded motion
    Pose2 wheel_taken;      // wheel_pose at the previous take_wheel_odometry
    const RobotsParams& params() const { return planner.params(); }
    bool dynamic() const { return planner.dynamic(); }
  };
  struct Impl;
  friend struct Impl;

  std::size_t opponent_index(int k) const { return static_cast<std::size_t>(n_team_ + k); }
  static BodyState state_of(const Robot& r);
  void teleport(Robot& r, const Pose2& pose);
  void escape(Robot& r, Vec2 away, bool stop_dead);
  void on_contact(int body_a, int body_b_or_minus, Vec2 away_for_a);
  Vec2 ball_position() const;

  const Scenario scenario_;  // a copy: the object never depends on the caller keeping its scenario alive
  PlannerField field_;
  std::unique_ptr<Impl> impl_;
  std::vector<Robot> robots_;  // the team, then the opponents; index = fixture tag - kRobotTag
  int n_team_;
  Rng ball_rng_;
  bool physical_ball_;
  int ball_contacts_ = 0;
  int kicks_ = 0;
  TimeNs t_ns_ = 0;
  TimeNs step_ns_;
  double step_s_;
};

}  // namespace wmsim
