// The realism switches of the world: the physical ball, robots that play, dynamic robots and the
// wheel odometry they make lie.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/world.hpp"
#include "tests/physics/advance_period.hpp"

namespace wmsim {
namespace {

Scenario lone_robot_in_corner() {
  Scenario s;
  s.robots.team = {{"alpha", {{-4.5, -3.0}, 0.0}}};
  return s;
}

TEST(Realism, PhysicalBallDeceleratesAtTheConfiguredRate) {
  Scenario s = lone_robot_in_corner();
  s.ball.model = BallModel::physical;
  s.ball.rolling_deceleration = 0.5;
  World w(s);
  w.set_target(0, {{-4.5, -3.0}, 0.0}, true);
  w.set_ball({-4.0, 1.0}, {2.5, 0.0});  // stops after 6.25 m, clear of the far wall
  for (int k = 0; k < 100; ++k) advance_period(w, s);
  EXPECT_NEAR(norm(w.ball().velocity_in_field), 2.5 - 0.5 * 3.0, 1e-3);
  EXPECT_NEAR(w.ball().pose.p.x, -4.0 + 2.5 * 3.0 - 0.5 * 0.5 * 9.0, 0.02);
  for (int k = 0; k < 200; ++k) advance_period(w, s);  // then it comes to rest
  EXPECT_EQ(norm(w.ball().velocity_in_field), 0.0);
  EXPECT_EQ(w.ball_contacts(), 0);
}

TEST(Realism, PlayingRobotsKickTheBallFasterThanTheRandomWalk) {
  Scenario s;
  s.ball.model = BallModel::physical;
  s.robots.behaviour = Behaviour::play;
  World w(s);
  double max_ball_speed = 0;
  for (int k = 0; k < 120.0 / s.period; ++k) {
    advance_period(w, s);
    max_ball_speed = std::max(max_ball_speed, norm(w.ball().velocity_in_field));
    ASSERT_LE(std::abs(w.ball().pose.p.x) + s.ball.radius, s.field.wall_half_x() + 0.01);
    ASSERT_LE(std::abs(w.ball().pose.p.y) + s.ball.radius, s.field.wall_half_y() + 0.01);
  }
  EXPECT_GE(w.kicks(), 10);
  EXPECT_GT(max_ball_speed, 3.0);
  EXPECT_LE(max_ball_speed, s.robots.planner.kick_speed_max + 2 * s.robots.max_speed);
}

TEST(Realism, BallRobotCollisionConservesMomentum) {
  Scenario s = lone_robot_in_corner();
  s.robots.team[0].start = {{-3.0, 0.0}, 0.0};
  s.robots.dynamics = Dynamics::dynamic;
  s.ball.model = BallModel::physical;
  s.ball.rolling_deceleration = 0.0;
  s.ball.start = {0.0, 0.0};
  World w(s);
  // Cruising at full speed towards a far target: the drive adds nothing during the contact step.
  w.set_robot_velocity(0, {2.0, 0.0});
  w.set_target(0, {{4.9, 0.0}, 0.0}, true);
  const double m_r = s.robots.mass, m_b = s.ball.mass;
  for (int i = 0; i < 2000 && w.ball_contacts() == 0; ++i) {
    const Vec2 p_before = m_r * w.robot(0).velocity_in_field + m_b * w.ball().velocity_in_field;
    w.step();
    if (w.ball_contacts() > 0) {
      const Vec2 p_after = m_r * w.robot(0).velocity_in_field + m_b * w.ball().velocity_in_field;
      EXPECT_NEAR(p_after.x, p_before.x, 1e-3 * norm(p_before));
      EXPECT_NEAR(p_after.y, p_before.y, 1e-3 * norm(p_before));
      // The ball flew off faster than the robot: restitution 0.8 with m_b << m_r gives about 3.6 m/s.
      EXPECT_GT(w.ball().velocity_in_field.x, 3.0);
    }
  }
  EXPECT_EQ(w.ball_contacts(), 1);
}

// Ten minutes of dynamic robots: they stay within their limits by their own drive, and their wheel
// odometry slips when, and only when, they are pushed or blocked.
TEST(Realism, DynamicRobotsKeepTheirLimitsAndSlipOnlyOnContact) {
  Scenario s;
  s.robots.dynamics = Dynamics::dynamic;
  World w(s);
  const int n = w.robot_count();
  std::vector<BodyState> prev(static_cast<std::size_t>(n));
  std::vector<int> prev_contacts(static_cast<std::size_t>(n), 0);
  std::vector<long long> prev_touching(static_cast<std::size_t>(n), 0);
  std::vector<double> last_contact_t(static_cast<std::size_t>(n), -1e9);
  for (int i = 0; i < n; ++i) prev[static_cast<std::size_t>(i)] = w.robot(i);
  double max_free_accel = 0, max_free_speed = 0, max_free_slip = 0, max_slip = 0;
  int slipping_periods = 0, contacts = 0;
  for (int k = 1; k <= 600.0 / s.period; ++k) {
    advance_period(w, s);
    const double t = k * s.period;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const BodyState now = w.robot(i);
      const Pose2 wheels = w.take_wheel_odometry(i);
      const Pose2 truth = between(prev[ui].pose, now.pose);
      const double slip = norm(wheels.p - truth.p);
      const bool touched = w.robot_touching_steps(i) != prev_touching[ui];
      if (touched) last_contact_t[ui] = t;
      contacts += w.robot_contacts(i) - prev_contacts[ui];
      max_slip = std::max(max_slip, slip);
      slipping_periods += slip > 1e-3;
      if (!touched && t - last_contact_t[ui] > 2.0) {
        max_free_slip = std::max(max_free_slip, slip);
        max_free_accel = std::max(max_free_accel, norm(now.velocity_in_field - prev[ui].velocity_in_field) / s.period);
        max_free_speed = std::max(max_free_speed, norm(now.velocity_in_field));
      }
      prev[ui] = now;
      prev_contacts[ui] = w.robot_contacts(i);
      prev_touching[ui] = w.robot_touching_steps(i);
    }
  }
  EXPECT_GT(contacts, 20);
  EXPECT_LE(max_free_speed, s.robots.max_speed + 1e-4);
  EXPECT_GT(max_free_speed, 0.9 * s.robots.max_speed);
  EXPECT_LE(max_free_accel, s.robots.max_acceleration + 1e-3);
  EXPECT_LT(max_free_slip, 1e-3) << "odometry slipped without a contact";
  EXPECT_GT(max_slip, 5e-3) << "contacts never made odometry slip";
  EXPECT_GT(slipping_periods, 0);
}

TEST(Realism, PushedRobotsWheelsDoNotSeeThePush) {
  Scenario s;
  s.robots.team = {{"alpha", {{-1.0, 0.0}, 0.0}}, {"beta", {{0.5, 0.0}, 0.0}}};
  s.robots.dynamics = Dynamics::dynamic;
  s.ball.start = {0.0, 3.0};
  s.ball.acceleration_variance = 0.0;
  World w(s);
  w.set_target(1, {{0.5, 0.0}, 0.0}, true);  // beta stands still
  w.set_robot_velocity(0, {2.0, 0.0});       // alpha rams it
  w.set_target(0, {{4.9, 0.0}, 0.0}, true);
  const Pose2 beta_start = w.robot(1).pose;
  for (int i = 0; i < 200 && w.robot_contacts(1) == 0; ++i) w.step();
  ASSERT_EQ(w.robot_contacts(1), 1);
  for (int i = 0; i < 6; ++i) w.step();
  const Pose2 truth = between(beta_start, w.robot(1).pose);
  const Pose2 wheels = w.take_wheel_odometry(1);
  EXPECT_GT(truth.p.x, 0.01);                          // beta was pushed ...
  EXPECT_GT(truth.p.x - wheels.p.x, 0.8 * truth.p.x);  // ... and its wheels hardly saw it
}

TEST(Realism, KinematicWheelOdometryMatchesTruthAwayFromCollisions) {
  Scenario s;
  s.sensors.odometry.source = OdometrySource::wheels;
  World w(s);
  std::vector<Pose2> prev = {w.robot(0).pose, w.robot(1).pose, w.robot(2).pose};
  std::vector<int> stops = {0, 0, 0};
  double max_err = 0;
  for (int k = 0; k < 6000; ++k) {
    advance_period(w, s);
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const Pose2 wheels = w.take_wheel_odometry(i), truth = between(prev[ui], w.robot(i).pose);
      if (w.collision_stops(i) == stops[ui]) max_err = std::max(max_err, norm(wheels.p - truth.p));
      prev[ui] = w.robot(i).pose;
      stops[ui] = w.collision_stops(i);
    }
  }
  EXPECT_LT(max_err, 1e-4);
}

}  // namespace
}  // namespace wmsim
