#include "estimators/pose_twist_ekf.hpp"

#include <cmath>
#include <limits>

#include "base/assert.hpp"
#include "estimators/invariants.hpp"

namespace wmsim {

namespace {

using Vec6 = PoseTwistEkf::Vec6;
using Mat6 = PoseTwistEkf::Mat6;

// Joseph-form update with an m-dimensional measurement: innovation y, Jacobian H, noise R.
template <int M>
void joseph_update(Vec6& x, Mat6& P, const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, 6>& H,
                   const Eigen::Matrix<double, M, M>& R) {
  const Eigen::Matrix<double, M, M> S = H * P * H.transpose() + R;
  const Eigen::Matrix<double, 6, M> K = P * H.transpose() * S.inverse();
  x += K * y;
  x(2) = wrap_angle(x(2));
  const Mat6 IKH = Mat6::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose());
  WMSIM_ASSERT(is_covariance(P), "PoseTwistEkf: the covariance after an update is no longer one");
}

// (sin phi)/w, (1 - cos phi)/w with phi = w d, and their derivatives by w; by series near w d = 0.
void displacement_terms(double w, double d, double& a, double& b, double& da, double& db) {
  const double phi = w * d;
  if (std::abs(phi) < 1e-4) {
    const double phi2 = phi * phi, d2 = d * d;
    a = d * (1.0 - phi2 / 6.0);
    b = d * phi * (0.5 - phi2 / 24.0);
    da = -d2 * phi / 3.0;          // d/dw of d - w^2 d^3 / 6
    db = d2 * (0.5 - phi2 / 8.0);  // d/dw of w d^2 / 2 - w^3 d^4 / 24
    return;
  }
  const double s = std::sin(phi), c = std::cos(phi);
  a = s / w;
  b = (1.0 - c) / w;
  da = (d * c - a) / w;
  db = (d * s - b) / w;
}

}  // namespace

PoseTwistEkf::PoseTwistEkf(const PoseTwistPfParams& model, const SensorModel& sensor_model,
                           const LandmarkModel& landmarks, Vec2, const PoseTwistEkfParams& ekf)
    : model_(model), ekf_(ekf), sensor_model_(sensor_model), landmarks_(&landmarks) {}

void PoseTwistEkf::initialize(State& s, const Pose2& pose, TimeNs t) const {
  s.x << pose.p.x, pose.p.y, wrap_angle(pose.theta), 0.0, 0.0, 0.0;
  const double sxy = model_.initial_sigma_xy, sth = model_.initial_sigma_theta;
  const double sv = model_.initial_sigma_v, sw = model_.initial_sigma_omega;
  s.P.setZero();
  s.P.diagonal() << sxy * sxy, sxy * sxy, sth * sth, sv * sv, sv * sv, sw * sw;
  s.estimate = {pose, {}, t};
  s.initialized = true;
  s.accepted = s.rejected = 0;
}

void PoseTwistEkf::predict(State& s, double dt) const {
  if (!(dt > 0.0)) return;
  const double th = s.x(2), vx = s.x(3), vy = s.x(4), w = s.x(5);
  double a, b, da, db;
  displacement_terms(w, dt, a, b, da, db);
  // Displacement in the body frame: (vx a - vy b, vx b + vy a), and its derivatives.
  const double dx = vx * a - vy * b, dy = vx * b + vy * a;
  const double c = std::cos(th), sn = std::sin(th);
  // Jacobian of the body displacement by (vx, vy, w).
  Eigen::Matrix<double, 2, 3> Jd;
  Jd << a, -b, vx * da - vy * db, b, a, vx * db + vy * da;
  Eigen::Matrix2d Rth;
  Rth << c, -sn, sn, c;
  Mat6 F = Mat6::Identity();
  F(0, 2) = -sn * dx - c * dy;
  F(1, 2) = c * dx - sn * dy;
  F.block<2, 3>(0, 3) = Rth * Jd;
  F(2, 5) = dt;
  // The twist is perturbed first, then held (as the particle filter's motion).
  Mat6 P = s.P;
  const double qv = ekf_.linear_acceleration_sigma * ekf_.linear_acceleration_sigma * dt;
  const double qw = ekf_.angular_acceleration_sigma * ekf_.angular_acceleration_sigma * dt;
  P(3, 3) += qv;
  P(4, 4) += qv;
  P(5, 5) += qw;
  s.P = F * P * F.transpose();
  s.x(0) += c * dx - sn * dy;
  s.x(1) += sn * dx + c * dy;
  s.x(2) = wrap_angle(th + w * dt);
}

