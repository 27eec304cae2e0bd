#include "eval/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace wmsim {
namespace {

// Reference values computed by hand with R's type-7 rule h = (n - 1) p (they are what
// quantile(x) gives in R).
TEST(Statistics, Type7QuartilesOfOneToTen) {
  const std::vector<double> x = {7, 1, 10, 4, 2, 9, 3, 8, 6, 5};
  const Summary s = summarize(x);
  EXPECT_EQ(s.n, 10u);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.q1, 3.25);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.q3, 7.75);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
}

TEST(Statistics, Type7QuartilesOfAnOddVector) {
  // Sorted: 0.3 0.9 1.7 2.2 4.4 5.0 9.1; q1 at h = 1.5, q3 at h = 4.5.
  const std::vector<double> x = {0.3, 1.7, 2.2, 9.1, 4.4, 0.9, 5.0};
  const Summary s = summarize(x);
  EXPECT_DOUBLE_EQ(s.q1, 0.9 + 0.5 * (1.7 - 0.9));
  EXPECT_DOUBLE_EQ(s.median, 2.2);
  EXPECT_DOUBLE_EQ(s.q3, 4.4 + 0.5 * (5.0 - 4.4));
  EXPECT_NEAR(s.mean, 23.6 / 7.0, 1e-15);
  std::vector<double> sorted = {0.3, 0.9, 1.7, 2.2, 4.4, 5.0, 9.1};
  EXPECT_DOUBLE_EQ(quantile_sorted(sorted, 0.1), 0.3 + 0.6 * 0.6);  // h = 0.6
  EXPECT_DOUBLE_EQ(quantile_sorted(sorted, 0.0), 0.3);
  EXPECT_DOUBLE_EQ(quantile_sorted(sorted, 1.0), 9.1);
}

TEST(Statistics, SmallAndEmptySamples) {
  const std::vector<float> one = {2.5f};
  const Summary s1 = summarize(std::span<const float>(one));
  EXPECT_EQ(s1.n, 1u);
  EXPECT_EQ(s1.min, 2.5);
  EXPECT_EQ(s1.q1, 2.5);
  EXPECT_EQ(s1.q3, 2.5);
  EXPECT_EQ(s1.mean, 2.5);
  const std::vector<double> two = {1.0, 3.0};
  EXPECT_DOUBLE_EQ(summarize(two).q1, 1.5);
  const Summary s0 = summarize(std::span<const double>());
  EXPECT_EQ(s0.n, 0u);
  EXPECT_TRUE(std::isnan(s0.median));
  EXPECT_TRUE(std::isnan(s0.mean));
}

TEST(Statistics, MeanIsCompensated) {
  // 1e8 followed by many small values: a plain float sum would lose them.
  std::vector<double> x(1001, 1e-3);
  x[0] = 1e8;
  EXPECT_NEAR(summarize(x).mean, (1e8 + 1000 * 1e-3) / 1001.0, 1e-9);
}

TEST(Statistics, BoxStatsUseTukeyWhiskers) {
  // 1..10 and 100: q1 = 3.5, q3 = 8.5 (h = 2.5, 7.5), fences -4 and 16.
  std::vector<float> x;
  for (int i = 1; i <= 10; ++i) x.push_back(static_cast<float>(i));
  x.push_back(100.0f);
  const BoxStats b = box_stats(x);
  EXPECT_DOUBLE_EQ(b.summary.q1, 3.5);
  EXPECT_DOUBLE_EQ(b.summary.q3, 8.5);
  EXPECT_EQ(b.whisker_lo, 1.0);
  EXPECT_EQ(b.whisker_hi, 10.0);
  EXPECT_EQ(b.outliers_above, 1u);
  EXPECT_EQ(b.outliers_below, 0u);
}

