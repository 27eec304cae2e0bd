#pragma once
// Robot 0 of a synthetic world localized by a particle filter (PosePf or PoseTwistPf) from its
// known start: the setup the localization tests share.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/sensor_model.hpp"
#include "synthetic_world.hpp"

namespace wmsim::synthetic {

template <class Pf, class Params>
struct Localization {
  World w;
  SensorModel sm{SensorModelParams{}};
  LandmarkModel lm;
  Pf pf;
  Rng rng;
  typename Pf::State s;

  Localization(std::uint64_t seed, const Params& params, const char* stream)
      : w({}, seed),
        lm(sm, w.params().landmarks, w.params().wall_half),
        pf(params, sm, lm, {5.25, 3.75}),
        rng(seed, stream) {
    pf.initialize(s, w.pose(0), 0, rng);
  }

  // One period: the world moves and the filter takes robot 0's frame, which is returned.
  SensorFrame step() {
    w.step();
    SensorFrame f = w.sense(0);
    pf.update(s, f, rng);
    return f;
  }
  double position_error() const { return norm(s.estimate.pose.p - w.pose(0).p); }
};

struct RunErrors {
  std::vector<double> pose_error;  ///< per period, docs/thesis.md §6
  std::vector<double> twist_error;
  double max_error = 0.0;
};

template <class Pf, class Params>
RunErrors run_localization(std::uint64_t seed, double seconds, const Params& params, const char* stream) {
  Localization<Pf, Params> loc(seed, params, stream);
  RunErrors r;
  const int steps = static_cast<int>(seconds / loc.w.period_s());
  for (int k = 0; k < steps; ++k) {
    loc.step();
    EXPECT_EQ(loc.s.estimate.t, loc.w.t());
    const double e = pose_error(loc.s.estimate.pose, loc.w.pose(0));
    r.pose_error.push_back(e);
    r.max_error = std::max(r.max_error, e);
    r.twist_error.push_back(
        norm(rotate(loc.s.estimate.twist.v, loc.s.estimate.pose.theta) - loc.w.velocity_in_field(0)));
  }
  return r;
}

// After 2000 periods the filter's position error, times 5, is still below naive odometry's.
template <class Pf, class Params>
void expect_far_better_than_odometry(const Params& params, const char* stream) {
  Localization<Pf, Params> loc(7, params, stream);
  OdometryLocalizer::State naive;
  OdometryLocalizer::initialize(naive, loc.w.pose(0), 0);
  for (int k = 0; k < 2000; ++k) OdometryLocalizer::update(naive, loc.step(), loc.w.period_s());
  EXPECT_LT(loc.position_error() * 5.0, norm(naive.estimate.pose.p - loc.w.pose(0).p));
}

// Carries robot 0 `distance` towards the centre at period 300 without its odometry noticing;
// checks it is lost (error above `lost_above` two periods later), gets back within 0.2 m within
// `bound_s` and then stays within 0.3 m.
template <class Pf, class Params>
void expect_kidnap_recovery(std::uint64_t seed, const Params& params, const char* stream, double distance,
                            double lost_above, double bound_s) {
  Localization<Pf, Params> loc(seed, params, stream);
  int back_at = -1;
  for (int k = 0; k < 600; ++k) {
    if (k == 300) {
      Pose2 p = loc.w.pose(0);
      p.p -= distance * (p.p / norm(p.p));
      loc.w.kidnap(0, p);
    }
    loc.step();
    const double e = loc.position_error();
    if (k == 302) {
      EXPECT_GT(e, lost_above);  // really lost
    }
    if (k > 300 && back_at < 0 && e < 0.2) back_at = k;
    if (back_at > 0 && k > back_at + 30) {
      EXPECT_LT(e, 0.3) << "seed " << seed << " step " << k;
    }
  }
  ASSERT_GT(back_at, 0) << "seed " << seed;
  EXPECT_LT((back_at - 300) * loc.w.period_s(), bound_s) << "seed " << seed;
}

}  // namespace wmsim::synthetic
