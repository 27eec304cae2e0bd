#include "physics/world.hpp"
#include "tests/physics/advance_period.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim {
namespace {

TEST(World, TenMinutesStayInsideWallsAndWithinLimits) {
  const Scenario s;
  World w(s);
  const int periods = static_cast<int>(600.0 / s.period);
  const double hx = s.field.wall_half_x(), hy = s.field.wall_half_y();
  std::vector<BodyState> prev(3);
  std::vector<int> prev_stops(3, 0);
  for (int i = 0; i < 3; ++i) prev[static_cast<std::size_t>(i)] = w.robot(i);
  double max_speed = 0, max_accel = 0, max_omega = 0, max_alpha = 0, max_ball_speed = 0;
  int intervals_checked = 0;
  for (int k = 0; k < periods; ++k) {
    advance_period(w, s);
    const BodyState b = w.ball();
    ASSERT_LE(std::abs(b.pose.p.x) + s.ball.radius, hx + 0.01) << "ball through a wall at period " << k;
    ASSERT_LE(std::abs(b.pose.p.y) + s.ball.radius, hy + 0.01) << "ball through a wall at period " << k;
    max_ball_speed = std::max(max_ball_speed, norm(b.velocity_in_field));
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const BodyState r = w.robot(i);
      ASSERT_LE(std::abs(r.pose.p.x) + s.robots.radius, hx) << "robot through a wall";
      ASSERT_LE(std::abs(r.pose.p.y) + s.robots.radius, hy) << "robot through a wall";
      for (int j = 0; j < i; ++j)
        ASSERT_GE(norm(r.pose.p - w.robot(j).pose.p), 2 * s.robots.radius - 0.02) << "robots overlap";
      max_speed = std::max(max_speed, norm(r.velocity_in_field));
      max_omega = std::max(max_omega, std::abs(r.omega));
      // Acceleration over the period, except where a collision stop (a contact impulse) happened.
      if (w.collision_stops(i) == prev_stops[ui]) {
        max_accel = std::max(max_accel, norm(r.velocity_in_field - prev[ui].velocity_in_field) / s.period);
        max_alpha = std::max(max_alpha, std::abs(r.omega - prev[ui].omega) / s.period);
        ++intervals_checked;
      }
      prev[ui] = r;
      prev_stops[ui] = w.collision_stops(i);
    }
  }
  EXPECT_LE(max_speed, s.robots.max_speed + 1e-5);
  EXPECT_GT(max_speed, 0.9 * s.robots.max_speed);  // the robots do use their speed
  EXPECT_LE(max_accel, s.robots.max_acceleration + 1e-3);
  EXPECT_LE(max_omega, s.robots.max_angular_speed + 1e-5);
  EXPECT_LE(max_alpha, s.robots.max_angular_acceleration + 1e-3);
  EXPECT_LE(max_ball_speed, s.ball.max_speed + 1e-5);
  EXPECT_GT(intervals_checked, 3 * periods * 9 / 10);
}

TEST(World, BallIncrementVarianceMatchesRandomWalk) {
  // No speed cap in reach, so increments are not truncated; intervals with contacts are left out.
  Scenario s;
  s.ball.max_speed = 100.0;
  s.ball.start_velocity = {0, 0};
  World w(s);
  const int periods = static_cast<int>(600.0 / s.period);
  double sum = 0, sum_sq = 0;
  long n = 0;
  Vec2 v_prev = w.ball().velocity_in_field;
  int contacts = w.ball_contacts();
  for (int k = 0; k < periods; ++k) {
    advance_period(w, s);
    const Vec2 v = w.ball().velocity_in_field;
    // The increment of period k is the velocity change across it, when no contact interfered.
    if (w.ball_contacts() == contacts && k > 0) {
      for (double d : {v.x - v_prev.x, v.y - v_prev.y}) {
        sum += d;
        sum_sq += d * d;
        ++n;
      }
    }
    contacts = w.ball_contacts();
    v_prev = v;
  }
  const double var_expected = s.ball.acceleration_variance * s.period;
  const double mean = sum / static_cast<double>(n);
  const double var = sum_sq / static_cast<double>(n) - mean * mean;
  ASSERT_GT(n, 20000);
  // Gaussian increments: the sample variance has standard error var sqrt(2/n); 5 sigma.
  EXPECT_NEAR(var, var_expected, 5.0 * var_expected * std::sqrt(2.0 / static_cast<double>(n)));
  EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(var_expected / static_cast<double>(n)));
}