TEST(Statistics, SignTestIntervalUsesExactBinomialCoverage) {
  const std::vector<double> five = {0.4, -0.1, 0.3, 0.2, 0.5};
  const Interval i5 = sign_test_median_interval(five, 0.9);
  ASSERT_TRUE(i5.valid);
  EXPECT_EQ(i5.lo, -0.1);
  EXPECT_EQ(i5.hi, 0.5);
  EXPECT_DOUBLE_EQ(i5.estimate, 0.3);
  EXPECT_DOUBLE_EQ(i5.confidence, 1.0 - 2.0 / 32.0);
  // Four values reach only 1 - 2/16 = 0.875.
  EXPECT_FALSE(sign_test_median_interval(std::vector<double>{1, 2, 3, 4}, 0.9).valid);
  // Ten values: k = 2 gives 1 - 2 * 11/1024 = 0.9785; k = 3 gives 0.8906 < 0.95.
  const std::vector<double> ten = {10, 1, 9, 2, 8, 3, 7, 4, 6, 5};
  const Interval i10 = sign_test_median_interval(ten, 0.95);
  ASSERT_TRUE(i10.valid);
  EXPECT_EQ(i10.lo, 2.0);
  EXPECT_EQ(i10.hi, 9.0);
  EXPECT_NEAR(i10.confidence, 1.0 - 22.0 / 1024.0, 1e-12);
  const Interval i10b = sign_test_median_interval(ten, 0.85);
  EXPECT_EQ(i10b.lo, 3.0);
  EXPECT_EQ(i10b.hi, 8.0);
}

TEST(Statistics, BootstrapIsSeededAndReproducible) {
  std::vector<double> a, b;
  Rng data(5, "data");
  for (int i = 0; i < 50; ++i) {
    a.push_back(data.normal());
    b.push_back(data.normal(0.5, 1.0));
  }
  Rng r1(9, "boot"), r2(9, "boot"), r3(10, "boot");
  const Interval x = bootstrap_median_difference(a, b, r1);
  const Interval y = bootstrap_median_difference(a, b, r2);
  const Interval z = bootstrap_median_difference(a, b, r3);
  EXPECT_EQ(x.lo, y.lo);
  EXPECT_EQ(x.hi, y.hi);
  EXPECT_TRUE(x.lo != z.lo || x.hi != z.hi);
  EXPECT_LE(x.lo, x.estimate);
  EXPECT_GE(x.hi, x.estimate);
}

TEST(Statistics, BootstrapIntervalFindsAKnownShift) {
  // Normal samples of 400 each, medians 0 and 1. The sample median's sd is about
  // sqrt(pi/2) / sqrt(n) = 0.063, so the difference's is 0.089: a 95 % interval is about +-0.17
  // wide and excludes 0 by more than 9 sd; 1 lies inside unless the fixed seed is a 5 % case.
  std::vector<double> a, b;
  Rng data(11, "shift");
  for (int i = 0; i < 400; ++i) {
    a.push_back(data.normal());
    b.push_back(data.normal(1.0, 1.0));
  }
  Rng rng(3, "boot");
  const Interval iv = bootstrap_median_difference(a, b, rng, {2000, 0.95});
  ASSERT_TRUE(iv.valid);
  EXPECT_GT(iv.lo, 0.0);
  EXPECT_LT(iv.lo, 1.0);
  EXPECT_GT(iv.hi, 1.0);
  EXPECT_LT(iv.hi - iv.lo, 0.5);
  std::vector<double> d;
  for (int i = 0; i < 400; ++i) d.push_back(b[i] - a[i]);
  const Interval ip = bootstrap_median(d, rng);
  EXPECT_GT(ip.lo, 0.5);
  EXPECT_LT(ip.hi, 1.5);
}

TEST(Statistics, BootstrapRejectsBadParameters) {
  Rng rng(1, "x");
  const std::vector<double> a = {1, 2};
  EXPECT_THROW(bootstrap_median_difference(a, a, rng, {0, 0.9}), std::invalid_argument);
  EXPECT_THROW(bootstrap_median(a, rng, {100, 1.0}), std::invalid_argument);
  EXPECT_FALSE(bootstrap_median(std::vector<double>{}, rng).valid);
}

}  // namespace
}  // namespace wmsim
