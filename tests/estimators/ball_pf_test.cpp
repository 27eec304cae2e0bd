#include "estimators/ball_pf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "synthetic_world.hpp"

namespace wmsim {
namespace {

const Vec2 kBounds{5.39, 3.89};  // walls 5.5 x 4.0 less the ball radius

// A sighting of `ball` by an observer at `observer` with the docs/thesis.md §2 vision noise.
BallPf::Measurement sighting(const Pose2& observer, Vec2 ball, Rng& rng) {
  const Vec2 rel = to_frame(observer, ball);
  const double r = norm(rel);
  const Vec2 u = rel / r, n{-u.y, u.x};
  return {observer,
          true,
          rel + (std::sqrt(0.0036 * r) * rng.normal()) * u + (std::sqrt(0.0009 * r) * rng.normal()) * n,
          {},
          0.0};
}

TEST(BallPf, TracksTheRandomWalkBall) {
  // The synthetic ball watched every period by an observer whose pose is known; measured over
  // seeds 3 to 6: median position error 0.038 to 0.040 m, velocity 0.22 to 0.24 m/s.
  synthetic::World w({}, 3);
  const BallPfParams bp;
  const SensorModel sm(SensorModelParams{});
  BallPf pf(bp, sm, kBounds);
  Rng rng(3, "ball_pf"), noise(3, "noise");
  BallPf::State s;
  std::vector<double> pos_err, vel_err;
  for (int k = 0; k < 1000; ++k) {
    w.step();
    // Always 2 m from the ball, behind it: always in range.
    const Pose2 observer{w.ball() - Vec2{2.0, 0.0}, 0.0};
    pf.apply(s, sighting(observer, w.ball(), noise), w.t(), rng);
    ASSERT_TRUE(s.initialized);
    EXPECT_EQ(s.t, w.t());
    if (k < 30) continue;
    pos_err.push_back(norm(s.position - w.ball()));
    vel_err.push_back(norm(s.velocity - w.ball_velocity()));
  }
  EXPECT_LT(synthetic::median(pos_err), 0.08);
  EXPECT_LT(synthetic::median(vel_err), 0.4);
}

TEST(BallPf, ParticlesStayInsideTheWalls) {
  const BallPfParams bp;
  const SensorModel sm(SensorModelParams{});
  BallPf pf(bp, sm, kBounds);
  Rng rng(4, "ball_pf");
  BallPf::State s;
  // Seen once near a corner, moving fast into it, then predicted for 5 s.
  pf.apply(s, {{{4.0, 2.5}, 0.0}, true, {1.2, 1.2}, {}, 0.0}, 0, rng);
  for (auto& v : s.vx) v = 2.0;
  for (auto& v : s.vy) v = 1.5;
  pf.predict(s, 5 * kNsPerSecond, rng);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    ASSERT_LE(std::abs(s.x[i]), kBounds.x);
    ASSERT_LE(std::abs(s.y[i]), kBounds.y);
  }
}

TEST(BallPf, UnseenBallMovesWeightOutOfView) {
  // Particles spread evenly over a 4 m x 4 m square; an observer at its centre with a 2 m range
  // did not see the ball. The mass inside the range falls from pi/4 to
  // w pi/4 / (w pi/4 + 1 - pi/4) with w the unseen weight (0.3): 0.785 -> 0.524.
  BallPfParams bp;
  bp.particles = 4000;
  SensorModelParams smp;
  smp.vision_range = 2.0;
  const SensorModel sm(smp);
  BallPf pf(bp, sm, kBounds);
  Rng rng(5, "ball_pf");
  BallPf::State s;
  pf.apply(s, {{{0.0, 0.0}, 0.0}, true, {0.0, 0.0}, {}, 0.0}, 0, rng);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    s.x[i] = rng.uniform(-2.0, 2.0);
    s.y[i] = rng.uniform(-2.0, 2.0);
    s.vx[i] = s.vy[i] = 0.0;
  }
  auto inside = [&] {
    int in = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) in += s.x[i] * s.x[i] + s.y[i] * s.y[i] < 4.0;
    return static_cast<double>(in) / static_cast<double>(s.x.size());
  };
  const double before = inside();
  pf.apply(s, {{{0.0, 0.0}, 0.0}, false, {}, {}, 0.0}, 0, rng);  // dt = 0: no motion
  const double after = inside();
  const double w = bp.unseen_inside_weight, expected = w * before / (w * before + 1.0 - before);
  // Resampling is unbiased; 5 binomial standard deviations of n draws.
  EXPECT_NEAR(after, expected, 5.0 * std::sqrt(expected * (1.0 - expected) / bp.particles));
  EXPECT_LT(after, before - 0.15);
}

