#include "eval/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim {
namespace {

// I/M of the default robot: 0.4 * 0.25^2 m^2.
constexpr double kIm = 0.025;

TEST(Metrics, InertiaPerMassIsRatioTimesRadiusSquared) {
  EvaluationParams p;
  EXPECT_DOUBLE_EQ(inertia_per_mass(p, 0.25), kIm);
  p.inertia_ratio = 0.5;
  EXPECT_DOUBLE_EQ(inertia_per_mass(p, 2.0), 2.0);
}

TEST(Metrics, PositionAndVelocityAreEuclidean) {
  EXPECT_DOUBLE_EQ(position_distance({1, 2}, {4, 6}), 5.0);
  EXPECT_DOUBLE_EQ(velocity_distance({-1, 0}, {0, 1}), std::sqrt(2.0));
  EXPECT_EQ(position_distance({0.5, 0.5}, {0.5, 0.5}), 0.0);
}

TEST(Metrics, PureTranslationIsTheDisplacement) {
  EXPECT_DOUBLE_EQ(pose_distance({{3, 4}, 1.0}, {{0, 0}, 1.0}, kIm), 5.0);
  EXPECT_DOUBLE_EQ(pose_distance({{-1, 0}, -2.0}, {{1, 0}, -2.0}, kIm), 2.0);
}

TEST(Metrics, RotationByPiIsTwiceRootInertiaPerMass) {
  EXPECT_NEAR(pose_distance({{1, 1}, kPi}, {{1, 1}, 0.0}, kIm), 2.0 * std::sqrt(kIm), 1e-15);
  EXPECT_NEAR(pose_distance({{0, 0}, kPi / 2}, {{0, 0}, -kPi / 2}, kIm), 2.0 * std::sqrt(kIm), 1e-15);
}

TEST(Metrics, RotationNeedsNoWrapping) {
  // 3.1 and -3.1 rad are 2 pi - 6.2 = 0.0832 rad apart.
  const double d = pose_distance({{0, 0}, 3.1}, {{0, 0}, -3.1}, kIm);
  EXPECT_NEAR(d, 2.0 * std::sin(0.5 * (2 * kPi - 6.2)) * std::sqrt(kIm), 1e-12);
  EXPECT_NEAR(pose_distance({{0, 0}, 0.3 + 2 * kPi}, {{0, 0}, 0.0}, kIm),
              pose_distance({{0, 0}, 0.3}, {{0, 0}, 0.0}, kIm), 1e-12);
  // Small angles: about |dtheta| sqrt(I/M).
  EXPECT_NEAR(pose_distance({{0, 0}, 1e-6}, {{0, 0}, 0.0}, kIm), 1e-6 * std::sqrt(kIm), 1e-18);
}

TEST(Metrics, PoseCombinesBothParts) {
  // |dp| = 0.3, dtheta = pi / 3: |e^{i pi/3} - 1| = 1.
  EXPECT_NEAR(pose_distance({{0.3, 0}, kPi / 3}, {{0, 0}, 0}, kIm), std::sqrt(0.09 + kIm), 1e-15);
}

TEST(Metrics, KnownTwists) {
  EXPECT_DOUBLE_EQ(twist_distance({0.3, 0.4}, 0.0, {0, 0}, 0.0, kIm), 0.5);
  EXPECT_NEAR(twist_distance({0, 0}, 2.0, {0, 0}, 0.0, kIm), 2.0 * std::sqrt(kIm), 1e-15);
  EXPECT_NEAR(twist_distance({1.3, -0.6}, 1.0, {1.0, -1.0}, -1.0, kIm), std::sqrt(0.25 + 4 * kIm), 1e-15);
  EXPECT_EQ(twist_distance({1, 2}, 3, {1, 2}, 3, kIm), 0.0);
}

TEST(Metrics, TwistComparesFieldFrameVelocities) {
  // The same field velocity seen by robots at different headings is no error; the same body
  // velocity at different headings is.
  const Twist2 body{{1.0, 0.0}, 0.0};
  EXPECT_NEAR(twist_distance(velocity_in_field(body, 0.0), 0, velocity_in_field(body, kPi / 2), 0, kIm), std::sqrt(2.0),
              1e-12);
  EXPECT_EQ(twist_distance({0.0, 1.0}, 0, {0.0, 1.0}, 0, kIm), 0.0);
}

}  // namespace
}  // namespace wmsim
