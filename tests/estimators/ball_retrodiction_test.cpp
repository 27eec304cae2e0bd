#include "estimators/ball_retrodiction.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <vector>

#include "base/rng.hpp"
#include "estimators/components.hpp"
#include "tests/estimators/ball_kf_truth.hpp"
#include "tests/support/counters.hpp"

namespace wmsim {

using test_support::counters_of;
namespace {

BallKfParams params(double q) {
  BallKfParams p;
  p.process_noise = q;
  p.measurement_sigma = 0.1;
  p.initial_velocity_sigma = 1.0;
  return p;
}

struct Stamped {
  TimeNs t;
  BallKf::VisionMeasurement m;
};

// Measurements of a ball moving along a curve, each with its own anisotropic R.
std::vector<Stamped> stream(int n, Rng& rng) {
  std::vector<Stamped> out;
  for (int k = 0; k < n; ++k) {
    const double t = 0.03 * k + 0.004 * rng.uniform();
    Eigen::Matrix2d R;
    const double a = 0.004 + 0.01 * rng.uniform(), c = 0.001 + 0.003 * rng.uniform(), phi = 3.0 * rng.uniform();
    Eigen::Matrix2d rot;
    rot << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    R = rot * Eigen::Vector2d(a, c).asDiagonal() * rot.transpose();
    out.push_back(
        {seconds_to_ns(t), {{1.0 + 0.8 * t + 0.05 * rng.normal(), -0.5 + 0.3 * t * t + 0.05 * rng.normal()}, R}});
  }
  return out;
}

// The filter that sees every measurement in order.
BallKf::State in_order(const BallKfParams& p, const std::vector<Stamped>& ms) {
  BallKf kf(p);
  BallKf::State s;
  for (const auto& m : ms) kf.apply_vision(s, m.m, m.t);
  return s;
}

void expect_equal(const BallKf::State& a, const BallKf::State& b, double tol) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), tol) << a.x.transpose() << "\n" << b.x.transpose();
  EXPECT_LE((a.P - b.P).cwiseAbs().maxCoeff(), tol) << a.P << "\n\n" << b.P;
}

// z1 at t1, z3 at t3, then z2 at t2 in (t1, t3): A1 is exact for a one-step lag of a linear-
// Gaussian model, with or without process noise, so the estimate equals that of the filter that
// saw z1, z2, z3 in order.
TEST(BallKfRetrodiction, OneStepLagEqualsInOrderProcessing) {
  for (const double q : {0.0, 0.16, 5.0}) {
    SCOPED_TRACE(q);
    const BallKfParams p = params(q);
    Rng rng(3, "retro");
    const auto ms = stream(3, rng);
    BallRetrodiction f(p, 1.0);
    BallRetrodiction::State s;
    EXPECT_EQ(f.take(s, ms[0].m, ms[0].t), BallRetrodiction::Outcome::in_sequence);
    EXPECT_EQ(f.take(s, ms[2].m, ms[2].t), BallRetrodiction::Outcome::in_sequence);
    EXPECT_EQ(f.take(s, ms[1].m, ms[1].t), BallRetrodiction::Outcome::retrodicted);
    expect_equal(s.kf, in_order(p, ms), 1e-9);
  }
}

// The same after a longer track: 10 in order, then the 12th, then the late 11th.
TEST(BallKfRetrodiction, OneStepLagAfterALongTrackEqualsInOrderProcessing) {
  for (const double q : {0.0, 0.16, 5.0}) {
    SCOPED_TRACE(q);
    const BallKfParams p = params(q);
    Rng rng(4, "retro");
    const auto ms = stream(12, rng);
    BallRetrodiction f(p, 1.0);
    BallRetrodiction::State s;
    for (int k = 0; k < 10; ++k) f.take(s, ms[k].m, ms[k].t);
    f.take(s, ms[11].m, ms[11].t);
    EXPECT_EQ(f.take(s, ms[10].m, ms[10].t), BallRetrodiction::Outcome::retrodicted);
    expect_equal(s.kf, in_order(p, ms), 1e-9);
    // And the next in-sequence update continues from there as the in-order filter does.
    auto more = stream(13, rng);
    more[12].t = ms[11].t + 30 * kNsPerMs;
    f.take(s, more[12].m, more[12].t);
    std::vector<Stamped> all(ms.begin(), ms.end());
    all.push_back(more[12]);
    expect_equal(s.kf, in_order(p, all), 1e-9);
  }
}

