#include "estimators/pose_pf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "localization_harness.hpp"

namespace wmsim {
namespace {

using synthetic::RunErrors;

RunErrors run(std::uint64_t seed, double seconds, const PosePfParams& pp = {}) {
  return synthetic::run_localization<PosePf>(seed, seconds, pp, "pose_pf");
}

TEST(PosePf, ConvergesAndStaysWithinBounds) {
  // Measured over 60 seeds x 60 s: median pose error 0.027 m, 90 % below 0.053 m, largest 0.20 m.
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors r = run(seed, 30.0);
    EXPECT_LT(synthetic::median(r.pose_error), 0.06) << "seed " << seed;
    EXPECT_LT(r.max_error, 0.5) << "seed " << seed;
    // Twist by differencing is noisy (docs/thesis.md §7 finding 1), but bounded.
    EXPECT_LT(synthetic::median(r.twist_error), 1.5) << "seed " << seed;
  }
}

TEST(PosePf, PooledAccuracyHasNotRegressed) {
  // The bounds above leave room for a 2x regression; this one does not. Seeds 1-3 x 30 s pooled:
  // the median measured when the bound was set, 0.0267 m; a run is a pure function of its
  // seed, so a change beyond a quarter is a change of the filter.
  std::vector<double> pose;
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors r = run(seed, 30.0);
    pose.insert(pose.end(), r.pose_error.begin(), r.pose_error.end());
  }
  EXPECT_LT(synthetic::median(pose), 1.25 * 0.0267);
}

TEST(PosePf, FarBetterThanOdometryAlone) {
  synthetic::expect_far_better_than_odometry<PosePf>(PosePfParams{}, "pose_pf");
}

TEST(PosePf, RecoversFromAKidnapping) {
  // The robot is carried 1.5 m towards the centre without its odometry noticing. Measured over 8
  // seeds: back within 0.2 m after 0.4 to 3.7 s. Bound: 5 s, and within 0.3 m for the rest.
  for (std::uint64_t seed : {1, 2, 3}) {
    synthetic::expect_kidnap_recovery<PosePf>(seed, PosePfParams{}, "pose_pf", 1.5, 1.0, 5.0);
  }
}

TEST(PosePf, SameSeedSameEstimates) {
  const RunErrors a = run(5, 3.0), b = run(5, 3.0);
  EXPECT_EQ(a.pose_error, b.pose_error);
}

}  // namespace
}  // namespace wmsim
