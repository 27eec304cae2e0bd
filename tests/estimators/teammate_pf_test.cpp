#include "estimators/teammate_pf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "synthetic_world.hpp"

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
    TeammatePf::Measurement m;
    m.kind = TeammatePf::Measurement::Kind::broadcast;
    const Pose2 truth = w.pose(1);
    m.pose = {{truth.p.x + 0.03 * noise.normal(), truth.p.y + 0.03 * noise.normal()},
              truth.theta + 0.05 * noise.normal()};
    const Twist2 tw = w.twist(1);
    m.twist = {{tw.v.x + 0.3 * noise.normal(), tw.v.y + 0.3 * noise.normal()}, tw.omega + 0.3 * noise.normal()};
    pf.apply(s, m, w.t(), rng);
    ASSERT_TRUE(s.initialized);
    if (k >= 30) err.push_back(synthetic::pose_error(s.pose, truth));
  }
  EXPECT_LT(synthetic::median(err), 0.05);
}

TEST(TeammatePf, SightingsAloneKeepTrackWhenBroadcastsStop) {
  // After 3 s of broadcasts, 3 s of sightings only (from robot 0, its pose known; robot 1 always
  // in view here). Measured with 100 particles: the filter's largest error 0.21 m (with the
  // default 50: 0.45 m), while holding the last broadcast's twist (what a raw estimate does)
  // drifts 5.7 m off.
  synthetic::WorldParams wp;
  wp.vision_range = 100.0;
  synthetic::World w(wp, 5);
  TeammatePfParams tp;
  tp.particles = 100;
  const SensorModel sm(SensorModelParams{});
  TeammatePf pf(tp, sm, kBounds);
  Rng rng(5, "teammate_pf");
  TeammatePf::State s;
  Pose2 last_pose;
  Twist2 last_twist;
  TimeNs last_t = 0;
  double worst_filter = 0.0, worst_raw = 0.0;
  for (int k = 0; k < 200; ++k) {
    w.step();
    TeammatePf::Measurement m;
    if (k < 100) {
      m.kind = TeammatePf::Measurement::Kind::broadcast;
      m.pose = w.pose(1);
      m.twist = w.twist(1);
      last_pose = m.pose;
      last_twist = m.twist;
      last_t = w.t();
      pf.apply(s, m, w.t(), rng);
      continue;
    }
    const SensorFrame f = w.sense(0);
    if (f.teammates.empty()) continue;  // missed this period
    // Two teammates in view: the one nearer robot 1's truth (the world model assigns properly).
    Vec2 best = f.teammates[0];
    for (const Vec2& t : f.teammates) {
      if (norm(to_parent(w.pose(0), t) - w.pose(1).p) < norm(to_parent(w.pose(0), best) - w.pose(1).p)) best = t;
    }
    m.kind = TeammatePf::Measurement::Kind::sighting;
    m.pose = w.pose(0);
    m.in_observer = best;
    pf.apply(s, m, w.t(), rng);
    worst_filter = std::max(worst_filter, norm(s.pose.p - w.pose(1).p));
    const Pose2 raw = integrate_twist(last_pose, last_twist, to_seconds(w.t() - last_t));
    worst_raw = std::max(worst_raw, norm(raw.p - w.pose(1).p));
  }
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