// A measurement earlier than the first one restarts the filter there: exact.
TEST(BallKfRetrodiction, LateBeforeTheFirstSightingRestartsExactly) {
  const BallKfParams p = params(0.16);
  Rng rng(5, "retro");
  const auto ms = stream(2, rng);
  BallRetrodiction f(p, 1.0);
  BallRetrodiction::State s;
  f.take(s, ms[1].m, ms[1].t);
  EXPECT_EQ(f.take(s, ms[0].m, ms[0].t), BallRetrodiction::Outcome::retrodicted);
  expect_equal(s.kf, in_order(p, ms), 1e-12);
}

// An equal stamp is an in-sequence update at zero dt.
TEST(BallKfRetrodiction, EqualStampIsAnUpdateAtZeroDt) {
  const BallKfParams p = params(0.16);
  Rng rng(6, "retro");
  auto ms = stream(3, rng);
  ms[2].t = ms[1].t;
  BallRetrodiction f(p, 1.0);
  BallRetrodiction::State s;
  for (const auto& m : ms) EXPECT_EQ(f.take(s, m.m, m.t), BallRetrodiction::Outcome::in_sequence);
  expect_equal(s.kf, in_order(p, ms), 1e-12);
}

// One more than max_lag behind the newest is dropped and leaves the estimate as it was.
TEST(BallKfRetrodiction, TooOldIsDropped) {
  const BallKfParams p = params(0.16);
  Rng rng(7, "retro");
  const auto ms = stream(3, rng);
  BallRetrodiction f(p, 0.02);
  BallRetrodiction::State s;
  f.take(s, ms[0].m, ms[0].t);
  f.take(s, ms[1].m, ms[1].t);
  const BallKf::State before = s.kf;
  EXPECT_EQ(f.take(s, ms[2].m, ms[1].t - seconds_to_ns(0.021)), BallRetrodiction::Outcome::dropped);
  expect_equal(s.kf, before, 0.0);
}

