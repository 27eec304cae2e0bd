#include "estimators/sensor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim {
namespace {

TEST(SensorModel, VisionNoiseIsAnisotropicAndGrowsWithDistance) {
  SensorModelParams p;
  p.vision_variance_floor = 0.0;
  const SensorModel m(p);
  // An object 2 m straight ahead: along is x, across is y.
  const Vec2 pred{2.0, 0.0};
  EXPECT_NEAR(m.vision_log_likelihood(pred, {2.1, 0.0}), -0.5 * 0.01 / (0.0036 * 2.0), 1e-12);
  EXPECT_NEAR(m.vision_log_likelihood(pred, {2.0, 0.1}), -0.5 * 0.01 / (0.0009 * 2.0), 1e-12);
  // The same error at 45 degrees: along and across rotate with the line of sight.
  const Vec2 diag = rotate(pred, kPi / 4);
  EXPECT_NEAR(m.vision_log_likelihood(diag, diag + rotate({0.1, 0.0}, kPi / 4)), -0.5 * 0.01 / 0.0072, 1e-12);
  EXPECT_NEAR(m.vision_log_likelihood(diag, diag + rotate({0.0, 0.1}, kPi / 4)), -0.5 * 0.01 / 0.0018, 1e-12);
  // Farther means more variance, hence a larger (less negative) log-likelihood for the same error.
  EXPECT_GT(m.vision_log_likelihood({4.0, 0.0}, {4.0, 0.1}), m.vision_log_likelihood(pred, {2.0, 0.1}));
  // Extra variance adds to both axes.
  EXPECT_NEAR(m.vision_log_likelihood(pred, {2.1, 0.0}, 0.01), -0.5 * 0.01 / (0.0072 + 0.01), 1e-12);
  EXPECT_EQ(m.vision_log_likelihood(pred, pred), 0.0);
}

TEST(SensorModel, CompassWrapsAround) {
  const SensorModel m(SensorModelParams{});
  EXPECT_NEAR(m.compass_log_likelihood(kPi - 0.05, -kPi + 0.05), -0.5 * 0.01 / 0.0025, 1e-9);
  EXPECT_EQ(m.compass_log_likelihood(1.0, 1.0), 0.0);
}

TEST(SensorModel, OdometryVarianceFollowsTheReading) {
  const SensorModelParams p;
  const SensorModel m(p);
  const Pose2 odo{{0.03, 0.04}, -0.1};  // 5 cm, 0.1 rad
  const OdometryVariance v = m.odometry_variance(odo);
  EXPECT_NEAR(v.xy, 0.02 * 0.05 + p.odometry_variance_floor, 1e-15);
  EXPECT_NEAR(v.theta, 0.02 * 0.1 + p.odometry_variance_floor, 1e-15);
  const Pose2 pred{{0.02, 0.04}, -0.1 + 0.01};
  EXPECT_NEAR(m.odometry_log_likelihood(pred, odo, v), -0.5 * (1e-4 / v.xy + 1e-4 / v.theta), 1e-12);
  // At rest only the floor is left.
  EXPECT_EQ(m.odometry_variance({}).xy, p.odometry_variance_floor);
}

TEST(SensorModel, InViewHonoursRangeAndFieldOfView) {
  SensorModelParams p;
  const SensorModel all_round(p);
  EXPECT_TRUE(all_round.in_view({-3.9, 0.0}));
  EXPECT_FALSE(all_round.in_view({3.0, 3.0}));
  p.field_of_view = kPi / 2;  // +-45 degrees
  const SensorModel narrow(p);
  EXPECT_TRUE(narrow.in_view({2.0, 1.9}));
  EXPECT_FALSE(narrow.in_view({2.0, 2.1}));
  EXPECT_FALSE(narrow.in_view({-1.0, 0.0}));
}

}  // namespace
}  // namespace wmsim
