#include "estimators/pose_twist_ekf.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "estimators/components.hpp"
#include "estimators/pose_twist_pf.hpp"
#include "localization_harness.hpp"

#include "tests/allocation_counter.hpp"

namespace wmsim {
namespace {

using synthetic::RunErrors;
using EkfLocalization = synthetic::Localization<PoseTwistEkf, PoseTwistPfParams>;

struct Fixture {
  SensorModel sm{SensorModelParams{}};
  LandmarkModel lm;
  PoseTwistEkf ekf;
  // vision_weight 1: the assumed vision noise as it is, for the hand computations.
  explicit Fixture(std::vector<Vec2> landmarks, PoseTwistEkfParams e = with_vision_weight(1.0))
      : lm(sm, std::move(landmarks), {5.5, 4.0}), ekf(PoseTwistPfParams{}, sm, lm, {}, e) {}
  static PoseTwistEkfParams with_vision_weight(double w) {
    PoseTwistEkfParams e;
    e.vision_weight = w;
    return e;
  }
};

TEST(PoseTwistEkf, CompassUpdateMatchesHandComputation) {
  // Prior theta 0.1 with variance 0.05^2 (initial_sigma_theta), compass 0.2 with variance 0.05^2:
  // gain 1/2, posterior theta 0.15, variance 0.05^2 / 2 = 0.00125; the other components keep
  // their values (no correlation yet).
  Fixture f({{3.0, 0.0}});
  PoseTwistEkf::State s;
  f.ekf.initialize(s, {{1.0, 2.0}, 0.1}, 0);
  f.ekf.update_compass(s, 0.2);
  EXPECT_NEAR(s.x(2), 0.15, 1e-12);
  EXPECT_NEAR(s.P(2, 2), 0.00125, 1e-12);
  EXPECT_NEAR(s.x(0), 1.0, 1e-15);
  EXPECT_NEAR(s.P(0, 0), 0.0025, 1e-15);
  // Across the wrap: prior 3.1, compass -3.1 is 0.0832 rad away, not 6.2.
  f.ekf.initialize(s, {{0.0, 0.0}, 3.1}, 0);
  f.ekf.update_compass(s, -3.1);
  EXPECT_NEAR(wrap_angle(s.x(2) - (3.1 + 0.5 * (2.0 * kPi - 6.2))), 0.0, 1e-12);
}

TEST(PoseTwistEkf, LandmarkShrinksThePositionVarianceAlongTheLineOfSight) {
  // A landmark 2 m ahead on x, seen where expected. Along the line of sight (x) the sighting
  // measures the position alone: P_xx falls to 1 / (1 / 0.05^2 + 1 / var_along(2)) = 0.001856.
  // Across it (y) the heading's uncertainty (0.05 rad at 2 m: variance 0.01) explains most of the
  // sighting, so P_yy falls only by 0.0025^2 / (0.0025 + 0.01 + var_across(2)) to 0.002063 and the
  // heading variance by 0.005^2 / 0.0143 to 0.00075.
  Fixture f({{3.0, 0.0}});
  PoseTwistEkf::State s;
  f.ekf.initialize(s, {{1.0, 0.0}, 0.0}, 0);
  const double pxx = s.P(0, 0), pyy = s.P(1, 1);
  ASSERT_TRUE(f.ekf.update_landmark(s, {2.0, 0.0}));
  const double va = f.sm.variance_along(2.0), vc = f.sm.variance_across(2.0);
  EXPECT_NEAR(s.P(0, 0), 1.0 / (1.0 / pxx + 1.0 / va), 1e-12);
  EXPECT_NEAR(s.P(0, 0), 0.001856, 1e-6);
  EXPECT_NEAR(s.P(1, 1), pyy - pyy * pyy / (pyy + 4.0 * 0.0025 + vc), 1e-12);
  EXPECT_NEAR(s.P(2, 2), 0.0025 - 0.005 * 0.005 / (pyy + 4.0 * 0.0025 + vc), 1e-12);
  EXPECT_LT(s.P(1, 1), pyy);                    // both shrink
  EXPECT_GT(pxx - s.P(0, 0), pyy - s.P(1, 1));  // along more than across
  EXPECT_NEAR(s.x(0), 1.0, 1e-12);              // seen where expected: the mean stays
  EXPECT_NEAR(s.x(1), 0.0, 1e-12);
}

TEST(PoseTwistEkf, GateRefusesASightingFarFromEveryLandmark) {
  // Sightings 1 m off every landmark of a sparse map (landmarks 4 m apart) change nothing, with
  // the default weights.
  Fixture f({{3.0, 0.0}, {-1.0, 0.0}, {1.0, 4.0}}, PoseTwistEkfParams{});
  PoseTwistEkf::State s;
  f.ekf.initialize(s, {{1.0, 0.0}, 0.0}, 0);
  const PoseTwistEkf::State before = s;
  EXPECT_FALSE(f.ekf.update_landmark(s, {2.0, 1.0}));   // landmark (3, 0) is at (2, 0)
  EXPECT_FALSE(f.ekf.update_landmark(s, {-3.0, 0.0}));  // landmark (-1, 0) is at (-2, 0)
  EXPECT_EQ(s.x, before.x);
  EXPECT_EQ(s.P, before.P);
  // The right one is taken.
  EXPECT_TRUE(f.ekf.update_landmark(s, {2.02, 0.01}));
}

TEST(PoseTwistEkf, PredictJacobianMatchesNumericalDifferences) {
  Fixture f({{3.0, 0.0}});
  PoseTwistEkf::State s;
  f.ekf.initialize(s, {{0.3, -0.2}, 0.7}, 0);
  s.x(3) = 1.2, s.x(4) = -0.4, s.x(5) = 2.1;
  // With P = e_i e_i' (and no process noise) predict gives F e_i e_i' F' = f_i f_i', f_i column i
  // of F; F's diagonal is 1, so column i of that P is f_i.
  PoseTwistEkfParams quiet;
  quiet.linear_acceleration_sigma = quiet.angular_acceleration_sigma = 0.0;
  const PoseTwistEkf ekf(PoseTwistPfParams{}, f.sm, f.lm, {}, quiet);
  const double dt = 0.03, h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    PoseTwistEkf::State a = s, b = s, c = s;
    c.P.setZero();
    c.P(i, i) = 1.0;
    ekf.predict(c, dt);
    a.x(i) += h, b.x(i) -= h;
    ekf.predict(a, dt);
    ekf.predict(b, dt);
    PoseTwistEkf::Vec6 col = (a.x - b.x) / (2 * h);
    col(2) = wrap_angle(a.x(2) - b.x(2)) / (2 * h);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(c.P(k, i), col(k), 1e-6) << "column " << i << " row " << k;
  }
}

RunErrors run_ekf(std::uint64_t seed, double seconds) {
  return synthetic::run_localization<PoseTwistEkf>(seed, seconds, PoseTwistPfParams{}, "pose_twist_ekf");
}

TEST(PoseTwistEkf, AtLeastAsAccurateAsTheParticleFilter) {
  // Synthetic world, 3 seeds x 30 s, pooled after the first 50 periods. Measured: median pose
  // error 0.0162 m against the particle filter's 0.0235 m, median twist error 0.169 m/s against
  // 0.229 m/s.
  std::vector<double> ekf_all, pf_all, ekf_twist, pf_twist;
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors e = run_ekf(seed, 30.0);
    const RunErrors p = synthetic::run_localization<PoseTwistPf>(seed, 30.0, PoseTwistPfParams{}, "pose_twist_pf");
    EXPECT_LT(e.max_error, 0.5) << "seed " << seed;
    ekf_all.insert(ekf_all.end(), e.pose_error.begin() + 50, e.pose_error.end());
    pf_all.insert(pf_all.end(), p.pose_error.begin() + 50, p.pose_error.end());
    ekf_twist.insert(ekf_twist.end(), e.twist_error.begin() + 50, e.twist_error.end());
    pf_twist.insert(pf_twist.end(), p.twist_error.begin() + 50, p.twist_error.end());
  }
  std::printf("median pose error: ekf %.4f pf %.4f; median twist error: ekf %.4f pf %.4f\n", synthetic::median(ekf_all),
              synthetic::median(pf_all), synthetic::median(ekf_twist), synthetic::median(pf_twist));
  EXPECT_LE(synthetic::median(ekf_all), synthetic::median(pf_all));
  EXPECT_LE(synthetic::median(ekf_twist), 1.1 * synthetic::median(pf_twist));
}

