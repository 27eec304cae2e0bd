#include "estimators/ball_kf.hpp"

#include <Eigen/LU>

#include "base/assert.hpp"
#include "estimators/invariants.hpp"

namespace wmsim {

void BallKf::initialize(State& s, Vec2 z, TimeNs t) const {
  s.x << z.x, 0.0, z.y, 0.0;
  const double r = p_.measurement_sigma * p_.measurement_sigma;
  const double v = p_.initial_velocity_sigma * p_.initial_velocity_sigma;
  s.P = Vector4(r, v, r, v).asDiagonal();
  s.t = t;
  s.initialized = true;
}

void BallKf::predict(State& s, TimeNs t) const {
  const double dt = to_seconds(t - s.t);
  s.t = t;
  if (dt <= 0.0) return;
  // x = F x and P = F P F' + Q (transition and process_noise), term by term in the order of the
  // whole products, the zero terms kept so that a signed zero comes out as it would: the same
  // doubles without building F and Q. F's rows are (1, dt, 0, 0), (0, 1, 0, 0), (0, 0, 1, dt),
  // (0, 0, 0, 1).
  const Vector4 x = s.x;
  s.x << x(0) + dt * x(1) + 0.0 * x(2) + 0.0 * x(3), 0.0 * x(0) + x(1) + 0.0 * x(2) + 0.0 * x(3),
      0.0 * x(0) + 0.0 * x(1) + x(2) + dt * x(3), 0.0 * x(0) + 0.0 * x(1) + 0.0 * x(2) + x(3);
  const Matrix4& C = s.P;
  double a[4][4];  // F P
  for (int j = 0; j < 4; ++j) {
    a[0][j] = C(0, j) + dt * C(1, j) + 0.0 * C(2, j) + 0.0 * C(3, j);
    a[1][j] = 0.0 * C(0, j) + C(1, j) + 0.0 * C(2, j) + 0.0 * C(3, j);
    a[2][j] = 0.0 * C(0, j) + 0.0 * C(1, j) + C(2, j) + dt * C(3, j);
    a[3][j] = 0.0 * C(0, j) + 0.0 * C(1, j) + 0.0 * C(2, j) + C(3, j);
  }
  const auto [qpp, qpv, qvv] = noise_terms(p_.process_noise, dt);
  const double q[4][4] = {{qpp, qpv, 0.0, 0.0}, {qpv, qvv, 0.0, 0.0}, {0.0, 0.0, qpp, qpv}, {0.0, 0.0, qpv, qvv}};
  for (int i = 0; i < 4; ++i) {
    const double* r = a[i];
    s.P(i, 0) = r[0] + r[1] * dt + r[2] * 0.0 + r[3] * 0.0 + q[i][0];
    s.P(i, 1) = r[0] * 0.0 + r[1] + r[2] * 0.0 + r[3] * 0.0 + q[i][1];
    s.P(i, 2) = r[0] * 0.0 + r[1] * 0.0 + r[2] + r[3] * dt + q[i][2];
    s.P(i, 3) = r[0] * 0.0 + r[1] * 0.0 + r[2] * 0.0 + r[3] + q[i][3];
  }
  WMSIM_ASSERT(is_covariance(s.P), "BallKf::predict: the covariance is no longer one");
  if (walls_.on) bounce_state(s.x, s.P, walls_.bounds, walls_.restitution);
}

void BallKf::update(State& s, Vec2 z) const {
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = 1.0;
  H(1, 2) = 1.0;
  const double r = p_.measurement_sigma * p_.measurement_sigma;
  const Eigen::Matrix2d S = H * s.P * H.transpose() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = s.P * H.transpose() * S.inverse();
  const Eigen::Vector2d innovation(z.x - s.x(0), z.y - s.x(2));
  s.x += K * innovation;
  // Joseph form: stays symmetric and positive semi-definite under rounding.
  const Matrix4 IKH = Matrix4::Identity() - K * H;
  s.P = IKH * s.P * IKH.transpose() + r * K * K.transpose();
  WMSIM_ASSERT(is_covariance(s.P), "BallKf::update: the covariance is no longer one");
}

void BallKf::apply(State& s, const Measurement& m, TimeNs t) const {
  if (!s.initialized) {
    initialize(s, m.position_in_field, t);
    return;
  }
  predict(s, t);
  update(s, m.position_in_field);
}

void BallKf::initialize(State& s, Vec2 z, const Eigen::Matrix2d& R, TimeNs t) const {
  const double v = p_.initial_velocity_sigma * p_.initial_velocity_sigma;
  s.x << z.x, 0.0, z.y, 0.0;
  s.P = Matrix4::Zero();
  s.P(0, 0) = R(0, 0);
  s.P(0, 2) = s.P(2, 0) = 0.5 * (R(0, 1) + R(1, 0));
  s.P(2, 2) = R(1, 1);
  s.P(1, 1) = v;
  s.P(3, 3) = v;
  s.t = t;
  s.initialized = true;
}

void BallKf::update(State& s, Vec2 z, const Eigen::Matrix2d& R, Innovation* innovation) const {
  const Eigen::Matrix<double, 2, 4> H = measurement_matrix();
  const Eigen::Matrix2d S = H * s.P * H.transpose() + R;
  const Eigen::Matrix<double, 4, 2> K = s.P * H.transpose() * S.inverse();
  const Eigen::Vector2d nu(z.x - s.x(0), z.y - s.x(2));
  s.x += K * nu;
  const Matrix4 IKH = Matrix4::Identity() - K * H;
  s.P = IKH * s.P * IKH.transpose() + K * R * K.transpose();
  s.P = 0.5 * (s.P + s.P.transpose()).eval();
  WMSIM_ASSERT(is_covariance(s.P), "BallKf::update: the covariance is no longer one");
  if (innovation) {
    innovation->nu = nu;
    innovation->S = S;
  }
}

void BallKf::apply_vision(State& s, const VisionMeasurement& m, TimeNs t) const {
  if (!s.initialized) {
    initialize(s, m.position_in_field, m.R, t);
    return;
  }
  predict(s, t);
  update(s, m.position_in_field, m.R);
}

BallKf::Matrix4 BallKf::transition(double dt) {
  Matrix4 A = Matrix4::Identity();
  A(0, 1) = dt;
  A(2, 3) = dt;
  return A;
}

BallKf::Matrix4 BallKf::process_noise(double q, double dt) {
  const auto [qpp, qpv, qvv] = noise_terms(q, dt);
  Matrix4 Q = Matrix4::Zero();
  Q(0, 0) = qpp;
  Q(0, 1) = qpv;
  Q(1, 0) = qpv;
  Q(1, 1) = qvv;
  Q(2, 2) = qpp;
  Q(2, 3) = qpv;
  Q(3, 2) = qpv;
  Q(3, 3) = qvv;
  return Q;
}

Eigen::Matrix<double, 2, 4> BallKf::measurement_matrix() {
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = 1.0;
  H(1, 2) = 1.0;
  return H;
}

}  // namespace wmsim
