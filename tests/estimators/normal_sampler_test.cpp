#include "estimators/normal_sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace wmsim {
namespace {

TEST(NormalSampler, MomentsMatchTheStandardNormal) {
  Rng rng(1, "ziggurat");
  const int n = 400000;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = standard_normal(rng);
    s1 += x;
    s2 += x * x;
    s3 += x * x * x;
    s4 += x * x * x * x;
  }
  // 5-sigma bounds from n: var of the sample moments of N(0, 1) are 1/n, 2/n, 15/n and 96/n.
  EXPECT_NEAR(s1 / n, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
}

TEST(NormalSampler, DistributionMatchesTheNormalCdf) {
  // Kolmogorov-Smirnov: sup |F_n - Phi| below 1.95 / sqrt(n) fails with probability 0.001.
  Rng rng(2, "ziggurat");
  const int n = 200000;
  std::vector<double> xs(n);
  for (auto& x : xs) x = standard_normal(rng);
  std::sort(xs.begin(), xs.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = 0.5 * std::erfc(-xs[i] / std::sqrt(2.0));
    d = std::max({d, std::abs(phi - static_cast<double>(i) / n), std::abs(phi - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(d, 1.95 / std::sqrt(static_cast<double>(n)));
  // The tail beyond the base layer (3.44) is reached: P(|x| > 3.5) = 4.65e-4, so about 93 of n.
  const auto beyond = std::count_if(xs.begin(), xs.end(), [](double x) { return std::abs(x) > 3.5; });
  EXPECT_NEAR(static_cast<double>(beyond), 4.65e-4 * n, 5.0 * std::sqrt(4.65e-4 * n));
}

TEST(NormalSampler, DeterministicPerStream) {
  Rng a(3, "z"), b(3, "z");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(standard_normal(a), standard_normal(b));
  EXPECT_DOUBLE_EQ(gaussian(a, 2.0, 0.0), 2.0);
}

}  // namespace
}  // namespace wmsim