void PoseTwistEkf::update_odometry(State& s, const Pose2& odometry, double dt) const {
  if (!(dt > 0.0) || !(ekf_.odometry_weight > 0.0)) return;
  const double vx = s.x(3), vy = s.x(4), w = s.x(5);
  double a, b, da, db;
  displacement_terms(w, dt, a, b, da, db);
  Eigen::Vector3d y;
  y << odometry.p.x - (vx * a - vy * b), odometry.p.y - (vx * b + vy * a), wrap_angle(odometry.theta - w * dt);
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.block<3, 3>(0, 3) << a, -b, vx * da - vy * db, b, a, vx * db + vy * da, 0.0, 0.0, dt;
  const OdometryVariance v = sensor_model_.odometry_variance(odometry);
  const double inv = 1.0 / ekf_.odometry_weight;
  const Eigen::Matrix3d R = Eigen::Vector3d(v.xy * inv, v.xy * inv, v.theta * inv).asDiagonal();
  joseph_update<3>(s.x, s.P, y, H, R);
}

void PoseTwistEkf::update_compass(State& s, double compass) const {
  if (!(ekf_.compass_weight > 0.0)) return;
  const double sigma = sensor_model_.params().compass_sigma;
  Eigen::Matrix<double, 1, 1> y, R;
  y << wrap_angle(compass - s.x(2));
  R << sigma * sigma / ekf_.compass_weight;
  Eigen::Matrix<double, 1, 6> H = Eigen::Matrix<double, 1, 6>::Zero();
  H(0, 2) = 1.0;
  joseph_update<1>(s.x, s.P, y, H, R);
}

bool PoseTwistEkf::update_landmark(State& s, Vec2 z) const {
  if (!(ekf_.vision_weight > 0.0)) return false;
  // The sighting's noise at its observed distance, along and across its observed direction.
  const double r = norm(z);
  const double va = sensor_model_.variance_along(r) / ekf_.vision_weight;
  const double vc = sensor_model_.variance_across(r) / ekf_.vision_weight;
  const double ux = r > 0.0 ? z.x / r : 1.0, uy = r > 0.0 ? z.y / r : 0.0;
  Eigen::Matrix2d Rz;
  Rz << ux * ux * va + uy * uy * vc, ux * uy * (va - vc), ux * uy * (va - vc), uy * uy * va + ux * ux * vc;

  const double px = s.x(0), py = s.x(1), th = s.x(2);
  const double c = std::cos(th), sn = std::sin(th);
  // A landmark farther than the sighting's distance plus this is not a candidate.
  const double margin = ekf_.association_margin;
  const double reach = r + margin;
  const Eigen::Matrix3d Ppose = s.P.block<3, 3>(0, 0);
  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 2, 3> best_H = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Vector2d best_y = Eigen::Vector2d::Zero();
  for (const Vec2& l : landmarks_->landmarks()) {
    const double dx = l.x - px, dy = l.y - py;
    if (dx * dx + dy * dy > reach * reach) continue;
    const double hx = c * dx + sn * dy, hy = -sn * dx + c * dy;
    Eigen::Matrix<double, 2, 3> H;
    H << -c, -sn, hy, sn, -c, -hx;
    const Eigen::Vector2d y(z.x - hx, z.y - hy);
    const Eigen::Matrix2d S = H * Ppose * H.transpose() + Rz;
    const double q = y.dot(S.inverse() * y);
    if (q < best) best = q, best_H = H, best_y = y;
  }
  if (!(best < ekf_.gate)) return false;
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.block<2, 3>(0, 0) = best_H;
  joseph_update<2>(s.x, s.P, best_y, H, Rz);
  return true;
}

void PoseTwistEkf::update(State& s, const SensorFrame& frame) const {
  const double dt = std::max(0.0, to_seconds(frame.t - s.estimate.t));
  predict(s, dt);
  update_odometry(s, frame.odometry, dt);
  update_compass(s, frame.compass);
  s.accepted = s.rejected = 0;
  for (const Vec2& z : frame.landmarks) (update_landmark(s, z) ? s.accepted : s.rejected)++;
  s.estimate = {{{s.x(0), s.x(1)}, s.x(2)}, {{s.x(3), s.x(4)}, s.x(5)}, frame.t};
}

Covariance PoseTwistEkf::covariance(const State& s) const {
  Covariance cv;
  cv.xx = s.P(0, 0);
  cv.xy = s.P(0, 1);
  cv.yy = s.P(1, 1);
  cv.theta = s.P(2, 2);
  cv.xtheta = s.P(0, 2);
  cv.ytheta = s.P(1, 2);
  // v_field = R(theta) v: Jacobian by (theta, vx, vy).
  const double th = s.x(2), vx = s.x(3), vy = s.x(4);
  const double c = std::cos(th), sn = std::sin(th);
  Eigen::Matrix<double, 2, 3> J;
  J << -sn * vx - c * vy, c, -sn, c * vx - sn * vy, sn, c;
  Eigen::Matrix3d T;
  const int idx[3] = {2, 3, 4};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) T(i, k) = s.P(idx[i], idx[k]);
  const Eigen::Matrix2d V = J * T * J.transpose();
  cv.vxvx = V(0, 0);
  cv.vxvy = V(0, 1);
  cv.vyvy = V(1, 1);
  cv.omega = s.P(5, 5);
  return cv;
}

}  // namespace wmsim
