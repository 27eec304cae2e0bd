#pragma once
// The walls in the ball's predictions (estimators.ball_walls): a predicted ball that would leave
// the walled field bounces off the wall it crosses, keeping `restitution` of its speed across it
// (1: an elastic bounce, 0: it stops at the wall), as often as a long prediction takes. The
// bounce is a linear map of each axis's position and velocity, so a Kalman state's covariance
// goes through the same map (its Jacobian).

#include <Eigen/Core>
#include <cmath>

#include "base/geometry.hpp"

namespace wmsim {

// The walls a ball filter's predictions respect (estimators.ball_walls): off, or the half extents
// the ball's centre stays within and the share of the speed across a wall a bounce keeps.
struct BallWalls {
  bool on = false;
  Vec2 bounds;
  double restitution = 1.0;
};

// Folds one axis's position p into [-b, b] with its velocity v; returns the derivative of the new
// position (and velocity) with respect to the old: (-restitution)^bounces.
inline double bounce_axis(double& p, double& v, double b, double restitution) {
  double gain = 1.0;
  if (p >= -b && p <= b) return gain;
  if (restitution >= 1.0) {
    // Elastic: an exact fold however far it went.
    double y = std::fmod(p + b, 4.0 * b);
    if (y < 0.0) y += 4.0 * b;
    if (y > 2.0 * b) {
      p = 3.0 * b - y;
      v = -v;
      gain = -1.0;
    } else {
      p = y - b;
    }
    return gain;
  }
  // Each bounce shrinks the overshoot by the restitution; a few dozen bring it below rounding.
  for (int i = 0; i < 64 && (p > b || p < -b); ++i) {
    const double wall = p > b ? b : -b;
    p = wall - restitution * (p - wall);
    v = -restitution * v;
    gain *= -restitution;
  }
  if (p > b || p < -b) p = p > 0 ? b : -b;
  return gain;
}

// A point estimate: position and velocity in the field.
inline void bounce_point(Vec2& p, Vec2& v, Vec2 bounds, double restitution) {
  bounce_axis(p.x, v.x, bounds.x, restitution);
  bounce_axis(p.y, v.y, bounds.y, restitution);
}

// A Kalman state (x, vx, y, vy) and its covariance.
inline void bounce_state(Eigen::Matrix<double, 4, 1>& x, Eigen::Matrix<double, 4, 4>& P, Vec2 bounds,
                         double restitution) {
  const double gx = bounce_axis(x(0), x(1), bounds.x, restitution);
  const double gy = bounce_axis(x(2), x(3), bounds.y, restitution);
  if (gx == 1.0 && gy == 1.0) return;
  const Eigen::Vector4d j(gx, gx, gy, gy);
  P = j.asDiagonal() * P * j.asDiagonal();
}

}  // namespace wmsim
