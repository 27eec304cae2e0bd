// What every registered teammate tracker must do, whatever its filter: run over every entry of
// teammate_trackers(), so a new one is checked by adding it to the registry. One scene: robot 0 of
// the synthetic world (three robots) hears robots 1 and 2 one period late, every fourth message
// overtaken by a newer one, and sees them in its own frames.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estimators/builtin_components.hpp"
#include "estimators/invariants.hpp"
#include "tests/allocation_counter.hpp"
#include "tests/estimators/synthetic_world.hpp"
#include "tests/support/counters.hpp"

namespace wmsim {

using test_support::counters_of;
namespace {

// The scene, recorded first: robot 0's frames, every robot's true pose and twist each period.
struct Scene {
  struct Period {
    SensorFrame frame;
    std::vector<Pose2> poses;
    std::vector<Twist2> twists;
  };
  synthetic::World world{{}, 5};
  std::vector<Period> periods;

  explicit Scene(int n) {
    for (int k = 0; k < n; ++k) {
      world.step();
      Period p{world.sense(0), {}, {}};
      for (int i = 0; i < world.n_robots(); ++i) {
        p.poses.push_back(world.pose(i));
        p.twists.push_back(world.twist(i));
      }
      periods.push_back(std::move(p));
    }
  }
  // Robot i's message of period k: its true pose and twist, stamped with the frame's time.
  TeammateMessage message(int i, int k) const {
    const Period& p = periods[static_cast<std::size_t>(k)];
    TeammateMessage m;
    m.sender = i;
    m.stamp = p.frame.t;
    m.pose = p.poses[static_cast<std::size_t>(i)];
    m.twist = p.twists[static_cast<std::size_t>(i)];
    return m;
  }
};

struct Registered {
  EstimatorParams params;
  WorldModelSetup setup;
  SensorModel sensor_model{params.sensor_model};
  LandmarkModel landmarks;
  Rng rng{5, "conformance"};
  std::unique_ptr<TeammateTracker> tracker;
  int late = 0;  ///< messages fed after a newer one from the same sender

  Registered(const std::string& name, const Scene& scene)
      : landmarks(sensor_model, scene.world.params().landmarks, scene.world.params().wall_half) {
    setup.n_robots = scene.world.n_robots();
    setup.initial_pose = scene.periods.front().poses.front();
    setup.landmarks = scene.world.params().landmarks;
    const auto* entry = find_component(teammate_trackers(), name);
    if (entry) tracker = entry->make(ComponentContext::of(params, setup, sensor_model, landmarks), rng);
  }
  // Period k: the messages of period k - 1 (each fourth period those of k - 1 after those of k,
  // so one arrives late), then the own frame.
  void step(const Scene& scene, int k) {
    for (int i = 1; i < scene.world.n_robots(); ++i) {
      if (k >= 2 && k % 4 == 0) {
        tracker->message(scene.message(i, k));
        tracker->message(scene.message(i, k - 1));
        ++late;
      } else if (k >= 1 && k % 4 != 1) {
        tracker->message(scene.message(i, k - 1));
      }
    }
    const Scene::Period& p = scene.periods[static_cast<std::size_t>(k)];
    tracker->sightings(p.frame, p.poses.front());
  }
};

class TeammateTrackerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(TeammateTrackerConformance, EstimatesAreFiniteNearEachTeammateWithACovariance) {
  const Scene scene(300);
  Registered r(GetParam(), scene);
  ASSERT_NE(r.tracker, nullptr);
  std::map<TimeNs, std::size_t> period_at;
  for (std::size_t k = 0; k < scene.periods.size(); ++k) period_at[scene.periods[k].frame.t] = k;
  for (int k = 0; k < 300; ++k) r.step(scene, k);
  for (RobotId j = 1; j < scene.world.n_robots(); ++j) {
    Pose2 pose;
    Twist2 twist;
    TimeNs t = 0;
    Covariance c;
    ASSERT_TRUE(r.tracker->estimate(j, pose, twist, t, &c)) << GetParam() << " teammate " << j;
    EXPECT_TRUE(std::isfinite(pose.p.x) && std::isfinite(pose.p.y) && std::isfinite(pose.theta));
    EXPECT_TRUE(std::isfinite(twist.v.x) && std::isfinite(twist.v.y) && std::isfinite(twist.omega));
    ASSERT_EQ(period_at.count(t), 1u) << GetParam() << ": the estimate's time is no period's";
    const Pose2& truth = scene.periods[period_at[t]].poses[static_cast<std::size_t>(j)];
    EXPECT_LT(norm(pose.p - truth.p), 0.3) << GetParam() << " teammate " << j;
    Eigen::Matrix2d p;
    p << c.xx, c.xy, c.xy, c.yy;
    EXPECT_TRUE(is_covariance(p)) << GetParam();
    EXPECT_TRUE(std::isfinite(c.theta) && c.theta >= 0.0) << GetParam();
  }
}

TEST_P(TeammateTrackerConformance, LateMessagesAreCountedEitherTakenOrSetAside) {
  const Scene scene(120);
  Registered r(GetParam(), scene);
  ASSERT_NE(r.tracker, nullptr);
  for (int k = 0; k < 120; ++k) r.step(scene, k);
  Counters c;
  r.tracker->add_counters(c);
  const std::uint64_t accounted = count_of(c, "teammate_stale_ignored") + count_of(c, "teammate_late_inserted") +
                                  count_of(c, "teammate_late_dropped");
  EXPECT_GE(accounted, static_cast<std::uint64_t>(r.late)) << GetParam();
}

TEST_P(TeammateTrackerConformance, AllocatesNothingOnceWarmedUp) {
  const Scene scene(200);
  Registered r(GetParam(), scene);
  ASSERT_NE(r.tracker, nullptr);
  for (int k = 0; k < 100; ++k) r.step(scene, k);
  const long before = g_allocations.load();
  for (int k = 100; k < 200; ++k) r.step(scene, k);
  EXPECT_EQ(g_allocations.load() - before, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredTracker, TeammateTrackerConformance,
                         ::testing::ValuesIn(component_names(teammate_trackers())),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace wmsim
