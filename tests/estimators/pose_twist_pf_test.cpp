#include "estimators/pose_twist_pf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "localization_harness.hpp"

namespace wmsim {
namespace {

using synthetic::RunErrors;

RunErrors run(std::uint64_t seed, double seconds, const PoseTwistPfParams& pp = {}) {
  return synthetic::run_localization<PoseTwistPf>(seed, seconds, pp, "pose_twist_pf");
}

TEST(PoseTwistPf, ConvergesAndStaysWithinBounds) {
  // Measured over 20 seeds x 60 s: median pose error 0.026 m, 90 % below 0.050 m, largest 0.16 m
  // (120 seeds: 0.44 m); median twist error 0.27 m/s, under a third of the pose PF's 0.94 m/s
  // (SPEC §7 finding 2).
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors r = run(seed, 30.0);
    EXPECT_LT(synthetic::median(r.pose_error), 0.06) << "seed " << seed;
    EXPECT_LT(r.max_error, 0.5) << "seed " << seed;
    EXPECT_LT(synthetic::median(r.twist_error), 0.45) << "seed " << seed;
  }
}

TEST(PoseTwistPf, FarBetterThanOdometryAlone) {
  synthetic::expect_far_better_than_odometry<PoseTwistPf>(PoseTwistPfParams{}, "pose_twist_pf");
}

TEST(PoseTwistPf, RecoversFromAKidnapping) {
  // The robot is carried 1 m towards the centre without its odometry noticing. Measured over 8
  // seeds: back within 0.2 m after 0.5 to 4.4 s; bound 8 s, and within 0.3 m for the rest. (Carried
  // 1.5 m it took up to 12 s, and once longer than 20 s: recovery particles drawn around the mean
  // twist disagree with the odometry, so fewer of them survive than in the pose filter.)
  for (std::uint64_t seed : {1, 2, 3}) {
    synthetic::expect_kidnap_recovery<PoseTwistPf>(seed, PoseTwistPfParams{}, "pose_twist_pf", 1.0, 0.7, 8.0);
  }
}

TEST(PoseTwistPf, SameSeedSameEstimates) {
  const RunErrors a = run(5, 3.0), b = run(5, 3.0);
  EXPECT_EQ(a.pose_error, b.pose_error);
}

}  // namespace
}  // namespace wmsim