TEST(BallPf, RestartsAtASightingFarFromEveryParticle) {
  const BallPfParams bp;
  const SensorModel sm(SensorModelParams{});
  BallPf pf(bp, sm, kBounds);
  Rng rng(6, "ball_pf");
  BallPf::State s;
  const Pose2 observer{{0.0, 0.0}, 0.5};
  pf.apply(s, {observer, true, {1.0, 0.0}, {}, 0.0}, 0, rng);
  // 30 ms later the ball is 2 m away from where it was: no particle explains that.
  pf.apply(s, {observer, true, {1.0, 2.0}, {}, 0.0}, 30 * kNsPerMs, rng);
  const Vec2 there = to_parent(observer, {1.0, 2.0});
  EXPECT_LT(norm(s.position - there), 0.05);
  EXPECT_EQ(s.t, 30 * kNsPerMs);
}

TEST(BallPf, UnseenBeforeAnySightingOnlyAdvancesTime) {
  const BallPfParams bp;
  const SensorModel sm(SensorModelParams{});
  BallPf pf(bp, sm, kBounds);
  Rng rng(7, "ball_pf");
  BallPf::State s;
  pf.apply(s, {{{0.0, 0.0}, 0.0}, false, {}, {}, 0.0}, 90 * kNsPerMs, rng);
  EXPECT_FALSE(s.initialized);
  EXPECT_EQ(s.t, 90 * kNsPerMs);
}

// Occlusion-aware negative information: a particle a robot hides from the observer could not
// have been seen, so an unseen look leaves it its weight while those in plain view lose theirs.
TEST(BallPf, UnseenLooksSpareTheParticlesBehindAnOccluder) {
  BallPfParams bp;
  bp.particles = 2000;
  bp.recovery.slow_rate = 0.0;
  const SensorModel sm(SensorModelParams{});
  BallPf pf(bp, sm, kBounds);
  Rng rng(8, "ball_pf");
  BallPf::State s;
  pf.apply(s, {{{0.0, 0.0}, 0.0}, true, {2.0, 0.0}, {}, 0.0}, 0, rng);
  // Spread them over the square 1 m to 3 m ahead: a robot at (1.5, 0) hides the strip behind it.
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    s.x[i] = rng.uniform(1.0, 3.0);
    s.y[i] = rng.uniform(-1.0, 1.0);
    s.vx[i] = s.vy[i] = 0.0;
  }
  const BallPf::State start = s;
  const Vec2 robot{1.5, 0.0};
  const double radius = 0.25;
  auto hidden_share = [&](const BallPf::State& st) {
    int hidden = 0;
    for (std::size_t i = 0; i < st.x.size(); ++i)
      hidden += segment_blocked({0.0, 0.0}, {st.x[i], st.y[i]}, robot, radius);
    return static_cast<double>(hidden) / static_cast<double>(st.x.size());
  };
  const double before = hidden_share(s);
  ASSERT_GT(before, 0.1);
  BallPf::State with = start, without = start;
  pf.apply(with, {{{0.0, 0.0}, 0.0}, false, {}, {robot}, radius}, 0, rng);
  pf.apply(without, {{{0.0, 0.0}, 0.0}, false, {}, {}, 0.0}, 0, rng);
  // With the occluder the hidden particles keep weight 1 against w in view: their share becomes
  // h / (h + w (1 - h)); without it every particle is in view and nothing moves.
  const double w = bp.unseen_inside_weight, expected = before / (before + w * (1.0 - before));
  const double n = static_cast<double>(bp.particles);
  EXPECT_NEAR(hidden_share(with), expected, 5.0 * std::sqrt(expected * (1.0 - expected) / n));
  EXPECT_DOUBLE_EQ(hidden_share(without), before);
}

}  // namespace
}  // namespace wmsim
