#include "base/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace wmsim {
namespace {

// Fine explicit integration of a constant body-frame twist, the reference for the closed form.
Pose2 integrate_numerically(Pose2 pose, const Twist2& twist, double d, int steps) {
  const double h = d / steps;
  for (int i = 0; i < steps; ++i) {
    // Midpoint rule on the heading.
    const double mid = pose.theta + 0.5 * h * twist.omega;
    pose.p += h * rotate(twist.v, mid);
    pose.theta += h * twist.omega;
  }
  pose.theta = wrap_angle(pose.theta);
  return pose;
}

TEST(Geometry, WrapAngleEdges) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-2 * kPi - 0.1), -0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(1e6), std::remainder(1e6, 2 * kPi), 1e-6);
  for (double a = -50; a < 50; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(Geometry, ComposeAndBetweenAreInverse) {
  const Pose2 a{{1.0, -2.0}, 0.7}, b{{-0.3, 0.4}, -2.9};
  const Pose2 r = between(a, compose(a, b));
  EXPECT_NEAR(r.p.x, b.p.x, 1e-12);
  EXPECT_NEAR(r.p.y, b.p.y, 1e-12);
  EXPECT_NEAR(r.theta, b.theta, 1e-12);
  const Vec2 q{2.0, 3.0};
  const Vec2 back = to_parent(a, to_frame(a, q));
  EXPECT_NEAR(back.x, q.x, 1e-12);
  EXPECT_NEAR(back.y, q.y, 1e-12);
}

TEST(Geometry, TwistIntegrationMatchesFineNumericalIntegration) {
  const Pose2 start{{0.5, -1.0}, 0.3};
  for (double omega : {-3.0, -1.0, -1e-3, -1e-7, 0.0, 1e-9, 1e-5, 2e-4, 0.5, 2.5}) {
    for (double d : {0.03, 0.5, 2.0}) {
      const Twist2 tw{{1.2, -0.4}, omega};
      const Pose2 exact = integrate_twist(start, tw, d);
      const Pose2 num = integrate_numerically(start, tw, d, 20000);
      EXPECT_NEAR(exact.p.x, num.p.x, 1e-7) << "omega " << omega << " d " << d;
      EXPECT_NEAR(exact.p.y, num.p.y, 1e-7) << "omega " << omega << " d " << d;
      EXPECT_NEAR(wrap_angle(exact.theta - num.theta), 0.0, 1e-9);
    }
  }
}

TEST(Geometry, TwistIntegrationZeroOmegaIsStraightLine) {
  const Pose2 r = integrate_twist({{0, 0}, kPi / 2}, {{2.0, 0.0}, 0.0}, 1.5);
  EXPECT_NEAR(r.p.x, 0.0, 1e-12);
  EXPECT_NEAR(r.p.y, 3.0, 1e-12);
  EXPECT_NEAR(r.theta, kPi / 2, 1e-12);
}

TEST(Geometry, TwistIntegrationSeriesAgreesWithClosedFormNearThreshold) {
  // Just inside the series branch, the closed form is still accurate enough to compare against.
  const Twist2 tw{{1.0, 0.5}, 0.99e-4};
  const Pose2 a = twist_displacement(tw, 1.0);
  const double w = tw.omega, sa = std::sin(w) / w, cb = (1.0 - std::cos(w)) / w;
  EXPECT_NEAR(a.p.x, 1.0 * sa - 0.5 * cb, 1e-10);
  EXPECT_NEAR(a.p.y, 1.0 * cb + 0.5 * sa, 1e-10);
}

TEST(Geometry, FullCircleReturnsToStart) {
  // omega d = 2 pi: a closed circle.
  const Pose2 r = integrate_twist({{1, 1}, 0}, {{1.0, 0.0}, 1.0}, 2 * kPi);
  EXPECT_NEAR(r.p.x, 1.0, 1e-12);
  EXPECT_NEAR(r.p.y, 1.0, 1e-12);
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

// shorter_than is norm(d) < r to the bit: on random vectors, on vectors placed on the boundary
// and one ulp either side of it, and on values the squares cannot hold.
TEST(Geometry, ShorterThanIsExactlyTheHypotComparison) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), ur(0.0, 3.0), angle(0.0, 6.283185307179586);
  std::size_t near = 0;
  for (int i = 0; i < 200000; ++i) {
    const double r = ur(gen);
    Vec2 d{u(gen), u(gen)};
    if (i % 2) {
      // On the circle of radius r, then nudged by a few ulps.
      const double a = angle(gen);
      d = {r * std::cos(a), r * std::sin(a)};
      for (int k = 0, steps = static_cast<int>(gen() % 7) - 3; k < std::abs(steps); ++k)
        d.x = std::nextafter(d.x, steps > 0 ? INFINITY : -INFINITY);
      ++near;
    }
    ASSERT_EQ(shorter_than(d, r), std::hypot(d.x, d.y) < r) << d.x << " " << d.y << " " << r;
  }
  EXPECT_EQ(near, 100000u);
  for (const Vec2 d : {Vec2{1e200, 1e200}, Vec2{INFINITY, 0}, Vec2{NAN, 0}, Vec2{0, 0}, Vec2{1e-200, 0}}) {
    for (const double r : {1.0, 0.0, -1.0, 1e-300, double(INFINITY), double(NAN), 2e200}) {
      EXPECT_EQ(shorter_than(d, r), std::hypot(d.x, d.y) < r) << d.x << " " << d.y << " " << r;
    }
  }
}

}  // namespace
}  // namespace wmsim