TEST(World, BallRolledAtAWallComesBack) {
  Scenario s;
  s.ball.acceleration_variance = 0.0;
  s.robots.team = {{"alpha", {{-4.0, -3.0}, 0.0}}};
  World w(s);
  w.set_target(0, {{-4.0, -3.0}, 0.0}, /*hold=*/true);
  w.set_ball({4.5, 0.5}, {1.5, 0.0});
  for (int k = 0; k < 100; ++k) advance_period(w, s);  // 3 s: 0.9 m to the wall and back
  const BodyState b = w.ball();
  EXPECT_LT(b.velocity_in_field.x, -1.0);  // restitution 0.8: about -1.2 m/s
  EXPECT_NEAR(b.velocity_in_field.x, -1.5 * s.ball.restitution, 0.05);
  EXPECT_LT(b.pose.p.x, 4.5);
  EXPECT_GE(w.ball_contacts(), 1);
}

TEST(World, BallBouncesOffARobot) {
  Scenario s;
  s.ball.acceleration_variance = 0.0;
  s.robots.team = {{"alpha", {{2.0, 0.0}, 0.0}}};
  World w(s);
  w.set_target(0, {{2.0, 0.0}, 0.0}, /*hold=*/true);
  w.set_ball({0.0, 0.0}, {1.0, 0.0});
  for (int k = 0; k < 100; ++k) advance_period(w, s);
  EXPECT_LT(w.ball().velocity_in_field.x, -0.5);
  EXPECT_LT(w.ball().pose.p.x, 1.6);
}

TEST(World, RobotsDrivenIntoEachOtherStopAndReplanAway) {
  Scenario s;
  s.robots.team = {{"alpha", {{-1.0, 0.0}, 0.0}}, {"beta", {{1.0, 0.0}, kPi}}};
  s.ball.start = {0.0, 3.0};
  s.ball.acceleration_variance = 0.0;
  World w(s);
  w.set_target(0, {{2.0, 0.0}, 0.0}, /*hold=*/true);
  w.set_target(1, {{-2.0, 0.0}, kPi});
  int k = 0;
  while ((w.collision_stops(0) == 0 || w.collision_stops(1) == 0) && k < 1000) {
    w.step();
    ++k;
    ASSERT_GE(norm(w.robot(0).pose.p - w.robot(1).pose.p), 2 * s.robots.radius - 1e-3);
  }
  ASSERT_GT(w.collision_stops(0), 0);
  ASSERT_GT(w.collision_stops(1), 0);
  for (int i = 0; i < 2; ++i) {
    const Vec2 p = w.robot(i).pose.p, other = w.robot(1 - i).pose.p;
    // The new target leads out of the collision: away from the other robot.
    EXPECT_GT(dot(w.target(i).p - p, p - other), 0.0) << "robot " << i;
  }
  // And they do get apart.
  for (int j = 0; j < 200; ++j) w.step();
  EXPECT_GT(norm(w.robot(0).pose.p - w.robot(1).pose.p), 2 * s.robots.radius + 0.1);
}

TEST(World, SameSeedSameMotionOtherSeedDifferent) {
  Scenario s;
  World a(s), b(s);
  s.seed = 2;
  World c(s);
  for (int k = 0; k < 500; ++k) {
    advance_period(a, s);
    advance_period(b, s);
    advance_period(c, s);
  }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.robot(i).pose, b.robot(i).pose);
  EXPECT_EQ(a.ball().pose, b.ball().pose);
  EXPECT_NE(a.robot(0).pose, c.robot(0).pose);
}

}  // namespace
}  // namespace wmsim
