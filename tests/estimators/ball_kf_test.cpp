#include "estimators/ball_kf.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

#include "core/rng.hpp"

namespace wmsim {
namespace {

BallKfParams params() {
  BallKfParams p;
  p.process_noise = 0.16;
  p.measurement_sigma = 0.1;
  p.initial_velocity_sigma = 1.0;
  return p;
}

TEST(BallKf, InitializeFromFirstSighting) {
  const auto p = params();
  BallKf kf(p);
  BallKf::State s;
  kf.apply(s, {{1.0, -2.0}}, 5 * kNsPerMs);
  EXPECT_TRUE(s.initialized);
  EXPECT_EQ(s.t, 5 * kNsPerMs);
  EXPECT_DOUBLE_EQ(s.x(0), 1.0);
  EXPECT_DOUBLE_EQ(s.x(1), 0.0);
  EXPECT_DOUBLE_EQ(s.x(2), -2.0);
  EXPECT_DOUBLE_EQ(s.P(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(s.P(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(s.P(0, 1), 0.0);
}

TEST(BallKf, PredictMatchesHandComputedValues) {
  const auto p = params();
  BallKf kf(p);
  BallKf::State s;
  s.initialized = true;
  s.x << 1.0, 2.0, -1.0, 0.5;
  s.P = BallKf::Matrix4::Zero();
  s.P.diagonal() << 0.04, 1.0, 0.09, 0.25;
  s.t = 0;
  kf.predict(s, kNsPerSecond / 2);  // dt = 0.5 s
  // x' = x + vx dt.
  EXPECT_NEAR(s.x(0), 2.0, 1e-12);
  EXPECT_NEAR(s.x(1), 2.0, 1e-12);
  EXPECT_NEAR(s.x(2), -0.75, 1e-12);
  EXPECT_NEAR(s.x(3), 0.5, 1e-12);
  // P' = A P A^T + Q, per axis [[pp + dt^2 vv + q dt^3/3, dt vv + q dt^2/2], [., vv + q dt]]:
  // x: 0.04 + 0.25 * 1 + 0.16 * 0.125 / 3 = 0.2966667; 0.5 * 1 + 0.16 * 0.25 / 2 = 0.52; 1 + 0.08 = 1.08
  // y: 0.09 + 0.25 * 0.25 + 0.0066667 = 0.1591667; 0.5 * 0.25 + 0.02 = 0.145; 0.25 + 0.08 = 0.33
  EXPECT_NEAR(s.P(0, 0), 0.04 + 0.25 + 0.16 * 0.125 / 3.0, 1e-12);
  EXPECT_NEAR(s.P(0, 1), 0.52, 1e-12);
  EXPECT_NEAR(s.P(1, 0), 0.52, 1e-12);
  EXPECT_NEAR(s.P(1, 1), 1.08, 1e-12);
  EXPECT_NEAR(s.P(2, 2), 0.09 + 0.0625 + 0.16 * 0.125 / 3.0, 1e-12);
  EXPECT_NEAR(s.P(2, 3), 0.145, 1e-12);
  EXPECT_NEAR(s.P(3, 3), 0.33, 1e-12);
  EXPECT_NEAR(s.P(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(s.P(1, 3), 0.0, 1e-15);
  EXPECT_EQ(s.t, kNsPerSecond / 2);
}

TEST(BallKf, UpdateMatchesHandComputedValues) {
  const auto p = params();  // r = 0.01
  BallKf kf(p);
  BallKf::State s;
  s.initialized = true;
  s.x << 0.0, 1.0, 0.0, 0.0;
  s.P = BallKf::Matrix4::Zero();
  // x axis correlated position and velocity, y axis position only.
  s.P(0, 0) = 0.03;
  s.P(0, 1) = s.P(1, 0) = 0.02;
  s.P(1, 1) = 0.5;
  s.P(2, 2) = 0.01;
  s.P(3, 3) = 0.2;
  kf.update(s, {0.2, -0.1});
  // x axis: S = 0.03 + 0.01 = 0.04, K = (0.03, 0.02) / 0.04 = (0.75, 0.5), innovation 0.2:
  // x = 0.15, vx = 1.1; P = P - K S K^T: pp 0.03 - 0.0225 = 0.0075, pv 0.02 - 0.015 = 0.005,
  // vv 0.5 - 0.01 = 0.49.
  EXPECT_NEAR(s.x(0), 0.15, 1e-12);
  EXPECT_NEAR(s.x(1), 1.1, 1e-12);
  EXPECT_NEAR(s.P(0, 0), 0.0075, 1e-12);
  EXPECT_NEAR(s.P(0, 1), 0.005, 1e-12);
  EXPECT_NEAR(s.P(1, 1), 0.49, 1e-12);
  // y axis: S = 0.02, K = (0.5, 0): y = -0.05, vy unchanged, pp 0.005, vv 0.2.
  EXPECT_NEAR(s.x(2), -0.05, 1e-12);
  EXPECT_NEAR(s.x(3), 0.0, 1e-12);
  EXPECT_NEAR(s.P(2, 2), 0.005, 1e-12);
  EXPECT_NEAR(s.P(3, 3), 0.2, 1e-12);
  EXPECT_NEAR(s.P(2, 3), 0.0, 1e-15);
}

TEST(BallKf, IsConsistentOnItsOwnModel) {
  // A ball driven by exactly the filter's white-noise acceleration, measured with exactly its
  // noise: the normalized estimation error squared (NEES) at the end of each of 400 independent
  // runs is chi-square with 4 degrees of freedom, so their mean is 4 with standard deviation
  // sqrt(8 / 400) = 0.14; the bound is 5 of those.
  const BallKfParams p = params();
  BallKf kf(p);
  Rng rng(11, "kf");
  const double dt = 0.03, q = p.process_noise;
  // Cholesky factor of one axis's [[q dt^3/3, q dt^2/2], [q dt^2/2, q dt]].
  const double l11 = std::sqrt(q * dt * dt * dt / 3.0);
  const double l21 = q * dt * dt / 2.0 / l11;
  const double l22 = std::sqrt(q * dt - l21 * l21);
  const int runs = 400;
  double nees_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    BallKf::State s;
    // The truth starts where the filter's prior says: at the first sighting's error, at rest
    // within the initial velocity spread.
    double x = rng.normal(0.0, 1.0), vx = p.initial_velocity_sigma * rng.normal();
    double y = rng.normal(0.0, 1.0), vy = p.initial_velocity_sigma * rng.normal();
    for (int k = 0; k < 100; ++k) {
      if (k > 0) {
        for (double* axis : {&x, &y}) {
          double& pos = *axis;
          double& vel = axis == &x ? vx : vy;
          const double a = rng.normal(), b = rng.normal();
          pos += vel * dt + l11 * a;
          vel += l21 * a + l22 * b;
        }
      }
      const Vec2 z{x + p.measurement_sigma * rng.normal(), y + p.measurement_sigma * rng.normal()};
      if (k == 0) {
        // Started so that the velocity prior is centred on zero, the position prior on z.
        kf.initialize(s, z, 0);
      } else {
        kf.apply(s, {z}, seconds_to_ns(k * dt));
      }
    }
    BallKf::Vector4 e;
    e << s.x(0) - x, s.x(1) - vx, s.x(2) - y, s.x(3) - vy;
    nees_sum += e.dot(s.P.inverse() * e);
  }
  EXPECT_NEAR(nees_sum / runs, 4.0, 5.0 * std::sqrt(8.0 / runs));
}

}  // namespace
}  // namespace wmsim
