#include "estimators/pose_pf.hpp"

#include <cmath>
#include <limits>

namespace wmsim {

PosePf::PosePf(const PosePfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks, Vec2 bounds)
    : p_(p), sensor_model_(sensor_model), landmarks_(&landmarks), bounds_(bounds) {
  scratch_.resize(static_cast<std::size_t>(p.particles));
}

void PosePf::initialize(State& s, const Pose2& pose, TimeNs t, Rng& rng) const {
  const std::size_t n = static_cast<std::size_t>(p_.particles);
  for (auto* v : {&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    draw_pose(s, i, rng, pose, p_.initial_sigma_xy, p_.initial_sigma_theta);
  }
  s.recovery = {};
  s.estimate = {pose, {}, t};
  s.initialized = true;
}

void PosePf::update(State& s, const SensorFrame& frame, Rng& rng) {
  const std::size_t n = s.x.size();
  const double dt = to_seconds(frame.t - s.estimate.t);

  // Motion: a displacement sampled around the odometry reading, composed onto each particle.
  const OdometryVariance var = sensor_model_.odometry_variance(frame.odometry);
  const double sxy = std::sqrt(var.xy * p_.motion_noise_scale);
  const double sth = std::sqrt(var.theta * p_.motion_noise_scale);
  const Pose2& odo = frame.odometry;
  frame_.observe(*landmarks_, frame.landmarks);
  double* log_w = scratch_.log_w.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = odo.p.x + sxy * standard_normal(rng);
    const double dy = odo.p.y + sxy * standard_normal(rng);
    const double dth = odo.theta + sth * standard_normal(rng);
    const double c0 = s.cos_theta[i], s0 = s.sin_theta[i];
    s.x[i] += c0 * dx - s0 * dy;
    s.y[i] += s0 * dx + c0 * dy;
    s.theta[i] = wrap_angle(s.theta[i] + dth);
    // The kept cosine and sine turned by dth: no trigonometry of the heading (particles.hpp).
    double sinc, versinc;
    sinc_versinc(dth, sinc, versinc);
    turn_heading(s.cos_theta[i], s.sin_theta[i], dth, sinc, versinc);
  }
  // Measurement (algorithm III.1): landmarks and compass at the new pose.
  weigh_cloud(frame_, s, n, bounds_, p_.alpha, log_w, scratch_.aux.data(), [&](std::size_t i, double ln) {
    return ln + p_.beta * sensor_model_.compass_log_likelihood(s.theta[i], frame.compass);
  });
  double* w = scratch_.w.data();
  normalize_log_weights(log_w, n, w);

  // Estimate, and its twist from the previous estimate.
  const Pose2 mean{{weighted_mean(s.x.data(), w, n), weighted_mean(s.y.data(), w, n)},
                   circular_mean(s.cos_theta.data(), s.sin_theta.data(), w, n)};
  if (dt > 0.0) s.estimate.twist = twist_from_displacement(between(s.estimate.pose, mean), dt);
  s.estimate.pose = mean;
  s.estimate.t = frame.t;

  // Low-variance resampling, then AMCL recovery around the mean pose. Recovery follows the
  // average landmark factor alone, as in the pose + twist filter: it is what reveals a wrong
  // position. No landmark seen: nothing to follow.
  const double prob = frame_.observation_count() > 0
                          ? update_recovery(s.recovery, p_.recovery, log_mean_exp(scratch_.aux.data(), n))
                          : 0.0;
  systematic_resample(w, n, rng.uniform(), scratch_.idx.data());
  scratch_.gather<5>({&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta});
  inject_recovery(s, n, rng, prob, p_.recovery, mean);
}

}  // namespace wmsim
