#pragma once
// Test helpers for the ball Kalman filters: a ball moving exactly as their model says (constant
// velocity driven by white-noise acceleration of intensity q, sampled with the exact discrete
// covariance), the anisotropic vision noise of a sighting as a 2x2 R, draws from a 2-D Gaussian,
// and the two-sided 95 % band of the mean of n chi-square(dof) samples.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <memory>
#include <string>
#include <string_view>

#include <boost/math/distributions/chi_squared.hpp>

#include "base/rng.hpp"
#include "estimators/builtin_components.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim::test {

struct BallTruth {
  double x = 0.0, vx = 0.0, y = 0.0, vy = 0.0;

  // Advances by dt with white-noise acceleration of intensity q on each axis.
  void step(double q, double dt, Rng& rng) {
    if (dt <= 0.0) return;
    const double l11 = std::sqrt(q * dt * dt * dt / 3.0);
    const double l21 = l11 > 0.0 ? q * dt * dt / 2.0 / l11 : 0.0;
    const double l22 = std::sqrt(std::max(0.0, q * dt - l21 * l21));
    for (int axis = 0; axis < 2; ++axis) {
      double& pos = axis == 0 ? x : y;
      double& vel = axis == 0 ? vx : vy;
      const double a = rng.normal(), b = rng.normal();
      pos += vel * dt + l11 * a;
      vel += l21 * a + l22 * b;
    }
  }
  Vec2 position() const { return {x, y}; }
};

// The vision noise of a sighting at `in_observer` by an observer facing `theta`, plus `extra`.
inline Eigen::Matrix2d vision_r(const SensorModel& sm, Vec2 in_observer, double theta, double extra) {
  double xx = 0.0, xy = 0.0, yy = 0.0;
  builtin::sighting_covariance(sm, in_observer, theta, extra, xx, xy, yy);
  Eigen::Matrix2d R;
  R << xx, xy, xy, yy;
  return R;
}

// A draw from N(mean, R).
inline Vec2 draw(Vec2 mean, const Eigen::Matrix2d& R, Rng& rng) {
  const Eigen::Matrix2d L = R.llt().matrixL();
  const Eigen::Vector2d e = L * Eigen::Vector2d(rng.normal(), rng.normal());
  return {mean.x + e(0), mean.y + e(1)};
}

// The 2.5 % and 97.5 % quantiles of the mean of n independent chi-square(dof) samples:
// chi-square(n dof) / n.
struct Band {
  double lo, hi;
};
inline Band chi_square_mean_band(int n, int dof) {
  const boost::math::chi_squared d(static_cast<double>(n) * dof);
  return {boost::math::quantile(d, 0.025) / n, boost::math::quantile(d, 0.975) / n};
}

// A registered ball tracker as a world model makes it: `params`, the default setup, the thesis
// field's bounds, no map. The registry entry must exist (checked by the caller).
struct RegisteredBallTracker {
  EstimatorParams params;
  WorldModelSetup setup;
  SensorModel sensor_model{params.sensor_model};
  LandmarkModel landmarks{sensor_model, {}, {5.5, 4.0}};
  Rng rng{1, "t"};
  const ComponentEntry<BallTracker>* entry = nullptr;
  std::unique_ptr<BallTracker> tracker;

  RegisteredBallTracker(std::string_view name, const EstimatorParams& p) : params(p) {
    entry = find_component(ball_trackers(), name);
    if (entry) tracker = entry->make(ComponentContext::of(params, setup, sensor_model, landmarks), rng);
  }
};

}  // namespace wmsim::test
