#pragma once
// The scenes TeammatePf's and TeammateKf's tests share (the two filters take the same
// measurements, TeammatePf::Measurement): robot 1 of a synthetic world broadcasting, and seen by
// robot 0 once its broadcasts stop.

#include <algorithm>
#include <vector>

#include "estimators/teammate_pf.hpp"
#include "tests/estimators/synthetic_world.hpp"

namespace wmsim::synthetic {

// Robot `i`'s broadcast with errors like a localization's: 3 cm, 0.05 rad, 0.3 m/s, 0.3 rad/s.
inline TeammatePf::Measurement noisy_broadcast(const World& w, int i, Rng& noise) {
  TeammatePf::Measurement m;
  m.kind = TeammatePf::Measurement::Kind::broadcast;
  const Pose2 truth = w.pose(i);
  m.pose = {{truth.p.x + 0.03 * noise.normal(), truth.p.y + 0.03 * noise.normal()},
            truth.theta + 0.05 * noise.normal()};
  const Twist2 tw = w.twist(i);
  m.twist = {{tw.v.x + 0.3 * noise.normal(), tw.v.y + 0.3 * noise.normal()}, tw.omega + 0.3 * noise.normal()};
  return m;
}

// The largest position errors of a teammate filter and of holding the last broadcast's twist.
struct Worst {
  double filter = 0.0, raw = 0.0;
};

// 3 s of robot 1's exact broadcasts, then 3 s of robot 0's sightings of it only (robot 0's pose
// known, robot 1 always in range; of two teammates in view the one nearer robot 1's truth, as the
// world model's assignment would). apply(measurement, t) feeds the filter, position() reads its
// estimate.
template <class Apply, class Position>
Worst sightings_after_broadcasts(Apply&& apply, Position&& position) {
  WorldParams wp;
  wp.vision_range = 100.0;
  World w(wp, 5);
  Pose2 last_pose;
  Twist2 last_twist;
  TimeNs last_t = 0;
  Worst worst;
  for (int k = 0; k < 200; ++k) {
    w.step();
    TeammatePf::Measurement m;
    if (k < 100) {
      m.kind = TeammatePf::Measurement::Kind::broadcast;
      m.pose = last_pose = w.pose(1);
      m.twist = last_twist = w.twist(1);
      last_t = w.t();
      apply(m, w.t());
      continue;
    }
    const SensorFrame f = w.sense(0);
    if (f.teammates.empty()) continue;  // missed this period
    Vec2 best = f.teammates[0];
    for (const Vec2& t : f.teammates) {
      if (norm(to_parent(w.pose(0), t) - w.pose(1).p) < norm(to_parent(w.pose(0), best) - w.pose(1).p)) best = t;
    }
    m.kind = TeammatePf::Measurement::Kind::sighting;
    m.pose = w.pose(0);
    m.in_observer = best;
    apply(m, w.t());
    worst.filter = std::max(worst.filter, norm(position() - w.pose(1).p));
    const Pose2 raw = integrate_twist(last_pose, last_twist, to_seconds(w.t() - last_t));
    worst.raw = std::max(worst.raw, norm(raw.p - w.pose(1).p));
  }
  return worst;
}

}  // namespace wmsim::synthetic
