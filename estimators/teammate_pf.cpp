#include "estimators/teammate_pf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wmsim {

TeammatePf::TeammatePf(const TeammatePfParams& p, const SensorModel& sensor_model, Vec2 bounds)
    : p_(p), sensor_model_(sensor_model), bounds_(bounds) {
  scratch_.resize(static_cast<std::size_t>(p.particles));
}

void TeammatePf::initialize(State& s, const Pose2& pose, const Twist2& twist, TimeNs t, Rng& rng) const {
  const std::size_t n = static_cast<std::size_t>(p_.particles);
  for (auto* v : {&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    draw_pose(s, i, rng, pose, p_.broadcast_sigma_xy, p_.broadcast_sigma_theta);
    draw_twist(s, i, rng, twist, p_.broadcast_sigma_v, p_.broadcast_sigma_omega);
  }
  s.recovery = {};
  s.pose = pose;
  s.twist = twist;
  s.t = t;
  s.initialized = true;
}

void TeammatePf::predict(State& s, TimeNs t, Rng& rng) const {
  const double dt = to_seconds(t - s.t);
  s.t = t;
  if (dt <= 0.0 || !s.initialized) return;
  const double sv = p_.linear_acceleration_sigma * std::sqrt(dt);
  const double sw = p_.angular_acceleration_sigma * std::sqrt(dt);
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    propagate_pose_twist(s.x[i], s.y[i], s.theta[i], s.cos_theta[i], s.sin_theta[i], s.vx[i], s.vy[i], s.omega[i], dt,
                         sv, sw, rng);
    s.x[i] = std::clamp(s.x[i], -bounds_.x, bounds_.x);
    s.y[i] = std::clamp(s.y[i], -bounds_.y, bounds_.y);
  }
}

void TeammatePf::apply(State& s, const Measurement& m, TimeNs t, Rng& rng) {
  using Kind = Measurement::Kind;
  if (!s.initialized) {
    if (m.kind == Kind::broadcast) initialize(s, m.pose, m.twist, t, rng);
    return;
  }
  predict(s, t, rng);
  const std::size_t n = s.x.size();
  double* log_w = scratch_.log_w.data();
  double best = -std::numeric_limits<double>::infinity();
  if (m.kind == Kind::broadcast) {
    const double ip = 1.0 / (p_.broadcast_sigma_xy * p_.broadcast_sigma_xy);
    const double ith = 1.0 / (p_.broadcast_sigma_theta * p_.broadcast_sigma_theta);
    const double iv = 1.0 / (p_.broadcast_sigma_v * p_.broadcast_sigma_v);
    const double iw = 1.0 / (p_.broadcast_sigma_omega * p_.broadcast_sigma_omega);
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = s.x[i] - m.pose.p.x, dy = s.y[i] - m.pose.p.y;
      const double dth = wrap_angle(s.theta[i] - m.pose.theta);
      const double dvx = s.vx[i] - m.twist.v.x, dvy = s.vy[i] - m.twist.v.y;
      const double dw = s.omega[i] - m.twist.omega;
      log_w[i] = -0.5 * ((dx * dx + dy * dy) * ip + dth * dth * ith + (dvx * dvx + dvy * dvy) * iv + dw * dw * iw);
      best = std::max(best, log_w[i]);
    }
    // The broadcast is far from every particle: start again from it.
    if (best < p_.restart_log_likelihood) {
      const RecoveryState kept = s.recovery;
      initialize(s, m.pose, m.twist, t, rng);
      s.recovery = kept;
      return;
    }
  } else {
    const double c = std::cos(m.pose.theta), sn = std::sin(m.pose.theta);
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = s.x[i] - m.pose.p.x, dy = s.y[i] - m.pose.p.y;
      const Vec2 rel{c * dx + sn * dy, -sn * dx + c * dy};
      log_w[i] = sensor_model_.vision_log_likelihood(rel, m.in_observer, p_.observer_variance);
    }
  }
  double* w = scratch_.w.data();
  const double log_w_avg = normalize_log_weights(log_w, n, w);
  // One pass for all the means; the heading's is the direction of the mean unit vector.
  const auto mean = weighted_means<7>(
      {s.x.data(), s.y.data(), s.cos_theta.data(), s.sin_theta.data(), s.vx.data(), s.vy.data(), s.omega.data()}, w, n);
  s.pose = {{mean[0], mean[1]}, std::atan2(mean[3], mean[2])};
  s.twist = {{mean[4], mean[5]}, mean[6]};
  // Recovery follows the broadcasts only: they are the measurements of the whole state.
  const double prob = m.kind == Kind::broadcast ? update_recovery(s.recovery, p_.recovery, log_w_avg) : 0.0;
  systematic_resample(w, n, rng.uniform(), scratch_.idx.data());
  scratch_.gather<8>({&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega});
  inject_recovery(s, n, rng, prob, p_.recovery, s.pose, s.twist);
}

}  // namespace wmsim
