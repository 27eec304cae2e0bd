#pragma once
// The estimators' assumed sensor noise (docs/thesis.md §2), written once and used by every filter
// (STYLE lesson 8). Log-likelihoods are those of a Gaussian up to a constant: -0.5 d^2 / var
// (thesis algorithm III.1, "compare").

#include <cmath>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"

namespace wmsim {

// Variances of one odometry reading's components.
struct OdometryVariance {
  double xy = 0.0;     ///< m^2, of dx and of dy
  double theta = 0.0;  ///< rad^2, of dtheta
};

class SensorModel {
 public:
  explicit SensorModel(const SensorModelParams& p) : p_(p), half_fov_(0.5 * p.field_of_view) {}

  const SensorModelParams& params() const { return p_; }

  // Variance along and across the line of sight of an object at distance r (docs/thesis.md §2).
  double variance_along(double r) const { return p_.vision_variance_along * r + p_.vision_variance_floor; }
  double variance_across(double r) const { return p_.vision_variance_across * r + p_.vision_variance_floor; }

  // An object truly at `predicted_in_robot` seen at `observed_in_robot`: the anisotropic vision
  // noise at the true (here: predicted) distance, plus an isotropic `extra_variance`.
  // The particle filters' inner loop: with p the prediction, d the error and r = |p|, along = d.p / r
  // and across = p x d / r, so the sum of the two terms takes one square root and one division.
  double vision_log_likelihood(Vec2 predicted_in_robot, Vec2 observed_in_robot, double extra_variance = 0.0) const {
    const Vec2 p = predicted_in_robot;
    const Vec2 d = observed_in_robot - p;
    const double r2 = norm_sq(p);
    const double r = std::sqrt(r2);
    const double va = variance_along(r) + extra_variance;
    const double vc = variance_across(r) + extra_variance;
    // At r = 0 any axes do: the variances are equal there.
    if (!(r2 > 0.0)) return -0.5 * norm_sq(d) / va;
    const double a = dot(d, p), c = cross(p, d);
    return -0.5 * (a * a * vc + c * c * va) / (r2 * va * vc);
  }

  double compass_log_likelihood(double theta, double compass) const {
    const double d = wrap_angle(theta - compass);
    return -0.5 * d * d / (p_.compass_sigma * p_.compass_sigma);
  }

  // The noise of an odometry reading, from the reading itself (the truth is unknown): dx and dy
  // with variance per metre of distance, dtheta per radian of rotation (docs/thesis.md §2).
  OdometryVariance odometry_variance(const Pose2& odometry) const {
    const double xy = p_.odometry_variance_per_metre * norm(odometry.p) + p_.odometry_variance_floor;
    const double th = p_.odometry_variance_per_radian * std::abs(odometry.theta) + p_.odometry_variance_floor;
    return {xy, th};
  }

  // Odometry reading against the displacement a hypothesis predicts, both in the robot frame at
  // the previous period.
  double odometry_log_likelihood(const Pose2& predicted, const Pose2& odometry, const OdometryVariance& var) const {
    const double dx = odometry.p.x - predicted.p.x, dy = odometry.p.y - predicted.p.y;
    const double dth = wrap_angle(odometry.theta - predicted.theta);
    return -0.5 * ((dx * dx + dy * dy) / var.xy + dth * dth / var.theta);
  }

  // Whether a point (robot frame) lies where the robot could see it: in range and field of view.
  bool in_view(Vec2 point_in_robot) const {
    if (norm_sq(point_in_robot) > p_.vision_range * p_.vision_range) return false;
    if (half_fov_ >= kPi) return true;
    return std::abs(std::atan2(point_in_robot.y, point_in_robot.x)) <= half_fov_;
  }

 private:
  SensorModelParams p_;
  double half_fov_;
};

}  // namespace wmsim
