#include "estimators/invariants.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim {
namespace {

TEST(Invariants, ACovarianceIsFiniteSymmetricAndPositiveSemiDefiniteUpToRounding) {
  Eigen::Matrix2d p;
  p << 2.0, 0.5, 0.5, 1.0;
  EXPECT_TRUE(is_covariance(p));
  EXPECT_TRUE(is_covariance(Eigen::Matrix4d::Zero().eval()));  // singular is still one
  Eigen::Matrix2d rounded = p;
  rounded(0, 1) += 1e-12;  // asymmetric by rounding only
  EXPECT_TRUE(is_covariance(rounded));
  Eigen::Matrix2d asymmetric = p;
  asymmetric(0, 1) = 0.9;
  EXPECT_FALSE(is_covariance(asymmetric));
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_FALSE(is_covariance(indefinite));
  Eigen::Matrix2d nan = p;
  nan(1, 1) = std::nan("");
  EXPECT_FALSE(is_covariance(nan));
}

}  // namespace
}  // namespace wmsim
