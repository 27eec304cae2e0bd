// What every registered localizer must do, whatever its filter: run over every entry of
// localizers(), so a new one is checked by adding it to the registry. One scene: robot 0 of the
// synthetic world (synthetic_world.hpp) driving for 9 s from its known start.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "estimators/builtin_components.hpp"
#include "estimators/invariants.hpp"
#include "tests/allocation_counter.hpp"
#include "tests/estimators/synthetic_world.hpp"

namespace wmsim {
namespace {

// A registered localizer as a world model makes it, on robot 0 of a synthetic world.
struct Registered {
  synthetic::World world{{}, 3};
  EstimatorParams params;
  WorldModelSetup setup;
  SensorModel sensor_model{params.sensor_model};
  LandmarkModel landmarks{sensor_model, world.params().landmarks, world.params().wall_half};
  Rng rng{3, "conformance"};
  std::unique_ptr<Localizer> localizer;
  bool first = true;

  explicit Registered(const std::string& name) {
    setup.initial_pose = world.pose(0);
    setup.landmarks = world.params().landmarks;
    const auto* entry = find_component(localizers(), name);
    if (entry) localizer = entry->make(ComponentContext::of(params, setup, sensor_model, landmarks), rng);
  }
  // One period, as the world model localizes (estimators/world_model.cpp).
  void step() {
    world.step();
    const SensorFrame f = world.sense(0);
    localizer->update(f, first, world.period_s(), f.t - seconds_to_ns(world.period_s()));
    first = false;
  }
};

class LocalizerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(LocalizerConformance, EstimatesAreFiniteAtTheFrameTimeWithACovariance) {
  Registered r(GetParam());
  ASSERT_NE(r.localizer, nullptr);
  for (int k = 0; k < 300; ++k) r.step();
  const SelfEstimate& e = r.localizer->estimate();
  EXPECT_EQ(e.t, r.world.t());
  EXPECT_TRUE(std::isfinite(e.pose.p.x) && std::isfinite(e.pose.p.y) && std::isfinite(e.pose.theta));
  EXPECT_TRUE(std::isfinite(e.twist.v.x) && std::isfinite(e.twist.v.y) && std::isfinite(e.twist.omega));
  // Every localizer, the naive odometry too, stays within 1 m over 9 s of the synthetic drive.
  EXPECT_LT(norm(e.pose.p - r.world.pose(0).p), 1.0) << GetParam();
  const Covariance c = r.localizer->covariance();
  Eigen::Matrix2d p;
  p << c.xx, c.xy, c.xy, c.yy;
  EXPECT_TRUE(is_covariance(p)) << GetParam();
  EXPECT_TRUE(std::isfinite(c.theta) && c.theta >= 0.0) << GetParam();
}

TEST_P(LocalizerConformance, AllocatesNothingOnceWarmedUp) {
  Registered r(GetParam());
  ASSERT_NE(r.localizer, nullptr);
  // The frames first (the synthetic world allocates them), then 100 updates to warm up and 100 counted.
  std::vector<SensorFrame> frames;
  for (int k = 0; k < 200; ++k) {
    r.world.step();
    frames.push_back(r.world.sense(0));
  }
  const auto update = [&](int k) {
    const SensorFrame& f = frames[static_cast<std::size_t>(k)];
    r.localizer->update(f, k == 0, r.world.period_s(), f.t - seconds_to_ns(r.world.period_s()));
  };
  for (int k = 0; k < 100; ++k) update(k);
  const long before = g_allocations.load();
  for (int k = 100; k < 200; ++k) update(k);
  EXPECT_EQ(g_allocations.load() - before, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredLocalizer, LocalizerConformance,
                         ::testing::ValuesIn(component_names(localizers())),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace wmsim
