#include "estimators/teammate_pf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/estimators/teammate_scenes.hpp"

namespace wmsim {
namespace {

const Vec2 kBounds{5.25, 3.75};

TEST(TeammatePf, FollowsNoisyBroadcasts) {
  // Robot 1 of the synthetic world broadcasts its pose and twist every period with errors like a
  // localization's (3 cm, 0.05 rad, 0.3 m/s); measured median pose error 0.020 m.
  synthetic::World w({}, 2);
  const TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  TeammatePf pf(tp, sm, kBounds);
  Rng rng(2, "teammate_pf"), noise(2, "noise");
  TeammatePf::State s;
  std::vector<double> err;
  for (int k = 0; k < 1000; ++k) {
    w.step();
    pf.apply(s, synthetic::noisy_broadcast(w, 1, noise), w.t(), rng);
    ASSERT_TRUE(s.initialized);
    if (k >= 30) err.push_back(synthetic::pose_error(s.pose, w.pose(1)));
  }
  EXPECT_LT(synthetic::median(err), 0.05);
}

TEST(TeammatePf, SightingsAloneKeepTrackWhenBroadcastsStop) {
  // After 3 s of broadcasts, 3 s of sightings only (from robot 0, its pose known; robot 1 always
  // in view here). Measured with 100 particles: the filter's largest error 0.21 m (with the
  // default 50: 0.45 m), while holding the last broadcast's twist (what a raw estimate does)
  // drifts 5.7 m off.
  TeammatePfParams tp;
  tp.particles = 100;
  const SensorModel sm(SensorModelParams{});
  TeammatePf pf(tp, sm, kBounds);
  Rng rng(5, "teammate_pf");
  TeammatePf::State s;
  const synthetic::Worst worst = synthetic::sightings_after_broadcasts(
      [&](const TeammatePf::Measurement& m, TimeNs t) { pf.apply(s, m, t, rng); }, [&] { return s.pose.p; });
  const double worst_filter = worst.filter, worst_raw = worst.raw;
  EXPECT_LT(worst_filter, 0.35);
  EXPECT_GT(worst_raw, 5.0 * worst_filter);
}

TEST(TeammatePf, StartsAtTheFirstBroadcastAndRestartsWhenFarOff) {
  const TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  TeammatePf pf(tp, sm, kBounds);
  Rng rng(6, "teammate_pf");
  TeammatePf::State s;
  TeammatePf::Measurement sighting;
  sighting.kind = TeammatePf::Measurement::Kind::sighting;
  sighting.in_observer = {1.0, 0.0};
  pf.apply(s, sighting, 0, rng);
  EXPECT_FALSE(s.initialized);  // nothing to correct yet
  TeammatePf::Measurement b;
  b.pose = {{1.0, 1.0}, 0.5};
  pf.apply(s, b, 30 * kNsPerMs, rng);
  ASSERT_TRUE(s.initialized);
  EXPECT_LT(norm(s.pose.p - b.pose.p), 0.05);
  // A broadcast 3 m away: no particle explains it, so the filter starts again there.
  b.pose = {{-2.0, 1.0}, 0.5};
  pf.apply(s, b, 60 * kNsPerMs, rng);
  EXPECT_LT(norm(s.pose.p - b.pose.p), 0.05);
}

}  // namespace
}  // namespace wmsim
