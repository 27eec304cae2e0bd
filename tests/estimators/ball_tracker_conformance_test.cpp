// What every registered ball tracker must do, whatever its filter (as GTSAM checks every factor
// with one macro): run over every entry of ball_trackers(), so a new tracker is checked by adding
// it to the registry. One scene: a ball rolling at constant velocity seen every period by the
// robot itself and, two periods late, by a teammate.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "wmsim/types.hpp"
#include "estimators/invariants.hpp"
#include "tests/allocation_counter.hpp"
#include "tests/estimators/ball_kf_truth.hpp"
#include "tests/support/counters.hpp"

namespace wmsim {

using test_support::counters_of;
namespace {

class BallTrackerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  static constexpr TimeNs kPeriod = 30 * kNsPerMs;
  // The ball at t: from (-1, -0.5) at (0.5, 0.25) m/s.
  static Vec2 ball_at(TimeNs t) { return {-1.0 + 0.5 * to_seconds(t), -0.5 + 0.25 * to_seconds(t)}; }

  // Period k: the own look at k, and every third period a teammate's look two periods old.
  static void feed(BallTracker& tracker, int k) {
    const TimeNs t = k * kPeriod;
    const Pose2 self{{-2.0, 0.0}, 0.0};
    const Pose2 mate{{1.5, 1.0}, kPi / 2};
    tracker.take(t, self, true, to_frame(self, ball_at(t)));
    if (k % 3 == 0 && k >= 2) {
      const TimeNs late = t - 2 * kPeriod;
      tracker.take(late, mate, true, to_frame(mate, ball_at(late)));
    }
  }
};

TEST_P(BallTrackerConformance, EstimatesAreFiniteNearTheBallWithACovarianceWhenItKeepsOne) {
  test::RegisteredBallTracker r(GetParam(), EstimatorParams{});
  ASSERT_NE(r.tracker, nullptr);
  for (int k = 1; k <= 200; ++k) feed(*r.tracker, k);
  const ObjectEstimate e = r.tracker->estimate(true);
  ASSERT_TRUE(e.valid);
  EXPECT_TRUE(std::isfinite(e.pose.p.x) && std::isfinite(e.pose.p.y));
  EXPECT_TRUE(std::isfinite(e.velocity_in_field.x) && std::isfinite(e.velocity_in_field.y));
  // Noise-free looks of a slow ball: every tracker is within 0.2 m of where it was at the data time.
  EXPECT_LT(norm(e.pose.p - ball_at(e.data_t)), 0.2) << GetParam();
  std::array<double, 16> p{};
  if (r.tracker->full_covariance(p)) {
    const Eigen::Matrix4d P = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(p.data());
    EXPECT_TRUE(is_covariance(P)) << GetParam() << "\n" << P;
  }
  if (e.has_covariance) {
    Eigen::Matrix2d c;
    c << e.covariance.xx, e.covariance.xy, e.covariance.xy, e.covariance.yy;
    EXPECT_TRUE(is_covariance(c)) << GetParam();
  }
}

TEST_P(BallTrackerConformance, LateLooksAreCountedEitherTakenOrSetAside) {
  test::RegisteredBallTracker r(GetParam(), EstimatorParams{});
  ASSERT_NE(r.tracker, nullptr);
  for (int k = 1; k <= 60; ++k) feed(*r.tracker, k);
  Counters c;
  r.tracker->add_counters(c);
  // 20 late looks (k = 3, 6, ..., 60): each inserted, dropped or ignored as stale, and counted so.
  const std::uint64_t accounted =
      count_of(c, "ball_late_inserted") + count_of(c, "ball_late_dropped") + count_of(c, "ball_stale_ignored");
  EXPECT_GE(accounted, 20u) << GetParam();
}

// A tracker with out-of-sequence handling (named oosm_*) takes a look older than its newest
// (inserted, counted once) and keeps the newest data time; one of the vision noise's trackers
// reports the larger variance along the line of sight (x here) than across it. The sightings move
// 3 cm per look, so the particle filters assume a sharp observer here (0.001 m^2 instead of the
// default 0.01): with a 10 cm spread the velocity's sign after three looks is the particles' draw.
TEST_P(BallTrackerConformance, AnOutOfSequenceTrackerInsertsALateLookOnce) {
  const std::string& name = GetParam();
  if (name.rfind("oosm_", 0) != 0) GTEST_SKIP() << name << " does not handle late data";
  EstimatorParams params;
  params.ball_pf.observer_variance = 0.001;
  test::RegisteredBallTracker r(name, params);
  ASSERT_NE(r.tracker, nullptr);
  EXPECT_FALSE(r.entry->description.empty());
  const Pose2 observer{{0.0, 0.0}, 0.0};
  r.tracker->take(30 * kNsPerMs, observer, true, {2.0, 0.0});
  r.tracker->take(90 * kNsPerMs, observer, true, {2.06, 0.0});
  r.tracker->take(60 * kNsPerMs, observer, true, {2.03, 0.0});  // late
  const ObjectEstimate e = r.tracker->estimate(true);
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(e.data_t, 90 * kNsPerMs) << name;
  EXPECT_GT(e.velocity_in_field.x, 0.0) << name;
  const Counters c = counters_of(*r.tracker);
  EXPECT_EQ(count_of(c, "ball_used"), 3u) << name;
  EXPECT_EQ(count_of(c, "ball_late_inserted"), 1u) << name;
  EXPECT_EQ(count_of(c, "ball_late_dropped"), 0u) << name;
  for (const char* vision : {"oosm_kf_vision", "oosm_kf_retrodiction", "oosm_imm"}) {
    if (name == vision) {
      ASSERT_TRUE(e.has_covariance);
      EXPECT_GT(e.covariance.xx, e.covariance.yy) << name;
    }
  }
}

TEST_P(BallTrackerConformance, AllocatesNothingOnceWarmedUp) {
  test::RegisteredBallTracker r(GetParam(), EstimatorParams{});
  ASSERT_NE(r.tracker, nullptr);
  for (int k = 1; k <= 200; ++k) feed(*r.tracker, k);
  const long before = g_allocations.load();
  for (int k = 201; k <= 300; ++k) {
    feed(*r.tracker, k);
    (void)r.tracker->estimate(true);
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredTracker, BallTrackerConformance,
                         ::testing::ValuesIn(component_names(ball_trackers())),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace wmsim
