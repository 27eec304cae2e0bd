// The opposing team in the world: bodies like the robots, moved by the same planner with their own
// parameters, kept apart from every body of both teams, and absent without a trace when there are
// none.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "physics/world.hpp"
#include "tests/physics/advance_period.hpp"

namespace wmsim {
namespace {

// The thesis world with three opponents in the other half, facing the robots' half.
Scenario match() {
  Scenario s;
  s.opponents = s.robots;
  s.opponents.team = {{"opp1", {{3.0, 0.0}, kPi}}, {"opp2", {{3.0, 1.5}, kPi}}, {"opp3", {{3.0, -1.5}, kPi}}};
  return s;
}

// Every body of both teams with its radius, the robots first.
struct Disc {
  BodyState state;
  double radius;
};
std::vector<Disc> discs(const World& w, const Scenario& s) {
  std::vector<Disc> out;
  for (int i = 0; i < w.robot_count(); ++i) out.push_back({w.robot(i), s.robots.radius});
  for (int k = 0; k < w.opponent_count(); ++k) out.push_back({w.opponent(k), s.opponents.radius});
  return out;
}

TEST(Opponents, CountedApartFromTheTeam) {
  const Scenario s = match();
  const World w(s);
  EXPECT_EQ(w.robot_count(), 3);
  EXPECT_EQ(w.opponent_count(), 3);
  EXPECT_EQ(w.opponent_body(1), 4);
  EXPECT_EQ(w.robot(1).pose.p, s.robots.team[1].start.p);
  EXPECT_EQ(w.opponent(1).pose.p, s.opponents.team[1].start.p);
  EXPECT_EQ(World(Scenario{}).opponent_count(), 0);
}

TEST(Opponents, MoveUnderThePlannerWithTheirOwnLimits) {
  Scenario s = match();
  s.opponents.max_speed = 1.0;
  s.opponents.max_angular_speed = 1.5;
  World w(s);
  const double hx = s.field.wall_half_x(), hy = s.field.wall_half_y();
  std::vector<double> travelled(3, 0.0);
  std::vector<Vec2> prev = {w.opponent(0).pose.p, w.opponent(1).pose.p, w.opponent(2).pose.p};
  double max_speed = 0, max_omega = 0, max_robot_speed = 0;
  int target_changes = 0;
  Pose2 target = w.opponent_target(0);
  for (int k = 0; k < 120.0 / s.period; ++k) {
    advance_period(w, s);
    for (int i = 0; i < 3; ++i) max_robot_speed = std::max(max_robot_speed, norm(w.robot(i).velocity_in_field));
    for (int j = 0; j < 3; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const BodyState o = w.opponent(j);
      ASSERT_LE(std::abs(o.pose.p.x) + s.opponents.radius, hx) << "opponent through a wall";
      ASSERT_LE(std::abs(o.pose.p.y) + s.opponents.radius, hy) << "opponent through a wall";
      travelled[uj] += norm(o.pose.p - prev[uj]);
      prev[uj] = o.pose.p;
      max_speed = std::max(max_speed, norm(o.velocity_in_field));
      max_omega = std::max(max_omega, std::abs(o.omega));
    }
    if (!(w.opponent_target(0) == target)) ++target_changes;
    target = w.opponent_target(0);
  }
  for (double d : travelled) EXPECT_GT(d, 30.0);  // 120 s at up to 1 m/s
  EXPECT_GT(target_changes, 5);
  EXPECT_LE(max_speed, 1.0 + 1e-5);
  EXPECT_GT(max_speed, 0.9);
  EXPECT_LE(max_omega, 1.5 + 1e-5);
  EXPECT_GT(max_robot_speed, 1.8);  // the robots keep theirs
}

TEST(Opponents, KinematicBodiesOfBothTeamsNeverOverlap) {
  Scenario s = match();
  s.opponents.radius = 0.35;  // unlike the robots', so the radii summed are what counts
  World w(s);
  int stops = 0;
  for (int k = 0; k < 600.0 / s.period; ++k) {
    advance_period(w, s);
    const std::vector<Disc> d = discs(w, s);
    for (std::size_t i = 0; i < d.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        ASSERT_GE(norm(d[i].state.pose.p - d[j].state.pose.p), d[i].radius + d[j].radius - 0.02)
            << "bodies " << j << " and " << i << " overlap at period " << k;
      }
    }
  }
  for (int k = 0; k < 3; ++k) stops += w.opponent_collision_stops(k);
  EXPECT_GT(stops, 10);  // the opponents did meet something
}

TEST(Opponents, RobotAndOpponentDrivenIntoEachOtherStopAndReplanAway) {
  Scenario s;
  s.robots.team = {{"alpha", {{-1.0, 0.0}, 0.0}}};
  s.opponents.team = {{"opp1", {{1.0, 0.0}, kPi}}};
  s.opponents.radius = 0.4;
  s.ball.start = {0.0, 3.0};
  s.ball.acceleration_variance = 0.0;
  World w(s);
  w.set_target(0, {{2.0, 0.0}, 0.0}, /*hold=*/true);
  w.set_opponent_target(0, {{-2.0, 0.0}, kPi}, /*hold=*/true);
  for (int k = 0; (w.collision_stops(0) == 0 || w.opponent_collision_stops(0) == 0) && k < 1000; ++k) {
    w.step();
    ASSERT_GE(norm(w.robot(0).pose.p - w.opponent(0).pose.p), 0.25 + 0.4 - 1e-3);
  }
  ASSERT_GT(w.collision_stops(0), 0);
  ASSERT_GT(w.opponent_collision_stops(0), 0);
  const Vec2 p = w.robot(0).pose.p, q = w.opponent(0).pose.p;
  EXPECT_GT(dot(w.target(0).p - p, p - q), 0.0);
  EXPECT_GT(dot(w.opponent_target(0).p - q, q - p), 0.0);
}

TEST(Opponents, DynamicOpponentsPush) {
  Scenario s;
  s.robots.team = {{"alpha", {{0.5, 0.0}, 0.0}}};
  s.robots.dynamics = Dynamics::dynamic;
  s.opponents.team = {{"opp1", {{-1.0, 0.0}, 0.0}}};
  s.opponents.dynamics = Dynamics::dynamic;
  s.opponents.mass = 40.0;
  s.ball.start = {0.0, 3.0};
  s.ball.acceleration_variance = 0.0;
  World w(s);
  w.set_target(0, {{0.5, 0.0}, 0.0}, true);           // alpha stands still
  w.set_opponent_target(0, {{4.9, 0.0}, 0.0}, true);  // the opponent rams it
  const Vec2 alpha_start = w.robot(0).pose.p;
  for (int i = 0; i < 400 && w.opponent_contacts(0) == 0; ++i) w.step();
  ASSERT_EQ(w.opponent_contacts(0), 1);
  EXPECT_EQ(w.robot_contacts(0), 1);
  EXPECT_EQ(w.collision_stops(0), 1);  // both dynamic bodies are re-planned
  EXPECT_EQ(w.opponent_collision_stops(0), 1);
  for (int i = 0; i < 6; ++i) w.step();
  EXPECT_GT(w.robot(0).pose.p.x - alpha_start.x, 0.01);  // alpha was pushed
}

TEST(Opponents, DynamicOpponentsAmongKinematicRobots) {
  Scenario s = match();
  s.opponents.dynamics = Dynamics::dynamic;
  World w(s);
  int contacts = 0, stops = 0;
  for (int k = 0; k < 300.0 / s.period; ++k) {
    advance_period(w, s);
    for (int i = 0; i < 3; ++i) {
      const BodyState r = w.robot(i);
      ASSERT_LE(std::abs(r.pose.p.x) + s.robots.radius, s.field.wall_half_x());
      ASSERT_LE(std::abs(r.pose.p.y) + s.robots.radius, s.field.wall_half_y());
    }
  }
  for (int k = 0; k < 3; ++k) {
    contacts += w.opponent_contacts(k);
    stops += w.opponent_collision_stops(k);
    EXPECT_LE(std::abs(w.opponent(k).pose.p.x) + s.opponents.radius, s.field.wall_half_x() + 0.01);
  }
  EXPECT_GT(contacts, 5);
  EXPECT_GT(stops, 5);
}

TEST(Opponents, PlayingOpponentsKick) {
  Scenario s = match();
  s.ball.model = BallModel::physical;
  s.opponents.behaviour = Behaviour::play;  // the robots roam: every kick is an opponent's
  World w(s);
  double max_ball_speed = 0;
  for (int k = 0; k < 120.0 / s.period; ++k) {
    advance_period(w, s);
    max_ball_speed = std::max(max_ball_speed, norm(w.ball().velocity_in_field));
  }
  EXPECT_GE(w.kicks(), 5);
  EXPECT_GT(max_ball_speed, 3.0);
}

TEST(Opponents, TeleportAndFreePositionKeepBothTeamsApart) {
  Scenario s = match();
  s.opponents.radius = 0.4;
  World w(s);
  // A robot sent onto an opponent lands clear of it, and the other way round.
  const Vec2 on_opp = w.opponent(0).pose.p;
  const Vec2 robot_there = w.free_position(on_opp, 0);
  EXPECT_GE(norm(robot_there - on_opp), 0.25 + 0.4 + 0.01 - 1e-9);
  const Vec2 on_alpha = w.robot(0).pose.p;
  const Vec2 opp_there = w.free_position(on_alpha, w.opponent_body(1));
  EXPECT_GE(norm(opp_there - on_alpha), 0.25 + 0.4 + 0.01 - 1e-9);
  // An opponent's own place is free for it; the ball keeps off opponents too.
  EXPECT_EQ(w.free_position(on_opp, w.opponent_body(0)), on_opp);
  EXPECT_GE(norm(w.free_position(on_opp, -1) - on_opp), 0.4 + s.ball.radius + 0.01 - 1e-9);
  // The walls are the opponent's own radius away.
  const Vec2 corner = w.free_position({5.4, 3.9}, w.opponent_body(2));
  EXPECT_LE(corner.x, 5.5 - 0.4 + 1e-12);
  EXPECT_LE(corner.y, 4.0 - 0.4 + 1e-12);

  w.teleport_opponent(1, {opp_there, 0.5});
  EXPECT_LT(norm(w.opponent(1).pose.p - opp_there), 1e-6);  // Box2D keeps floats
  EXPECT_EQ(norm(w.opponent(1).velocity_in_field), 0.0);
}

TEST(Opponents, AHeldOpponentStaysAtItsTarget) {
  Scenario s;
  s.robots.team = {{"alpha", {{-4.0, -3.0}, 0.0}}};
  s.opponents.team = {{"opp1", {{3.0, 2.0}, kPi}}};
  s.ball.start = {0.0, -3.0};
  s.ball.acceleration_variance = 0.0;
  World w(s);
  w.set_target(0, {{-4.0, -3.0}, 0.0}, true);
  const Pose2 target{{2.0, 1.0}, 0.5};
  w.set_opponent_target(0, target, true);
  for (int k = 0; k < 1000; ++k) advance_period(w, s);  // 30 s, far longer than a leg
  EXPECT_EQ(w.opponent_target(0), target);
  EXPECT_LT(norm(w.opponent(0).pose.p - target.p), 0.05);
  EXPECT_NEAR(w.opponent(0).pose.theta, 0.5, 0.05);
  EXPECT_EQ(w.opponent_collision_stops(0), 0);
}

// The bit-for-bit guarantee: an empty opposing team changes nothing, whatever its parameters.
void expect_same_world_without_opponents(Scenario s) {
  Scenario other = s;
  other.opponents.radius = 0.4;
  other.opponents.max_speed = 0.5;
  other.opponents.max_acceleration = 3.0;
  other.opponents.dynamics = s.robots.dynamics == Dynamics::dynamic ? Dynamics::kinematic : Dynamics::dynamic;
  other.opponents.behaviour = Behaviour::play;
  other.opponents.planner.target_margin = 1.0;
  other.opponents.planner.chase_probability = 1.0;
  ASSERT_TRUE(other.opponents.team.empty());
  World a(s), b(other);
  for (int k = 0; k < 60.0 / s.period; ++k) {
    advance_period(a, s);
    advance_period(b, other);
    for (int i = 0; i < a.robot_count(); ++i) {
      ASSERT_EQ(a.robot(i).pose, b.robot(i).pose) << "robot " << i << " at period " << k;
      ASSERT_EQ(a.robot(i).velocity_in_field, b.robot(i).velocity_in_field);
      ASSERT_EQ(a.robot(i).omega, b.robot(i).omega);
      ASSERT_EQ(a.target(i), b.target(i));
    }
    ASSERT_EQ(a.ball().pose, b.ball().pose) << "period " << k;
    ASSERT_EQ(a.ball().velocity_in_field, b.ball().velocity_in_field);
  }
  for (int i = 0; i < a.robot_count(); ++i) {
    EXPECT_EQ(a.collision_stops(i), b.collision_stops(i));
    EXPECT_EQ(a.robot_contacts(i), b.robot_contacts(i));
    EXPECT_EQ(a.take_wheel_odometry(i), b.take_wheel_odometry(i));
  }
  EXPECT_EQ(a.kicks(), b.kicks());
  EXPECT_EQ(a.ball_contacts(), b.ball_contacts());
}

TEST(Opponents, AnEmptyTeamChangesNothingInTheThesisWorld) { expect_same_world_without_opponents(Scenario{}); }

TEST(Opponents, AnEmptyTeamChangesNothingWithEveryRealismFeature) {
  Scenario s;
  s.ball.model = BallModel::physical;
  s.robots.behaviour = Behaviour::play;
  s.robots.dynamics = Dynamics::dynamic;
  expect_same_world_without_opponents(s);
}

}  // namespace
}  // namespace wmsim
