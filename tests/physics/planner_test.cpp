// The planner alone, without Box2D: the body is moved exactly as commanded.
#include "physics/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim {
namespace {

struct Driven {
  Scenario scenario;
  PlannerField field = PlannerField::of(scenario);
  Planner planner{scenario.robots, field, {{0.0, 0.0}, 0.0}, Rng(7, "planner/test")};
  Pose2 body{{0.0, 0.0}, 0.0};
  Vec2 ball{1.0, 1.0};

  // One step of dt: the body follows the command exactly (a kinematic robot with nothing in its way).
  void step(double dt) {
    planner.plan(body, planner.velocity(), planner.omega(), false, ball, dt);
    body.p += dt * planner.velocity();
    body.theta += dt * planner.omega();
  }
};

TEST(Planner, CommandsStayWithinTheSpeedAndAccelerationLimits) {
  Driven d;
  const RobotsParams& rp = d.scenario.robots;
  const double dt = d.scenario.physics_step;
  Vec2 v_before;
  double w_before = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 100 s
    d.step(dt);
    const Vec2 v = d.planner.velocity();
    ASSERT_LE(norm(v), rp.max_speed + 1e-9) << "step " << k;
    ASSERT_LE(norm(v - v_before), rp.max_acceleration * dt + 1e-9) << "step " << k;
    ASSERT_LE(std::abs(d.planner.omega() - w_before), rp.max_angular_acceleration * dt + 1e-9) << "step " << k;
    v_before = v;
    w_before = d.planner.omega();
  }
}

TEST(Planner, RoamingTargetsLieInsideTheFreeAreaAndAreReached) {
  Driven d;
  const Vec2 h = d.field.free_half_extent(d.scenario.robots.radius);
  const double m = d.scenario.robots.planner.target_margin;
  int legs = 0;
  Pose2 last = d.planner.target();
  for (int k = 0; k < 40000; ++k) {  // 200 s
    d.step(d.scenario.physics_step);
    const Pose2 t = d.planner.target();
    if (!(t == last)) {
      ++legs;
      EXPECT_LE(std::abs(t.p.x), h.x - m + 1e-12);
      EXPECT_LE(std::abs(t.p.y), h.y - m + 1e-12);
      last = t;
    }
  }
  // A leg lasts at most max_leg_time, and most end earlier at their target: many legs in 200 s.
  EXPECT_GT(legs, static_cast<int>(200.0 / d.scenario.robots.planner.max_leg_time));
  EXPECT_EQ(d.planner.collision_stops(), 0);
}

TEST(Planner, AnEscapeHeadsAwayFromTheObstacleAndCounts) {
  Driven d;
  const double e = d.scenario.robots.planner.escape_distance;
  for (int i = 1; i <= 200; ++i) {
    d.planner.escape({0.0, 0.0}, {1.0, 0.0}, true);
    EXPECT_EQ(d.planner.collision_stops(), i);
    EXPECT_EQ(d.planner.velocity(), (Vec2{0.0, 0.0}));
    const Vec2 t = d.planner.target().p;
    // Within +-60 degrees of +x, escape_distance away (the free area is far larger here).
    EXPECT_NEAR(norm(t), e, 1e-9);
    EXPECT_GE(t.x, e * std::cos(kPi / 3) - 1e-9);
  }
}

TEST(Planner, AHeldTargetIsKeptOnceReached) {
  Driven d;
  d.planner.set_target({{1.0, 0.5}, 0.3}, true);
  for (int k = 0; k < 4000; ++k) d.step(d.scenario.physics_step);  // 20 s: far more than a leg
  EXPECT_EQ(d.planner.target(), (Pose2{{1.0, 0.5}, 0.3}));
  EXPECT_NEAR(d.body.p.x, 1.0, 0.01);
  EXPECT_NEAR(d.body.p.y, 0.5, 0.01);
}

TEST(Planner, APlayingRobotKicksTheBallItChases) {
  Driven d;
  d.scenario.robots.behaviour = Behaviour::play;
  d.scenario.robots.planner.chase_probability = 1.0;
  Planner p(d.scenario.robots, d.field, {{0.0, 0.0}, 0.0}, Rng(3, "planner/kicker"));
  p.new_leg(d.ball);
  int kicks = 0;
  for (int k = 0; k < 4000 && kicks == 0; ++k) {
    const auto kick = p.plan(d.body, p.velocity(), p.omega(), false, d.ball, d.scenario.physics_step);
    d.body.p += d.scenario.physics_step * p.velocity();
    d.body.theta += d.scenario.physics_step * p.omega();
    if (kick) {
      ++kicks;
      const double s = norm(*kick);
      EXPECT_GE(s, d.scenario.robots.planner.kick_speed_min - 1e-9);
      EXPECT_LE(s, d.scenario.robots.planner.kick_speed_max + 1e-9);
    }
  }
  EXPECT_EQ(kicks, 1);
}

}  // namespace
}  // namespace wmsim
