// The paired comparisons: exact values where they are known in closed form, and the error rates
// of the decisions under their nulls, bounded by the number of simulated families.
#include "study/inference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "base/rng.hpp"

namespace wmsim {
namespace {

std::vector<double> draw(Rng& rng, std::size_t n, double mean, double sigma) {
  std::vector<double> d(n);
  for (double& x : d) x = rng.normal(mean, sigma);
  return d;
}

// Three standard errors of a rate p estimated from `families` draws: the slack of a bound.
double slack(double p, int families) { return 3.0 * std::sqrt(p * (1.0 - p) / families); }

TEST(Inference, HodgesLehmannAndItsIntervalAreExact) {
  const std::vector<double> d = {1, 2, 3, 4, 5};
  const PairedEffect e = paired_effect(d, 0.9);
  EXPECT_EQ(e.n, 5u);
  EXPECT_DOUBLE_EQ(e.median, 3.0);
  EXPECT_DOUBLE_EQ(e.hodges_lehmann, 3.0);
  // n = 5: P(T+ <= 0) = 1/32, so the widest interval [W_(1), W_(15)] covers 1 - 2/32.
  ASSERT_TRUE(e.hl_interval.valid);
  EXPECT_DOUBLE_EQ(e.hl_interval.lo, 1.0);
  EXPECT_DOUBLE_EQ(e.hl_interval.hi, 5.0);
  EXPECT_DOUBLE_EQ(e.hl_interval.confidence, 1.0 - 2.0 / 32.0);
  // At 95 % five values are too few.
  EXPECT_FALSE(paired_effect(d, 0.95).hl_interval.valid);
}

TEST(Inference, SignedRankAndSignTestPValuesAreExact) {
  const std::vector<double> up = {0.3, 1.2, 0.7, 2.0, 0.1};
  EXPECT_DOUBLE_EQ(signed_rank_p(up, 0.0, false), 1.0 / 32.0);
  EXPECT_DOUBLE_EQ(signed_rank_p(up, 0.0, true), 1.0);
  EXPECT_DOUBLE_EQ(sign_test_p(up, 0.0, false), 1.0 / 32.0);
  // n = 10 with T+ = 8 (ranks 1, 3 and 4 positive): P(T+ <= 8) = 25 / 1024.
  const std::vector<double> d = {0.1, -0.2, 0.3, 0.4, -0.5, -0.6, -0.7, -0.8, -0.9, -1.0};
  EXPECT_DOUBLE_EQ(signed_rank_p(d, 0.0, true), 25.0 / 1024.0);
  // A shift moves the null's centre: the same values are "above -2" with certainty's p.
  EXPECT_DOUBLE_EQ(signed_rank_p(d, -2.0, false), 1.0 / 1024.0);
  // Tied magnitudes are exact over their midranks: every sign pattern counted by brute force.
  const std::vector<double> tied = {1, 1, -1, 2, 2, 2, -3, 4};
  const std::vector<double> midrank = {2, 2, 2, 5, 5, 5, 7, 8};  // of |d| = 1, 1, 1, 2, 2, 2, 3, 4
  double observed = 0;
  for (std::size_t i = 0; i < tied.size(); ++i) observed += tied[i] > 0 ? midrank[i] : 0.0;
  int at_most = 0, at_least = 0;
  for (int mask = 0; mask < 256; ++mask) {
    double t = 0;
    for (int i = 0; i < 8; ++i) t += (mask >> i & 1) ? midrank[static_cast<std::size_t>(i)] : 0.0;
    at_most += t <= observed;
    at_least += t >= observed;
  }
  EXPECT_DOUBLE_EQ(signed_rank_p(tied, 0.0, true), at_most / 256.0);
  EXPECT_DOUBLE_EQ(signed_rank_p(tied, 0.0, false), at_least / 256.0);
  // Identical variants against a margin: every |d - m| ties, and the p is the sign pattern's 2^-n.
  const std::vector<double> zero(6, 0.0);
  EXPECT_DOUBLE_EQ(signed_rank_p(zero, -0.5, false), 1.0 / 64.0);
  EXPECT_DOUBLE_EQ(signed_rank_p(zero, 0.5, true), 1.0 / 64.0);
}

TEST(Inference, HolmAdjustsStepDownInTheOrderGiven) {
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  const std::vector<double> a = holm_adjust(p);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[3], 0.02);
  EXPECT_DOUBLE_EQ(a[0], 0.03);
  EXPECT_DOUBLE_EQ(a[2], 0.06);
  EXPECT_DOUBLE_EQ(a[1], 0.06);  // 0.04 x 1, raised to the earlier 0.06
  EXPECT_DOUBLE_EQ(holm_adjust(std::vector<double>{0.6, 0.7})[0], 1.0);
}

TEST(Inference, BenjaminiHochbergAdjustsStepUpInTheOrderGiven) {
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  const std::vector<double> a = benjamini_hochberg_adjust(p);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[3], 0.02);  // 4 x 0.005 / 1
  EXPECT_DOUBLE_EQ(a[0], 0.02);  // 4 x 0.01 / 2
  EXPECT_DOUBLE_EQ(a[2], 0.04);  // 4 x 0.03 / 3
  EXPECT_DOUBLE_EQ(a[1], 0.04);  // 4 x 0.04 / 4
  // Step-up: a small p late in the order is lowered to a larger one's adjusted value.
  const std::vector<double> b = benjamini_hochberg_adjust(std::vector<double>{0.03, 0.031, 0.032});
  EXPECT_DOUBLE_EQ(b[0], 0.032);
  EXPECT_DOUBLE_EQ(b[1], 0.032);
  EXPECT_DOUBLE_EQ(b[2], 0.032);
  EXPECT_DOUBLE_EQ(benjamini_hochberg_adjust(std::vector<double>{0.9})[0], 0.9);
  // Never above Holm's.
  const std::vector<double> h = holm_adjust(p);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_LE(a[i], h[i]);
}

