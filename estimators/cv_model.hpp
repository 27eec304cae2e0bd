#pragma once
// The ball's constant-velocity model with white-noise acceleration of intensity q ((m/s)^2 per s)
// on state (x, vx, y, vy): over dt the velocity variance grows by q dt, the position variance by
// q dt^3 / 3 and their covariance by q dt^2 / 2 (SPEC §4.2).

#include <Eigen/Core>

namespace wmsim {

// x <- A x, P <- A P A' + Q over dt (> 0).
inline void predict_cv(Eigen::Matrix<double, 4, 1>& x, Eigen::Matrix<double, 4, 4>& P, double dt, double q) {
  using Matrix4 = Eigen::Matrix<double, 4, 4>;
  Matrix4 A = Matrix4::Identity();
  A(0, 1) = dt;
  A(2, 3) = dt;
  const double qpp = q * dt * dt * dt / 3.0, qpv = q * dt * dt / 2.0, qvv = q * dt;
  Matrix4 Q = Matrix4::Zero();
  Q(0, 0) = qpp; Q(0, 1) = qpv; Q(1, 0) = qpv; Q(1, 1) = qvv;
  Q(2, 2) = qpp; Q(2, 3) = qpv; Q(3, 2) = qpv; Q(3, 3) = qvv;
  x = A * x;
  P = A * P * A.transpose() + Q;
}

}  // namespace wmsim
