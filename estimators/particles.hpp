#pragma once
// Particle-filter building blocks shared by every filter: log-domain weights, low-variance
// resampling, weighted and circular means, and the AMCL w_slow / w_fast recovery (SPEC §4.1).
// Particles are stored as structures of arrays (one std::vector<double> per component).

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/estimator_params.hpp"
#include "core/geometry.hpp"
#include "core/rng.hpp"
#include "estimators/normal_sampler.hpp"

namespace wmsim {

// log(mean(exp(v[0..n)))), stable for any magnitudes; -infinity when n == 0.
double log_mean_exp(const double* v, std::size_t n);

// Normalized weights w (summing to one) from log-weights; returns the log of the mean of the
// unnormalized weights exp(log_w), which AMCL's recovery follows. Non-finite log-weights count as
// zero weight; if none is finite, the weights are uniform and -infinity is returned.
double normalize_log_weights(const double* log_w, std::size_t n, double* w);

// Low-variance (systematic) resampling (Thrun et al., Probabilistic Robotics, table 4.4): n indices
// into the weights w (summing to one), all from one offset u in [0, 1). Index i appears
// floor(n w_i) or ceil(n w_i) times (particle i owns [W_{i-1}, W_i) of the cumulative weights, so
// one of weight zero never), and the indices come out in increasing order.
void systematic_resample(const double* w, std::size_t n, double u, std::uint32_t* out);

// v[i] <- v[idx[i]] for every i, through tmp (which ends up holding the old v).
void gather(std::vector<double>& v, const std::vector<std::uint32_t>& idx, std::vector<double>& tmp);

// Weighted means; w == nullptr means equal weights.
double weighted_mean(const double* v, const double* w, std::size_t n);
// Direction of the mean unit vector of the angles (thesis §III.4.1).
double circular_mean(const double* theta, const double* w, std::size_t n);
// The same from the angles' cosines and sines.
double circular_mean(const double* cos_theta, const double* sin_theta, const double* w, std::size_t n);

// Effective sample size 1 / sum(w^2) of normalized weights.
double effective_sample_size(const double* w, std::size_t n);

// w_slow and w_fast of AMCL, kept as logarithms so that very small average weights do not
// underflow; -infinity before the first update.
struct RecoveryState {
  double log_w_slow = -1e308;
  double log_w_fast = -1e308;
  bool started = false;
};

// Moves w_slow and w_fast towards the average weight exp(log_w_avg) at their rates and returns the
// probability max(0, 1 - w_fast / w_slow) of replacing a particle by a random one.
double update_recovery(RecoveryState& s, const RecoveryParams& p, double log_w_avg);

// One pose + twist particle through dt seconds: the body-frame twist takes a white-noise
// acceleration step (standard deviations sv and sw, already scaled by sqrt(dt)), then the pose
// moves by holding the new twist for dt (SPEC §4, the exact twist integration of
// integrate_twist, with the heading's cosine c and sine s kept beside it so that each particle
// costs one sine and cosine of its heading per step). Returns the displacement, in the body frame
// at the start.
inline Pose2 propagate_pose_twist(double& x, double& y, double& theta, double& c, double& s, double& vx, double& vy,
                                  double& omega, double dt, double sv, double sw, Rng& rng) {
  vx += sv * standard_normal(rng);
  vy += sv * standard_normal(rng);
  omega += sw * standard_normal(rng);
  const Pose2 delta = twist_displacement({{vx, vy}, omega}, dt);
  x += c * delta.p.x - s * delta.p.y;
  y += s * delta.p.x + c * delta.p.y;
  theta = wrap_angle(theta + delta.theta);
  c = std::cos(theta);
  s = std::sin(theta);
  return delta;
}

// Working arrays of one filter, sized once, reused every update (no allocation per step).
struct ParticleScratch {
  std::vector<double> log_w, w, tmp, aux;
  std::vector<std::uint32_t> idx;
  void resize(std::size_t n) {
    log_w.resize(n);
    w.resize(n);
    tmp.resize(n);
    aux.resize(n);
    idx.resize(n);
  }
};

}  // namespace wmsim
