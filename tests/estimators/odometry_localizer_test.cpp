#include "estimators/odometry_localizer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "base/rng.hpp"
#include "synthetic_world.hpp"

namespace wmsim {
namespace {

TEST(OdometryLocalizer, TwistFromDisplacementInvertsTwistIntegration) {
  Rng rng(1, "twist");
  for (int i = 0; i < 1000; ++i) {
    const Twist2 tw{{rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)},
                    rng.uniform(-6.0, 6.0) * (i % 5 == 0 ? 1e-6 : 1.0)};
    const double d = rng.uniform(0.001, 0.5);
    const Twist2 back = twist_from_displacement(twist_displacement(tw, d), d);
    ASSERT_NEAR(back.v.x, tw.v.x, 1e-9);
    ASSERT_NEAR(back.v.y, tw.v.y, 1e-9);
    ASSERT_NEAR(back.omega, tw.omega, 1e-9);
  }
}

TEST(OdometryLocalizer, NoiselessOdometryReproducesTheTrajectory) {
  synthetic::WorldParams wp;
  wp.odometry_variance_per_metre = 0.0;
  wp.odometry_variance_per_radian = 0.0;
  synthetic::World w(wp, 3);
  OdometryLocalizer::State s;
  OdometryLocalizer::initialize(s, w.pose(0), 0);
  for (int k = 0; k < 1000; ++k) {
    w.step();
    OdometryLocalizer::update(s, w.sense(0), w.period_s());
  }
  EXPECT_EQ(s.estimate.t, w.t());
  EXPECT_LT(synthetic::pose_error(s.estimate.pose, w.pose(0)), 1e-9);
  // The twist is the exact one of the last period's displacement: for this planner, within the
  // change of the true twist over one period.
  EXPECT_NEAR(rotate(s.estimate.twist.v, s.estimate.pose.theta).x, w.velocity_in_field(0).x, 0.1);
  EXPECT_NEAR(rotate(s.estimate.twist.v, s.estimate.pose.theta).y, w.velocity_in_field(0).y, 0.1);
}

TEST(OdometryLocalizer, NoisyOdometryDrifts) {
  // docs/thesis.md §7 finding 1: without correction the error grows without bound.
  synthetic::World w({}, 4);
  OdometryLocalizer::State s;
  OdometryLocalizer::initialize(s, w.pose(0), 0);
  double err_10s = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    w.step();
    OdometryLocalizer::update(s, w.sense(0), w.period_s());
    if (k == 333) err_10s = norm(s.estimate.pose.p - w.pose(0).p);
  }
  const double err_60s = norm(s.estimate.pose.p - w.pose(0).p);
  EXPECT_GT(err_60s, 0.5);
  EXPECT_GT(err_60s, err_10s);
}

}  // namespace
}  // namespace wmsim
