#pragma once
// What the built-in components share: the conversions of a Kalman state to an estimate, cloud
// covariances, the vision noise of a sighting. Each component is defined, with its
// BuiltinComponent, in the file of its kind and listed in estimators/registry.cpp.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "estimators/ball_kf.hpp"
#include "estimators/components.hpp"

namespace wmsim::builtin {

// The Kalman filter's P, state order (x, vx, y, vy).
inline ObjectEstimate from_kf(const BallKf::State& s, bool with_covariance) {
  ObjectEstimate e;
  e.pose.p = BallKf::position(s);
  e.velocity_in_field = BallKf::velocity(s);
  e.data_t = s.t;
  e.valid = s.initialized;
  e.has_covariance = s.initialized && with_covariance;
  e.covariance.xx = s.P(0, 0);
  e.covariance.xy = s.P(0, 2);
  e.covariance.yy = s.P(2, 2);
  e.covariance.vxvx = s.P(1, 1);
  e.covariance.vxvy = s.P(1, 3);
  e.covariance.vyvy = s.P(3, 3);
  return e;
}

// The Kalman filter's whole covariance, row-major.
inline bool kf_covariance(const BallKf::State& s, std::array<double, 16>& P) {
  if (!s.initialized) return false;
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(P.data()) = s.P;
  return true;
}

// Appends a cloud's positions with equal weights (filters resample every update).
inline void append_cloud(int filter, const std::vector<double>& x, const std::vector<double>& y,
                         std::vector<ParticleSample>& out) {
  const std::size_t n = std::min(x.size(), y.size());
  const double w = n ? 1.0 / static_cast<double>(n) : 0.0;
  for (std::size_t i = 0; i < n; ++i) out.push_back({filter, x[i], y[i], w});
}

// The sample covariance of an equally weighted cloud (filters resample every update) about its
// reported estimate: positions x, y; headings theta (about `mean.theta`, wrapped), if given; and
// the twist, given in the body frame (vx, vy rotated into the field by each particle's heading,
// whose cosine and sine the cloud keeps) or, with theta null, already in the field frame. Null
// arrays leave their blocks zero.
inline Covariance cloud_covariance(std::size_t n, const double* x, const double* y, const double* theta,
                                   const double* cos_theta, const double* sin_theta, const double* vx, const double* vy,
                                   const double* omega, const Pose2& mean, Vec2 mean_v_field, double mean_omega) {
  Covariance c;
  if (n == 0) return c;
  const double inv = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mean.p.x, dy = y[i] - mean.p.y;
    c.xx += dx * dx;
    c.xy += dx * dy;
    c.yy += dy * dy;
    if (theta) {
      const double dt = wrap_angle(theta[i] - mean.theta);
      c.theta += dt * dt;
      c.xtheta += dx * dt;
      c.ytheta += dy * dt;
    }
    if (vx && vy) {
      double ux = vx[i], uy = vy[i];
      if (cos_theta && sin_theta) {
        const double cs = cos_theta[i], sn = sin_theta[i];
        ux = cs * vx[i] - sn * vy[i];
        uy = sn * vx[i] + cs * vy[i];
      }
      const double ex = ux - mean_v_field.x, ey = uy - mean_v_field.y;
      c.vxvx += ex * ex;
      c.vxvy += ex * ey;
      c.vyvy += ey * ey;
    }
    if (omega) {
      const double dw = omega[i] - mean_omega;
      c.omega += dw * dw;
    }
  }
  c.xx *= inv, c.xy *= inv, c.yy *= inv, c.theta *= inv, c.xtheta *= inv, c.ytheta *= inv;
  c.vxvx *= inv, c.vxvy *= inv, c.vyvy *= inv, c.omega *= inv;
  return c;
}

// The vision noise of a sighting at `in_observer` (observer frame) by an observer facing
// `observer_theta`, in the field frame: the sensor model's variances along and across the line
// of sight at the sighting's distance, rotated, plus an isotropic `extra` variance.
inline void sighting_covariance(const SensorModel& m, Vec2 in_observer, double observer_theta, double extra, double& xx,
                                double& xy, double& yy) {
  const double d = norm(in_observer);
  const double va = m.variance_along(d) + extra, vc = m.variance_across(d) + extra;
  const double phi = observer_theta + std::atan2(in_observer.y, in_observer.x);
  const double cs = std::cos(phi), sn = std::sin(phi);
  xx = cs * cs * va + sn * sn * vc;
  xy = cs * sn * (va - vc);
  yy = sn * sn * va + cs * cs * vc;
}

// A sighting as the vision-noise Kalman filters take it: the ball's position in the field and
// the sighting's noise there (sighting_covariance) as a 2x2 R, with `extra` added isotropically
// for the observer's pose error.
// (cos_theta, sin_theta): the cosine and sine of observer.theta, for a caller that maps several
// sightings of one observer.
inline BallKf::VisionMeasurement vision_sighting(const SensorModel& sm, const Pose2& observer, double cos_theta,
                                                 double sin_theta, Vec2 ball_in_observer, double extra) {
  double xx = 0.0, xy = 0.0, yy = 0.0;
  sighting_covariance(sm, ball_in_observer, observer.theta, extra, xx, xy, yy);
  BallKf::VisionMeasurement m;
  const Vec2 b = ball_in_observer;  // to_parent(observer, b), its rotation's cosine and sine given
  m.position_in_field = observer.p + Vec2{cos_theta * b.x - sin_theta * b.y, sin_theta * b.x + cos_theta * b.y};
  m.R << xx, xy, xy, yy;
  return m;
}
inline BallKf::VisionMeasurement vision_sighting(const SensorModel& sm, const Pose2& observer, Vec2 ball_in_observer,
                                                 double extra) {
  return vision_sighting(sm, observer, std::cos(observer.theta), std::sin(observer.theta), ball_in_observer, extra);
}

// Bytes of a cloud of `particles` with k arrays of doubles, its resampling spares, three weight
// arrays and a 32-bit index per particle (estimators/particles.hpp).
inline double cloud_bytes(double particles, double k) { return particles * (8.0 * (2.0 * k + 3.0) + 4.0); }

}  // namespace wmsim::builtin
