#include "estimators/pose_twist_pf.hpp"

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
RunErrors run(std::uint64_t seed, double seconds, const PoseTwistPfParams& pp = {}) {
  synthetic::World w({}, seed);
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, w.params().landmarks, w.params().wall_half);
  PoseTwistPf pf(pp, sm, lm, {5.25, 3.75});
  Rng rng(seed, "pose_twist_pf");
  PoseTwistPf::State s;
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
  synthetic::World w({}, 7);
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, w.params().landmarks, w.params().wall_half);
  const PoseTwistPfParams pp;
  PoseTwistPf pf(pp, sm, lm, {5.25, 3.75});
  Rng rng(7, "pose_twist_pf");
  PoseTwistPf::State s;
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

TEST(PoseTwistPf, RecoversFromAKidnapping) {
  // The robot is carried 1 m towards the centre without its odometry noticing. Measured over 8
  // seeds: back within 0.2 m after 0.5 to 4.4 s; bound 8 s, and within 0.3 m for the rest. (Carried
  // 1.5 m it took up to 12 s, and once longer than 20 s: recovery particles drawn around the mean
  // twist disagree with the odometry, so fewer of them survive than in the pose filter.)
  for (std::uint64_t seed : {1, 2, 3}) {
    synthetic::World w({}, seed);
    const SensorModel sm(SensorModelParams{});
    LandmarkModel lm(sm, w.params().landmarks, w.params().wall_half);
    const PoseTwistPfParams pp;
    PoseTwistPf pf(pp, sm, lm, {5.25, 3.75});
    Rng rng(seed, "pose_twist_pf");
    PoseTwistPf::State s;
    pf.initialize(s, w.pose(0), 0, rng);
    int back_at = -1;
    for (int k = 0; k < 600; ++k) {
      if (k == 300) {
        Pose2 p = w.pose(0);
        p.p -= 1.0 * (p.p / norm(p.p));
        w.kidnap(0, p);
      }
      w.step();
      pf.update(s, w.sense(0), rng);
      const double e = norm(s.estimate.pose.p - w.pose(0).p);
      if (k == 302) {
        EXPECT_GT(e, 0.7);  // really lost
      }
      if (k > 300 && back_at < 0 && e < 0.2) back_at = k;
      if (back_at > 0 && k > back_at + 30) {
        EXPECT_LT(e, 0.3) << "seed " << seed << " step " << k;
      }
    }
    ASSERT_GT(back_at, 0) << "seed " << seed;
    EXPECT_LT((back_at - 300) * w.period_s(), 8.0) << "seed " << seed;
  }
}

TEST(PoseTwistPf, SameSeedSameEstimates) {
  const RunErrors a = run(5, 3.0), b = run(5, 3.0);
  EXPECT_EQ(a.pose_error, b.pose_error);
}

}  // namespace
}  // namespace wmsim
