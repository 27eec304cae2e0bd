#include "estimators/pose_pf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimators/odometry_localizer.hpp"
#include "synthetic_world.hpp"

namespace wmsim {
namespace {

struct RunErrors {
  std::vector<double> pose_error;  ///< per period, SPEC §6
  std::vector<double> twist_error;
  double max_error = 0.0;
};

// Robot 0 of a synthetic world for `seconds`, localized by the pose PF from its known start.
RunErrors run(std::uint64_t seed, double seconds, const PosePfParams& pp = {}) {
  synthetic::World w({}, seed);
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, w.params().landmarks, w.params().wall_half);
  PosePf pf(pp, sm, lm, {5.25, 3.75});
  Rng rng(seed, "pose_pf");
  PosePf::State s;
  pf.initialize(s, w.pose(0), 0, rng);
  RunErrors r;
  const int steps = static_cast<int>(seconds / w.period_s());
  for (int k = 0; k < steps; ++k) {
    w.step();
    pf.update(s, w.sense(0), rng);
    EXPECT_EQ(s.estimate.t, w.t());
    const double e = synthetic::pose_error(s.estimate.pose, w.pose(0));
    r.pose_error.push_back(e);
    r.max_error = std::max(r.max_error, e);
    r.twist_error.push_back(norm(rotate(s.estimate.twist.v, s.estimate.pose.theta) - w.velocity_in_field(0)));
  }
  return r;
}

TEST(PosePf, ConvergesAndStaysWithinBounds) {
  // Measured over 60 seeds x 60 s: median pose error 0.027 m, 90 % below 0.053 m, largest 0.20 m.
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors r = run(seed, 30.0);
    EXPECT_LT(synthetic::median(r.pose_error), 0.06) << "seed " << seed;
    EXPECT_LT(r.max_error, 0.5) << "seed " << seed;
    // Twist by differencing is noisy (SPEC §7 finding 1), but bounded.
    EXPECT_LT(synthetic::median(r.twist_error), 1.5) << "seed " << seed;
  }
}

TEST(PosePf, FarBetterThanOdometryAlone) {
  synthetic::World w({}, 7);
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, w.params().landmarks, w.params().wall_half);
  const PosePfParams pp;
  PosePf pf(pp, sm, lm, {5.25, 3.75});
  Rng rng(7, "pose_pf");
  PosePf::State s;
  pf.initialize(s, w.pose(0), 0, rng);
  OdometryLocalizer::State naive;
  OdometryLocalizer::initialize(naive, w.pose(0), 0);
  for (int k = 0; k < 2000; ++k) {
    w.step();
    const SensorFrame f = w.sense(0);
    pf.update(s, f, rng);
    OdometryLocalizer::update(naive, f, w.period_s());
  }
  EXPECT_LT(norm(s.estimate.pose.p - w.pose(0).p) * 5.0, norm(naive.estimate.pose.p - w.pose(0).p));
}

TEST(PosePf, RecoversFromAKidnapping) {
  // The robot is carried 1.5 m towards the centre without its odometry noticing. Measured over 8
  // seeds: back within 0.2 m after 0.4 to 3.7 s. Bound: 5 s, and within 0.3 m for the rest.
  for (std::uint64_t seed : {1, 2, 3}) {
    synthetic::World w({}, seed);
    const SensorModel sm(SensorModelParams{});
    LandmarkModel lm(sm, w.params().landmarks, w.params().wall_half);
    const PosePfParams pp;
    PosePf pf(pp, sm, lm, {5.25, 3.75});
    Rng rng(seed, "pose_pf");
    PosePf::State s;
    pf.initialize(s, w.pose(0), 0, rng);
    int back_at = -1;
    for (int k = 0; k < 600; ++k) {
      if (k == 300) {
        Pose2 p = w.pose(0);
        p.p -= 1.5 * (p.p / norm(p.p));
        w.kidnap(0, p);
      }
      w.step();
      pf.update(s, w.sense(0), rng);
      const double e = norm(s.estimate.pose.p - w.pose(0).p);
      if (k == 302) {
        EXPECT_GT(e, 1.0);  // really lost
      }
      if (k > 300 && back_at < 0 && e < 0.2) back_at = k;
      if (back_at > 0 && k > back_at + 30) {
        EXPECT_LT(e, 0.3) << "seed " << seed << " step " << k;
      }
    }
    ASSERT_GT(back_at, 0) << "seed " << seed;
    EXPECT_LT((back_at - 300) * w.period_s(), 5.0) << "seed " << seed;
  }
}

TEST(PosePf, SameSeedSameEstimates) {
  const RunErrors a = run(5, 3.0), b = run(5, 3.0);
  EXPECT_EQ(a.pose_error, b.pose_error);
}

}  // namespace
}  // namespace wmsim