// The position NEES (2 degrees of freedom: 2 for a consistent filter), time-averaged per run after
// the first 50 periods, over 20 independent runs. The EKF is not consistent, and this says how:
// its vision weight (PoseTwistEkfParams::vision_weight, chosen for accuracy on synthetic worlds)
// makes it cautious, its covariance about twice what its errors are. The interval of the mean over
// runs is held to that, so a change in either direction (a consistent or an overconfident filter)
// fails here and has to be stated.
TEST(PoseTwistEkf, PositionCovarianceIsAboutTwiceCautious) {
  std::vector<double> per_run;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    EkfLocalization loc(seed, PoseTwistPfParams{}, "pose_twist_ekf");
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 1000; ++k) {
      loc.step();
      if (k < 50) continue;
      const Eigen::Vector2d e(loc.s.x(0) - loc.w.pose(0).p.x, loc.s.x(1) - loc.w.pose(0).p.y);
      sum += e.dot(loc.s.P.block<2, 2>(0, 0).inverse() * e);
      ++n;
    }
    per_run.push_back(sum / n);
  }
  double mean = 0.0, ss = 0.0;
  for (double x : per_run) mean += x;
  mean /= static_cast<double>(per_run.size());
  for (double x : per_run) ss += (x - mean) * (x - mean);
  // t(19) 97.5 % quantile 2.093: the 95 % interval of the mean over the 20 independent runs.
  const double half = 2.093 * std::sqrt(ss / 19.0 / 20.0);
  std::printf("position NEES over 20 runs: mean %.3f, 95 %% interval [%.3f, %.3f]\n", mean, mean - half, mean + half);
  RecordProperty("nees_mean", std::to_string(mean));
  EXPECT_LT(mean + half, 1.5) << "no longer cautious: say so in PoseTwistEkfParams and docs/results.md";
  EXPECT_GT(mean - half, 0.6) << "more cautious than before";
}

TEST(PoseTwistEkf, UpdateAllocatesNothing) {
  EkfLocalization loc(6, PoseTwistPfParams{}, "pose_twist_ekf");
  std::vector<SensorFrame> frames;
  for (int k = 0; k < 200; ++k) {
    loc.w.step();
    frames.push_back(loc.w.sense(0));
  }
  const long before = g_allocations.load();
  for (const SensorFrame& f : frames) loc.pf.update(loc.s, f, loc.rng);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(loc.s.accepted, 0);
}

TEST(PoseTwistEkf, IsRegistered) {
  const auto* e = find_component(localizers(), "pose_twist_ekf");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->memory(EstimatorParams{}, 3), 0.0);
}

}  // namespace
}  // namespace wmsim
