#include "estimators/pose_twist_pf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wmsim {

PoseTwistPf::PoseTwistPf(const PoseTwistPfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks,
                         Vec2 bounds)
    : p_(p), sensor_model_(sensor_model), landmarks_(&landmarks), bounds_(bounds) {
  scratch_.resize(static_cast<std::size_t>(p.particles));
}

void PoseTwistPf::initialize(State& s, const Pose2& pose, TimeNs t, Rng& rng) const {
  const std::size_t n = static_cast<std::size_t>(p_.particles);
  for (auto* v : {&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    draw_pose(s, i, rng, pose, p_.initial_sigma_xy, p_.initial_sigma_theta);
    draw_twist(s, i, rng, Twist2{}, p_.initial_sigma_v, p_.initial_sigma_omega);
  }
  s.recovery = {};
  s.estimate = {pose, {}, t};
  s.initialized = true;
}

void PoseTwistPf::update(State& s, const SensorFrame& frame, Rng& rng) {
  const std::size_t n = s.x.size();
  const double dt = std::max(0.0, to_seconds(frame.t - s.estimate.t));
  const double sv = p_.linear_acceleration_sigma * std::sqrt(dt);
  const double sw = p_.angular_acceleration_sigma * std::sqrt(dt);
  const OdometryVariance odo_var = sensor_model_.odometry_variance(frame.odometry);
  frame_.observe(*landmarks_, frame.landmarks);
  double* log_w = scratch_.log_w.data();

  // Motion: perturb the twist, then hold it for dt; the displacements are kept for the odometry.
  double* dx = scratch_.spare[0].data();
  double* dy = scratch_.spare[1].data();
  double* dth = scratch_.spare[2].data();
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2 delta = propagate_pose_twist(s.x[i], s.y[i], s.theta[i], s.cos_theta[i], s.sin_theta[i], s.vx[i],
                                             s.vy[i], s.omega[i], dt, sv, sw, rng);
    dx[i] = delta.p.x;
    dy[i] = delta.p.y;
    dth[i] = delta.theta;
  }
  // Measurement: landmarks and compass at the new pose, odometry against the displacement.
  weigh_cloud(frame_, s, n, bounds_, p_.alpha, log_w, scratch_.aux.data(), [&](std::size_t i, double ln) {
    const double ln_compass = sensor_model_.compass_log_likelihood(s.theta[i], frame.compass);
    const double ln_odometry = sensor_model_.odometry_log_likelihood({{dx[i], dy[i]}, dth[i]}, frame.odometry, odo_var);
    return ln + p_.beta * ln_compass + p_.gamma * ln_odometry;
  });
  double* w = scratch_.w.data();
  normalize_log_weights(log_w, n, w);

  // One pass for all the means; the heading's is the direction of the mean unit vector.
  const auto m = weighted_means<7>(
      {s.x.data(), s.y.data(), s.cos_theta.data(), s.sin_theta.data(), s.vx.data(), s.vy.data(), s.omega.data()}, w, n);
  const Pose2 mean_pose{{m[0], m[1]}, std::atan2(m[3], m[2])};
  const Twist2 mean_twist{{m[4], m[5]}, m[6]};
  s.estimate = {mean_pose, mean_twist, frame.t};

  // Recovery follows the average landmark factor alone: it is what reveals a wrong position, and
  // its scale does not change with speed the way the odometry factor's does. No landmark seen:
  // nothing to follow.
  const double prob = frame_.observation_count() > 0
                          ? update_recovery(s.recovery, p_.recovery, log_mean_exp(scratch_.aux.data(), n))
                          : 0.0;
  systematic_resample(w, n, rng.uniform(), scratch_.idx.data());
  scratch_.gather<8>({&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega});
  inject_recovery(s, n, rng, prob, p_.recovery, mean_pose, mean_twist);
}

}  // namespace wmsim
