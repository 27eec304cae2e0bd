// ANEES over independent runs: an exact Kalman filter is inside its band at about the nominal
// share of report times; one told three times too little noise is not.
#include "study/consistency_over_runs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "base/rng.hpp"

namespace wmsim {
namespace {

// N runs of a Kalman filter tracking a 2-D random walk (each axis: x += w, w ~ N(0, q); z = x + v,
// v ~ N(0, r)), told q and r_assumed: each run's NEES (dof 2) at each of `times` steps.
std::vector<std::vector<double>> kalman_runs(std::size_t runs, std::size_t times, double r_assumed,
                                             std::uint64_t seed) {
  constexpr double q = 0.01, r = 0.04;
  std::vector<std::vector<double>> nees(runs);
  for (std::size_t n = 0; n < runs; ++n) {
    Rng rng(seed, "anees/run" + std::to_string(n));
    double x[2] = {0, 0}, est[2] = {0, 0}, P = 1.0;
    for (double& xi : x) xi = rng.normal(0.0, 1.0);  // the prior: N(0, 1), as the filter assumes
    for (std::size_t k = 0; k < times; ++k) {
      P += q;
      const double K = P / (P + r_assumed);
      double e2 = 0.0;
      for (int a = 0; a < 2; ++a) {
        x[a] += rng.normal(0.0, std::sqrt(q));
        const double z = x[a] + rng.normal(0.0, std::sqrt(r));
        est[a] += K * (z - est[a]);
        e2 += (x[a] - est[a]) * (x[a] - est[a]);
      }
      P *= 1.0 - K;
      nees[n].push_back(e2 / P);
    }
  }
  return nees;
}

TEST(AneesOverRuns, TheBandIsChiSquareOverRuns) {
  // N = 1, d = 2: chi2(2)'s 2.5 % and 97.5 % quantiles, -2 ln(0.975) and -2 ln(0.025).
  const AneesBand b = anees_band(1, 2);
  EXPECT_NEAR(b.lo, -2.0 * std::log(0.975), 1e-9);
  EXPECT_NEAR(b.hi, -2.0 * std::log(0.025), 1e-9);
  // More runs, a narrower band around d.
  const AneesBand b50 = anees_band(50, 2);
  EXPECT_LT(b50.lo, 2.0);
  EXPECT_GT(b50.hi, 2.0);
  EXPECT_LT(b50.hi - b50.lo, 0.25 * (b.hi - b.lo));
}

TEST(AneesOverRuns, AnExactKalmanFilterIsInsideItsBandAtAboutTheNominalShare) {
  const AneesOverRuns a = anees_over_runs(kalman_runs(50, 400, 0.04, 1), 2);
  EXPECT_EQ(a.runs, 50u);
  EXPECT_EQ(a.times, 400u);
  EXPECT_EQ(a.degenerate, 0u);
  RecordProperty("share_inside", std::to_string(a.share_inside));
  // 95 % nominal; the report times are correlated within a run, so the share of 400 wanders more
  // than a binomial's: these bounds are wide on purpose, and the told-wrong filter is far outside.
  EXPECT_GT(a.share_inside, 0.85);
  EXPECT_NEAR(a.mean, 2.0, 0.2);
  ASSERT_TRUE(a.mean_over_runs.valid);
  EXPECT_LT(a.mean_over_runs.lo, 2.0);
  EXPECT_GT(a.mean_over_runs.hi, 2.0);
  EXPECT_NEAR(a.median_nees, 2.0 * std::log(2.0), 0.15);  // chi2(2)'s median: 2 ln 2
}

TEST(AneesOverRuns, AFilterToldThreeTimesTooLittleNoiseIsOutside) {
  const AneesOverRuns a = anees_over_runs(kalman_runs(50, 400, 0.04 / 3.0, 1), 2);
  EXPECT_LT(a.share_inside, 0.05);
  EXPECT_GT(a.mean_over_runs.lo, 2.0);
}

TEST(AneesOverRuns, DegenerateValuesAreCountedApartNeverAveraged) {
  std::vector<std::vector<double>> nees = {{1.0, 2.0, std::numeric_limits<double>::quiet_NaN()},
                                           {3.0, std::numeric_limits<double>::infinity(), 1.0}};
  const AneesOverRuns a = anees_over_runs(nees, 2);
  EXPECT_EQ(a.degenerate, 2u);
  EXPECT_EQ(a.times, 1u);  // only the first time has every run finite
  EXPECT_DOUBLE_EQ(a.mean, 2.0);
  EXPECT_TRUE(std::isfinite(a.median_nees));
}

TEST(AneesOverRuns, ATimeNotScoredIsNeitherASampleNorDegenerate) {
  const std::vector<std::vector<double>> nees = {{1.0, -1.0, 2.0}, {3.0, 2.0, 2.0}};
  const AneesOverRuns a = anees_over_runs(nees, 2);
  EXPECT_EQ(a.degenerate, 0u);
  EXPECT_EQ(a.times, 2u);  // the second time lacks run 0
  EXPECT_DOUBLE_EQ(a.mean, 2.0);
  ASSERT_TRUE(a.mean_over_runs.valid);
  EXPECT_DOUBLE_EQ(a.mean_over_runs.estimate, 0.5 * (1.5 + 7.0 / 3.0));
}

// A team's tracks, each tested over the runs on its own: an exact filter on three tracks is inside
// at about the nominal share of the (track, time) pairs; a told-wrong one on one of them pulls the
// share down by a third.
TEST(AneesOverRuns, TracksAreEachTestedOverTheRunsAndPooled) {
  const std::vector<std::vector<std::vector<double>>> exact = {
      kalman_runs(40, 300, 0.04, 2), kalman_runs(40, 300, 0.04, 3), kalman_runs(40, 300, 0.04, 4)};
  const AneesOverRuns a = anees_over_runs_of_tracks(exact, 2);
  EXPECT_EQ(a.runs, 40u);
  EXPECT_EQ(a.times, 900u);
  EXPECT_EQ(a.inside, anees_over_runs(exact[0], 2).inside + anees_over_runs(exact[1], 2).inside +
                          anees_over_runs(exact[2], 2).inside);
  EXPECT_GT(a.share_inside, 0.85);
  EXPECT_NEAR(a.mean, 2.0, 0.2);
  ASSERT_TRUE(a.mean_over_runs.valid);
  EXPECT_LT(a.mean_over_runs.lo, 2.0);
  EXPECT_GT(a.mean_over_runs.hi, 2.0);
  std::vector<std::vector<std::vector<double>>> one_wrong = exact;
  one_wrong[1] = kalman_runs(40, 300, 0.04 / 3.0, 3);
  const AneesOverRuns b = anees_over_runs_of_tracks(one_wrong, 2);
  EXPECT_LT(b.share_inside, 0.7);
  EXPECT_GT(b.share_inside, 0.55);
}

}  // namespace
}  // namespace wmsim
