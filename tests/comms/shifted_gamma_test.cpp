#include "comms/shifted_gamma.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tests/comms/stats.hpp"

namespace wmsim {
namespace {

TEST(RegularizedGammaP, MatchesReferenceValues) {
  // P(a, x) computed independently at 30 significant digits (mpmath.gammainc(a, 0, x,
  // regularized=True)); the cases cover both the series (x < a + 1) and the fraction branch.
  struct Case {
    double a, x, p;
  };
  const Case cases[] = {
      {2.25, 0.5, 0.058711372054767149126}, {2.25, 2.0, 0.52105552724055994406},   {2.25, 3.25, 0.78950987826636335651},
      {2.25, 6.0, 0.97501500780305939701},  {2.25, 15.0, 0.99999135511451350322},  {0.5, 0.1, 0.34527915398142297956},
      {0.1, 2.0, 0.99432617602018847196},   {10.0, 5.0, 0.031828057306204811737},  {10.0, 15.0, 0.93014633930059023231},
      {100.0, 90.0, 0.1582209891864301681}, {100.0, 110.0, 0.8417213299399129062}, {1e-3, 1e-3, 0.9936876467088602901},
  };
  for (const Case& c : cases) EXPECT_NEAR(regularized_gamma_p(c.a, c.x), c.p, 1e-13) << "a=" << c.a << " x=" << c.x;
}

TEST(RegularizedGammaP, MatchesClosedForms) {
  for (double x = 0.01; x < 40.0; x *= 1.3) {
    // Shape 1 is the exponential law; shape 1/2 gives erf(sqrt(x)).
    EXPECT_NEAR(regularized_gamma_p(1.0, x), -std::expm1(-x), 1e-14) << x;
    EXPECT_NEAR(regularized_gamma_p(0.5, x), std::erf(std::sqrt(x)), 1e-14) << x;
    // Recurrence P(a + 1, x) = P(a, x) - x^a e^-x / Gamma(a + 1), at the thesis's shape 2.25 (docs/thesis.md §3).
    const double a = 1.25;
    const double step = std::exp(a * std::log(x) - x - std::lgamma(a + 1.0));
    EXPECT_NEAR(regularized_gamma_p(a + 1.0, x), regularized_gamma_p(a, x) - step, 1e-14) << x;
  }
}

TEST(RegularizedGammaP, EdgesAndContinuityAtTheBranchSwitch) {
  EXPECT_EQ(regularized_gamma_p(2.25, 0.0), 0.0);
  EXPECT_EQ(regularized_gamma_p(2.25, std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_TRUE(std::isnan(regularized_gamma_p(0.0, 1.0)));
  EXPECT_TRUE(std::isnan(regularized_gamma_p(2.0, -1.0)));
  for (double a : {0.3, 2.25, 50.0}) {
    const double x = a + 1.0;
    EXPECT_NEAR(regularized_gamma_p(a, std::nextafter(x, 0.0)), regularized_gamma_p(a, x), 1e-13) << a;
  }
  double previous = 0.0;
  for (double x = 0.0; x < 20.0; x += 0.05) {
    const double p = regularized_gamma_p(2.25, x);
    EXPECT_GE(p, previous) << x;
    previous = p;
  }
}

TEST(ShiftedGamma, ShapeAndScaleOfTheSpecStates) {
  // docs/thesis.md §3: k = 2.25 in both states, theta = 6.67 ms (good) and 66.7 ms (bad).
  const ShiftedGamma good = ShiftedGamma::of(LinkStateParams{});
  const ShiftedGamma bad = ShiftedGamma::of(NetworkParams{}.bad);
  EXPECT_NEAR(good.shape, 2.25, 1e-12);
  EXPECT_NEAR(bad.shape, 2.25, 1e-12);
  EXPECT_NEAR(good.scale_s, 0.010 * 0.010 / 0.015, 1e-15);
  EXPECT_NEAR(bad.scale_s, 0.100 * 0.100 / 0.150, 1e-15);
  EXPECT_NEAR(good.mean(), 0.035, 1e-15);
  EXPECT_NEAR(bad.mean(), 0.300, 1e-15);
  EXPECT_NEAR(std::sqrt(good.variance()), 0.010, 1e-15);
  EXPECT_NEAR(std::sqrt(bad.variance()), 0.100, 1e-15);
  EXPECT_EQ(good.cdf(0.020), 0.0);
  EXPECT_EQ(good.cdf(0.0), 0.0);
}

TEST(ShiftedGamma, SamplesFollowTheCdf) {
  for (const LinkStateParams& p : {LinkStateParams{}, NetworkParams{}.bad}) {
    const ShiftedGamma law = ShiftedGamma::of(p);
    Rng rng(11, "shifted_gamma_test");
    std::vector<double> xs(100000);
    for (double& x : xs) {
      x = law.sample(rng);
      ASSERT_GT(x, law.shift_s);
    }
    std::vector<double> copy = xs;
    EXPECT_LT(test::ks_statistic(xs, [&](double x) { return law.cdf(x); }), test::ks_critical(xs.size()));
    // The same check rejects a law whose mean is off by a fifth of a standard deviation.
    ShiftedGamma wrong = law;
    wrong.shift_s += 0.2 * std::sqrt(law.variance());
    EXPECT_GT(test::ks_statistic(copy, [&](double x) { return wrong.cdf(x); }), test::ks_critical(copy.size()));
  }
}

}  // namespace
}  // namespace wmsim
