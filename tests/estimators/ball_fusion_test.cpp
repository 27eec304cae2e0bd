// The covariance-intersection ball tracker (ci_kf), through the registry as the world model makes it.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>

#include "estimators/builtin_components.hpp"

namespace wmsim {
namespace {

struct Fixture {
  EstimatorParams params;
  WorldModelSetup setup;
  SensorModel sensor_model{params.sensor_model};
  LandmarkModel landmarks{sensor_model, {}, setup.field_half_extent_walls};
  Rng rng{1, "ci"};
  std::unique_ptr<BallTracker> make() {
    const ComponentContext c = ComponentContext::of(params, setup, sensor_model, landmarks, true);
    return find_component(ball_trackers(), "ci_kf")->make(c, rng);
  }
};

Eigen::Matrix4d covariance_of(const BallTracker& t) {
  std::array<double, 16> P{};
  EXPECT_TRUE(t.full_covariance(P));
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(P.data());
}

TeammateMessage belief_message(const BallTracker& t, RobotId sender) {
  TeammateMessage m;
  m.sender = sender;
  const ObjectEstimate e = t.estimate(true);
  m.stamp = e.data_t;
  m.ball_belief.valid = true;
  m.ball_belief.t = e.data_t;
  m.ball_belief.x = {e.pose.p.x, e.velocity_in_field.x, e.pose.p.y, e.velocity_in_field.y};
  EXPECT_TRUE(t.full_covariance(m.ball_belief.P));
  return m;
}

TEST(BallFusion, ItsOwnEstimateBroadcastBackChangesNothing) {
  // Counted twice by a Kalman update, the same estimate would halve the covariance; covariance
  // intersection of an estimate with itself is that estimate.
  Fixture f;
  auto a = f.make();
  EXPECT_TRUE(a->fuses_beliefs());
  a->take(0, {{0.0, 0.0}, 0.0}, true, {2.0, 0.5});
  a->take(30 * kNsPerMs, {{0.0, 0.0}, 0.0}, true, {2.02, 0.5});
  const Eigen::Matrix4d before = covariance_of(*a);
  const ObjectEstimate e0 = a->estimate(false);
  a->message(belief_message(*a, 1));
  const Eigen::Matrix4d after = covariance_of(*a);
  EXPECT_LT((after - before).norm(), 1e-9 * before.norm());
  EXPECT_NEAR(a->estimate(false).pose.p.x, e0.pose.p.x, 1e-12);
}

TEST(BallFusion, ABetterTeammateEstimateIsTakenUpAndNeverWorsensTheTrace) {
  Fixture f;
  auto far = f.make(), near = f.make();
  // One robot sees the ball from 3.5 m, the other from 0.5 m: the near one's estimate is sharper.
  for (int k = 0; k < 10; ++k) {
    far->take(k * 30 * kNsPerMs, {{-2.0, 0.0}, 0.0}, true, {3.5, 0.0});
    near->take(k * 30 * kNsPerMs, {{1.0, 0.0}, 0.0}, true, {0.5, 0.0});
  }
  const double trace_far = covariance_of(*far).trace(), trace_near = covariance_of(*near).trace();
  ASSERT_LT(trace_near, trace_far);
  far->message(belief_message(*near, 1));
  const double fused = covariance_of(*far).trace();
  EXPECT_LE(fused, trace_near * (1.0 + 1e-9));
  EXPECT_LE(fused, trace_far);
  // An invalid belief is ignored.
  TeammateMessage empty;
  empty.sender = 2;
  far->message(empty);
  EXPECT_DOUBLE_EQ(covariance_of(*far).trace(), fused);
}

TEST(BallFusion, OwnLooksThatDidNotSeeTheBallCarryNothing) {
  Fixture f;
  auto a = f.make();
  a->take(0, {{0.0, 0.0}, 0.0}, false, {});
  EXPECT_FALSE(a->estimate(true).valid);
}

// Covariance intersection is consistent whatever the correlation of the estimates it fuses: two
// estimates of one truth whose errors are 90 % correlated, fused by ci_kf (the first adopted, the
// second intersected). A Kalman update would treat them as independent and halve the covariance;
// CI's fused NEES stays at or below its 2 degrees of freedom on average.
TEST(BallFusion, CorrelatedEstimatesFuseConsistently) {
  Fixture f;
  Rng rng(5, "ci_consistency");
  const int trials = 2000;
  const double rho = 0.9;
  // Each estimate's position error: sd 0.1 m along x, 0.05 m along y; velocity errors 0.3 m/s.
  const std::array<double, 4> sd = {0.1, 0.3, 0.05, 0.3};
  double nees_sum = 0.0, naive_sum = 0.0;
  for (int k = 0; k < trials; ++k) {
    auto t = f.make();
    std::array<double, 4> ea{}, eb{};
    for (int i = 0; i < 4; ++i) {
      const double common = rng.normal(), own_a = rng.normal(), own_b = rng.normal();
      ea[static_cast<std::size_t>(i)] =
          sd[static_cast<std::size_t>(i)] * (std::sqrt(rho) * common + std::sqrt(1.0 - rho) * own_a);
      eb[static_cast<std::size_t>(i)] =
          sd[static_cast<std::size_t>(i)] * (std::sqrt(rho) * common + std::sqrt(1.0 - rho) * own_b);
    }
    // Truth at the origin, at rest: the beliefs are the errors themselves.
    for (const auto& e : {ea, eb}) {
      TeammateMessage m;
      m.sender = 1;
      m.ball_belief.valid = true;
      m.ball_belief.t = 0;
      m.ball_belief.x = e;
      for (int i = 0; i < 4; ++i)
        m.ball_belief.P[static_cast<std::size_t>(5 * i)] =
            sd[static_cast<std::size_t>(i)] * sd[static_cast<std::size_t>(i)];
      t->message(m);
    }
    const ObjectEstimate e = t->estimate(true);
    const Eigen::Matrix4d P = covariance_of(*t);
    const Eigen::Vector2d err(e.pose.p.x, e.pose.p.y);
    Eigen::Matrix2d Pp;
    Pp << P(0, 0), P(0, 2), P(2, 0), P(2, 2);
    nees_sum += err.dot(Pp.inverse() * err);
    // What a Kalman update would claim: half the covariance, around the average.
    const Eigen::Vector2d avg(0.5 * (ea[0] + eb[0]), 0.5 * (ea[2] + eb[2]));
    naive_sum += avg.dot((0.5 * Eigen::Vector2d(sd[0] * sd[0], sd[2] * sd[2])).cwiseInverse().cwiseProduct(avg));
  }
  const double nees = nees_sum / trials, naive = naive_sum / trials;
  // The mean of 2000 chi-square(2) draws has sd 2 / sqrt(1000) = 0.063: 4 sd above 2 at most.
  EXPECT_LT(nees, 2.0 + 4.0 * 0.063) << "CI overconfident";
  // The naive fusion is far above: (1 + rho) x 2 = 3.8 on average.
  EXPECT_GT(naive, 3.4);
}

}  // namespace
}  // namespace wmsim