// 300 comparisons, 60 of them with an effect: the share of false claims among the claims stays
// below alpha on average, and more effects are found than under Holm.
TEST(Inference, BenjaminiHochbergHoldsTheFalseDiscoveryRate) {
  Rng rng(14, "inference/fdr");
  constexpr int kFamilies = 200, kTests = 300, kTrue = 60;
  double fdp_sum = 0;
  long found_bh = 0, found_holm = 0;
  for (int f = 0; f < kFamilies; ++f) {
    std::vector<double> p;
    for (int c = 0; c < kTests; ++c) p.push_back(signed_rank_p(draw(rng, 20, c < kTrue ? -0.8 : 0.0, 1.0), 0.0, true));
    const std::vector<double> a = benjamini_hochberg_adjust(p), h = holm_adjust(p);
    int claims = 0, false_claims = 0;
    for (int c = 0; c < kTests; ++c) {
      if (a[c] < 0.05) {
        ++claims;
        false_claims += c >= kTrue;
        found_bh += c < kTrue;
      }
      found_holm += c < kTrue && h[c] < 0.05;
    }
    fdp_sum += claims ? static_cast<double>(false_claims) / claims : 0.0;
  }
  const double fdr = fdp_sum / kFamilies;
  RecordProperty("fdr", std::to_string(fdr));
  // BH holds the rate at alpha m0 / m = 0.04 here; the bound is alpha with the sample's slack.
  EXPECT_LE(fdr, 0.05 + slack(0.05, kFamilies));
  EXPECT_GT(found_bh, found_holm);
}

// The same variant twice: the differences are centred on zero. "lower" or "higher" at alpha 0.05
// may come at most at the nominal rate.
TEST(Inference, ADecisionUnderTheNullDiffersAtMostAtTheNominalRate) {
  Rng rng(11, "inference/null");
  constexpr int kFamilies = 4000;
  int differs = 0;
  for (int f = 0; f < kFamilies; ++f) {
    const std::vector<double> d = draw(rng, 20, 0.0, 1.0);
    const MarginTests t = margin_tests(d, 0.0);
    const Decision v = decide(t.lower, t.higher, t.equivalence());
    differs += v == Decision::lower || v == Decision::higher;
  }
  const double rate = static_cast<double>(differs) / kFamilies;
  RecordProperty("null_rate", std::to_string(rate));
  EXPECT_LE(rate, 0.05 + slack(0.05, kFamilies));
  // And not far below it: the exact test at n = 20 is nearly continuous, so a rule that never
  // decides would fail here.
  EXPECT_GE(rate, 0.04 - slack(0.05, kFamilies));
}

// A family of 27 null comparisons: with Holm, any false claim in at most 5 % of the families.
TEST(Inference, HolmHoldsTheFamilyWiseRateUnderTheGlobalNull) {
  Rng rng(12, "inference/family");
  constexpr int kFamilies = 1500;
  int any = 0, any_unadjusted = 0;
  for (int f = 0; f < kFamilies; ++f) {
    std::vector<double> p;
    for (int c = 0; c < 27; ++c) p.push_back(signed_rank_p(draw(rng, 20, 0.0, 1.0), 0.0, true));
    const std::vector<double> a = holm_adjust(p);
    bool hit = false, hit_raw = false;
    for (std::size_t c = 0; c < p.size(); ++c) {
      hit |= a[c] < 0.05;
      hit_raw |= p[c] < 0.05;
    }
    any += hit;
    any_unadjusted += hit_raw;
  }
  EXPECT_LE(static_cast<double>(any) / kFamilies, 0.05 + slack(0.05, kFamilies));
  // Unadjusted, the family errs far more often (1 - 0.95^27 = 75 % for exact tests).
  EXPECT_GT(static_cast<double>(any_unadjusted) / kFamilies, 0.5);
}

TEST(Inference, AClearEffectIsFoundAndASmallOneIsEquivalent) {
  Rng rng(13, "inference/power");
  constexpr int kFamilies = 500;
  int lower = 0, equivalent = 0, tost_at_margin = 0;
  for (int f = 0; f < kFamilies; ++f) {
    // B lower than A by one standard deviation, margin a tenth of it: found nearly always.
    MarginTests t = margin_tests(draw(rng, 20, -1.0, 1.0), 0.1);
    lower += decide(t.lower, t.higher, t.equivalence()) == Decision::lower;
    // No effect, small spread, a wide margin: equivalent nearly always.
    t = margin_tests(draw(rng, 20, 0.0, 0.1), 0.5);
    equivalent += decide(t.lower, t.higher, t.equivalence()) == Decision::equivalent;
    // An effect exactly at the margin is the equivalence test's null: at most alpha.
    t = margin_tests(draw(rng, 20, 0.5, 0.1), 0.5);
    tost_at_margin += decide(t.lower, t.higher, t.equivalence()) == Decision::equivalent;
  }
  EXPECT_GE(lower, 0.95 * kFamilies);
  EXPECT_GE(equivalent, 0.95 * kFamilies);
  EXPECT_LE(static_cast<double>(tost_at_margin) / kFamilies, 0.05 + slack(0.05, kFamilies));
}

}  // namespace
}  // namespace wmsim
