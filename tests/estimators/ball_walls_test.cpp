#include "estimators/ball_walls.hpp"

#include <gtest/gtest.h>

namespace wmsim {
namespace {

TEST(BallWalls, InsideIsUntouched) {
  double p = 0.3, v = -2.0;
  EXPECT_EQ(bounce_axis(p, v, 1.0, 0.5), 1.0);
  EXPECT_EQ(p, 0.3);
  EXPECT_EQ(v, -2.0);
}

TEST(BallWalls, AnElasticBounceMirrorsAndFoldsLongFlights) {
  double p = 1.25, v = 2.0;
  EXPECT_EQ(bounce_axis(p, v, 1.0, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(p, 0.75);
  EXPECT_EQ(v, -2.0);
  // 8.5 to the left from 0 between walls at -1 and 1: four bounces (at 1, 3, 5 and 7), then
  // 1.5 more to the left from 1: at -0.5, moving left again.
  p = -8.5, v = -1.0;
  EXPECT_EQ(bounce_axis(p, v, 1.0, 1.0), 1.0);
  EXPECT_NEAR(p, -0.5, 1e-12);
  EXPECT_EQ(v, -1.0);
}

TEST(BallWalls, RestitutionShrinksTheOvershootAndZeroStops) {
  double p = 1.4, v = 3.0;
  EXPECT_DOUBLE_EQ(bounce_axis(p, v, 1.0, 0.5), -0.5);
  EXPECT_DOUBLE_EQ(p, 0.8);  // 1 - 0.5 x 0.4
  EXPECT_DOUBLE_EQ(v, -1.5);
  p = -3.0, v = -5.0;
  EXPECT_EQ(bounce_axis(p, v, 1.0, 0.0), 0.0);
  EXPECT_EQ(p, -1.0);  // stopped at the wall
  EXPECT_EQ(v, 0.0);
  // An overshoot beyond the far wall bounces again: 1 - 0.9 x 3 = -1.7, then -1 + 0.9 x 0.7 = -0.37.
  p = 4.0, v = 1.0;
  EXPECT_DOUBLE_EQ(bounce_axis(p, v, 1.0, 0.9), 0.81);
  EXPECT_NEAR(p, -0.37, 1e-12);
  EXPECT_NEAR(v, 0.81, 1e-12);
}

TEST(BallWalls, AKalmanStatesCovarianceFollowsTheBounce) {
  Eigen::Matrix<double, 4, 1> x(1.2, 1.0, 0.0, 0.5);
  Eigen::Matrix<double, 4, 4> P;
  P << 0.04, 0.01, 0.002, 0.001,  //
      0.01, 0.25, 0.003, 0.004,   //
      0.002, 0.003, 0.09, 0.02,   //
      0.001, 0.004, 0.02, 0.16;
  const Eigen::Matrix<double, 4, 4> before = P;
  bounce_state(x, P, {1.0, 1.0}, 0.5);
  EXPECT_DOUBLE_EQ(x(0), 0.9);
  EXPECT_DOUBLE_EQ(x(1), -0.5);
  EXPECT_EQ(x(2), 0.0);
  // J = diag(-0.5, -0.5, 1, 1): the x block scales by 0.25, the cross terms by -0.5.
  EXPECT_DOUBLE_EQ(P(0, 0), 0.25 * before(0, 0));
  EXPECT_DOUBLE_EQ(P(0, 1), 0.25 * before(0, 1));
  EXPECT_DOUBLE_EQ(P(0, 2), -0.5 * before(0, 2));
  EXPECT_DOUBLE_EQ(P(3, 1), -0.5 * before(3, 1));
  EXPECT_EQ(P(2, 2), before(2, 2));
}

}  // namespace
}  // namespace wmsim