// A multi-step lag (older than t_{k-1}) goes through the same formulas, an approximation: close
// to the in-order answer here (two periods late), not equal to it.
TEST(BallKfRetrodiction, MultiStepLagIsAnApproximation) {
  const BallKfParams p = params(0.16);
  Rng rng(8, "retro");
  const auto ms = stream(8, rng);
  BallRetrodiction f(p, 1.0);
  BallRetrodiction::State s;
  for (int k = 0; k < 8; ++k)
    if (k != 5) f.take(s, ms[k].m, ms[k].t);
  EXPECT_EQ(f.take(s, ms[5].m, ms[5].t), BallRetrodiction::Outcome::retrodicted);
  const BallKf::State exact = in_order(p, ms);
  EXPECT_LT((s.kf.x - exact.x).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((s.kf.P - exact.P).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((s.kf.x - exact.x).cwiseAbs().maxCoeff() + (s.kf.P - exact.P).cwiseAbs().maxCoeff(), 1e-9);
}

// However late (up to max_lag), the covariance stays positive definite: a measurement whose
// retrodiction is not is rejected and leaves the state unchanged.
TEST(BallKfRetrodiction, LongLagsKeepTheCovariancePositiveDefinite) {
  const BallKfParams p = params(0.16);
  int rejected = 0, retrodicted = 0;
  for (int lag = 2; lag <= 30; ++lag) {
    Rng rng(9, "retro");
    const auto ms = stream(40, rng);
    BallRetrodiction f(p, 1.0);
    BallRetrodiction::State s;
    for (int k = 0; k < 40; ++k)
      if (k != 39 - lag) f.take(s, ms[k].m, ms[k].t);
    const BallKf::State before = s.kf;
    const auto outcome = f.take(s, ms[39 - lag].m, ms[39 - lag].t);
    EXPECT_EQ(Eigen::LLT<BallKf::Matrix4>(s.kf.P).info(), Eigen::Success) << lag;
    if (outcome == BallRetrodiction::Outcome::rejected) {
      ++rejected;
      expect_equal(s.kf, before, 0.0);
    } else {
      EXPECT_EQ(outcome, BallRetrodiction::Outcome::retrodicted);
      ++retrodicted;
    }
  }
  EXPECT_GT(retrodicted, 0);
  EXPECT_GT(rejected, 0);  // the long lags here are rejected
}

// Consistency on the exact model with late data: every other pair of measurements arrives
// swapped (the earlier one a period late, exactly the one-step case). The position NEES (2 dof)
// at the end of each of 400 independent runs lies, on average, in the 95 % band of
// chi-square(800) / 400.
TEST(BallKfRetrodiction, IsConsistentWithOneStepLateData) {
  const BallKfParams p = params(0.16);
  const SensorModel sm(SensorModelParams{});
  Rng rng(22, "retro-nees");
  BallRetrodiction f(p, 1.0);
  const double dt = 0.03;
  const int runs = 400, steps = 80;
  double nees_sum = 0.0;
  std::uint64_t late = 0;
  for (int run = 0; run < runs; ++run) {
    test::BallTruth truth{1.5 + rng.normal(), p.initial_velocity_sigma * rng.normal(), 0.5 + rng.normal(),
                          p.initial_velocity_sigma * rng.normal()};
    std::vector<Stamped> ms;
    Pose2 observer{{0.0, 0.0}, 0.0};
    for (int k = 0; k < steps; ++k) {
      if (k > 0) truth.step(p.process_noise, dt, rng);
      observer.theta = wrap_angle(observer.theta + 0.1);
      const Eigen::Matrix2d R = test::vision_r(sm, to_frame(observer, truth.position()), observer.theta, 0.003);
      ms.push_back({seconds_to_ns(k * dt), {test::draw(truth.position(), R, rng), R}});
    }
    // The first one in order (it starts the filter); after that pairs (1, 2), (3, 4), ... swapped
    // with probability one half, the last in order.
    BallRetrodiction::State s;
    f.take(s, ms[0].m, ms[0].t);
    for (int k = 1; k + 1 < steps; k += 2) {
      const bool swap = rng.uniform() < 0.5;
      const Stamped& a = swap ? ms[k + 1] : ms[k];
      const Stamped& b = swap ? ms[k] : ms[k + 1];
      f.take(s, a.m, a.t);
      if (f.take(s, b.m, b.t) == BallRetrodiction::Outcome::retrodicted) ++late;
    }
    f.take(s, ms[steps - 1].m, ms[steps - 1].t);
    const Eigen::Vector2d e(s.kf.x(0) - truth.x, s.kf.x(2) - truth.y);
    Eigen::Matrix2d Pp;
    Pp << s.kf.P(0, 0), s.kf.P(0, 2), s.kf.P(2, 0), s.kf.P(2, 2);
    nees_sum += e.dot(Pp.inverse() * e);
  }
  EXPECT_GT(late, 0u);
  const auto band = test::chi_square_mean_band(runs, 2);
  const double mean = nees_sum / runs;
  RecordProperty("mean_nees", std::to_string(mean));
  EXPECT_GT(mean, band.lo);
  EXPECT_LT(mean, band.hi);
}

TEST(BallKfRetrodiction, TrackerIsRegisteredAndCountsLateData) {
  EstimatorParams p;
  p.history.max_age = 0.1;
  test::RegisteredBallTracker made("oosm_kf_retrodiction", p);
  ASSERT_NE(made.entry, nullptr);
  EXPECT_FALSE(made.entry->description.empty());
  BallTracker* tracker = made.tracker.get();
  const Pose2 observer{{0.0, 0.0}, 0.0};
  tracker->take(30 * kNsPerMs, observer, true, {2.0, 0.0});
  tracker->take(90 * kNsPerMs, observer, true, {2.06, 0.0});
  tracker->take(60 * kNsPerMs, observer, true, {2.03, 0.0});  // late, applied
  tracker->take(300 * kNsPerMs, observer, true, {2.3, 0.0});
  tracker->take(150 * kNsPerMs, observer, true, {2.15, 0.0});  // 150 ms behind: dropped
  tracker->take(330 * kNsPerMs, observer, false, {});
  const ObjectEstimate e = tracker->estimate(true);
  EXPECT_TRUE(e.valid);
  EXPECT_TRUE(e.has_covariance);
  EXPECT_EQ(e.data_t, 300 * kNsPerMs);
  EXPECT_GT(e.covariance.xx, e.covariance.yy);
  EXPECT_NEAR(e.velocity_in_field.x, 1.0, 0.3);
  Counters c;
  tracker->add_counters(c);
  EXPECT_EQ(count_of(c, "ball_used"), 4u);
  EXPECT_EQ(count_of(c, "ball_late_inserted"), 1u);
  EXPECT_EQ(count_of(c, "ball_late_dropped"), 1u);
}

}  // namespace
}  // namespace wmsim
