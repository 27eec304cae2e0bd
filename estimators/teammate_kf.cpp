#include "estimators/teammate_kf.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "base/assert.hpp"
#include "base/geometry.hpp"
#include "estimators/builtin_components.hpp"
#include "estimators/invariants.hpp"

namespace wmsim {

namespace {

BallKfParams motion_params(const TeammatePfParams& p) {
  BallKfParams k;
  k.process_noise = p.linear_acceleration_sigma * p.linear_acceleration_sigma;
  return k;
}

}  // namespace

Twist2 TeammateKf::State::twist() const {
  const Vec2 v = BallKf::velocity(motion);
  const double c = std::cos(heading(0)), s = std::sin(heading(0));
  return {{c * v.x + s * v.y, -s * v.x + c * v.y}, heading(1)};
}

TeammateKf::TeammateKf(const TeammatePfParams& p, const SensorModel& sensor_model, Vec2 bounds)
    : p_(p), sensor_model_(sensor_model), bounds_(bounds), motion_(motion_params(p)) {
  const double vxy = p.broadcast_sigma_xy * p.broadcast_sigma_xy, vv = p.broadcast_sigma_v * p.broadcast_sigma_v;
  broadcast_R_ = BallKf::Vector4(vxy, vv, vxy, vv).asDiagonal();
  broadcast_R_heading_ = Eigen::Vector2d(p.broadcast_sigma_theta * p.broadcast_sigma_theta,
                                         p.broadcast_sigma_omega * p.broadcast_sigma_omega)
                             .asDiagonal();
}

void TeammateKf::initialize(State& s, const Pose2& pose, const Twist2& twist, TimeNs t) const {
  const Vec2 v = velocity_in_field(twist, pose.theta);
  s.motion.x << pose.p.x, v.x, pose.p.y, v.y;
  s.motion.P = broadcast_R_;
  s.motion.t = t;
  s.motion.initialized = true;
  s.heading << wrap_angle(pose.theta), twist.omega;
  s.P_heading = broadcast_R_heading_;
}

bool TeammateKf::position_at(const State& s, TimeNs t, Vec2& p) const {
  if (!s.initialized()) return false;
  p = BallKf::position(s.motion) + std::max(0.0, to_seconds(t - s.t())) * BallKf::velocity(s.motion);
  return true;
}

void TeammateKf::predict(State& s, TimeNs t) const {
  const double dt = to_seconds(t - s.motion.t);
  motion_.predict(s.motion, t);
  if (dt <= 0.0) return;
  s.motion.x(0) = std::clamp(s.motion.x(0), -bounds_.x, bounds_.x);
  s.motion.x(2) = std::clamp(s.motion.x(2), -bounds_.y, bounds_.y);
  // The heading block moves as one axis of the motion block does (the top left corners of
  // BallKf::transition and BallKf::process_noise): F = (1, dt; 0, 1), term by term in the order
  // of the whole products, the zero terms kept, so the doubles are those of the products.
  const double q = p_.angular_acceleration_sigma * p_.angular_acceleration_sigma;
  const auto [qpp, qpv, qvv] = BallKf::noise_terms(q, dt);
  const Eigen::Vector2d h = s.heading;
  s.heading << h(0) + dt * h(1), 0.0 * h(0) + h(1);
  s.heading(0) = wrap_angle(s.heading(0));
  const Eigen::Matrix2d& C = s.P_heading;
  const double a00 = C(0, 0) + dt * C(1, 0), a01 = C(0, 1) + dt * C(1, 1);  // F P
  const double a10 = 0.0 * C(0, 0) + C(1, 0), a11 = 0.0 * C(0, 1) + C(1, 1);
  s.P_heading << a00 + a01 * dt + qpp, a00 * 0.0 + a01 + qpv, a10 + a11 * dt + qpv, a10 * 0.0 + a11 + qvv;
}

TeammateKf::Prepared TeammateKf::prepare(const Measurement& m) const {
  Prepared p;
  p.m = m;
  if (m.kind == Measurement::Kind::broadcast)
    p.velocity_in_field = velocity_in_field(m.twist, m.pose.theta);
  else
    p.in_field = builtin::vision_sighting(sensor_model_, m.pose, m.in_observer, p_.observer_variance);
  return p;
}

void TeammateKf::apply(State& s, const Prepared& prepared, TimeNs t) const {
  using Kind = Measurement::Kind;
  const Measurement& m = prepared.m;
  if (!s.initialized()) {
    if (m.kind == Kind::broadcast) initialize(s, m.pose, m.twist, t);
    return;
  }
  predict(s, t);
  if (m.kind == Kind::sighting) {
    const BallKf::VisionMeasurement& z = prepared.in_field;
    // A sighting as unlikely as a restarting broadcast is an outlier (a misread or misassigned
    // robot): a Kalman update would follow it all the way, so it is left out.
    const Eigen::Vector2d nu(z.position_in_field.x - s.motion.x(0), z.position_in_field.y - s.motion.x(2));
    Eigen::Matrix2d S;
    S << s.motion.P(0, 0), s.motion.P(0, 2), s.motion.P(2, 0), s.motion.P(2, 2);
    S += z.R;
    if (!(-0.5 * nu.dot(S.inverse() * nu) >= p_.restart_log_likelihood)) return;
    motion_.update(s.motion, z.position_in_field, z.R);
    return;
  }
  // A broadcast measures every component: H = I in both blocks.
  const Vec2 v = prepared.velocity_in_field;
  const BallKf::Matrix4& R = broadcast_R_;
  const BallKf::Vector4 nu = BallKf::Vector4(m.pose.p.x, v.x, m.pose.p.y, v.y) - s.motion.x;
  const BallKf::Matrix4 S = s.motion.P + R;
  const BallKf::Matrix4 S_inv = S.inverse();
  const Eigen::Matrix2d& R_h = broadcast_R_heading_;
  const Eigen::Vector2d nu_h(wrap_angle(m.pose.theta - s.heading(0)), m.twist.omega - s.heading(1));
  const Eigen::Matrix2d S_h = s.P_heading + R_h;
  const Eigen::Matrix2d S_h_inv = S_h.inverse();
  const double d2 = nu.dot(S_inv * nu) + nu_h.dot(S_h_inv * nu_h);
  // The broadcast is far from the estimate: start again from it.
  if (!(-0.5 * d2 >= p_.restart_log_likelihood)) {
    initialize(s, m.pose, m.twist, t);
    return;
  }
  // Joseph form in both blocks (K = P S^-1; I - K is the complement).
  const BallKf::Matrix4 K = s.motion.P * S_inv;
  const BallKf::Matrix4 IK = BallKf::Matrix4::Identity() - K;
  s.motion.x += K * nu;
  s.motion.P = IK * s.motion.P * IK.transpose() + K * R * K.transpose();
  const Eigen::Matrix2d K_h = s.P_heading * S_h_inv;
  const Eigen::Matrix2d IK_h = Eigen::Matrix2d::Identity() - K_h;
  s.heading += K_h * nu_h;
  s.heading(0) = wrap_angle(s.heading(0));
  s.P_heading = IK_h * s.P_heading * IK_h.transpose() + K_h * R_h * K_h.transpose();
  WMSIM_ASSERT(is_covariance(s.motion.P), "TeammateKf::apply: the motion covariance is no longer one");
}

Covariance TeammateKf::covariance(const State& s) {
  Covariance c;
  c.xx = s.motion.P(0, 0);
  c.xy = s.motion.P(0, 2);
  c.yy = s.motion.P(2, 2);
  c.vxvx = s.motion.P(1, 1);
  c.vxvy = s.motion.P(1, 3);
  c.vyvy = s.motion.P(3, 3);
  c.theta = s.P_heading(0, 0);
  c.omega = s.P_heading(1, 1);
  return c;
}

}  // namespace wmsim
