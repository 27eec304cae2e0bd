#pragma once
// Particle-filter building blocks shared by every filter: log-domain weights, low-variance
// resampling, weighted and circular means, and the AMCL w_slow / w_fast recovery (docs/thesis.md §4.1).
// Particles are stored as structures of arrays (one std::vector<double> per component).

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "base/rng.hpp"
#include "estimators/normal_sampler.hpp"

namespace wmsim {

// exp(x) for x <= 0, as weights need it: 0 at -700 and below (e^-700 is 1e-304) and for NaN; otherwise
// 2^k e^r with |r| <= ln 2 / 2 and a degree-11 Taylor polynomial, relative error below 1e-14 (measured
// 9e-15 over [-700, 0]), at a fraction of the library's cost and inlined. Written without a
// branch (the out-of-range case is a select), so that loops over a cloud's weights vectorize.
inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.4426950408889634, kLn2Hi = 0.693147180369123816490, kLn2Lo = 1.90821492927058770002e-10;
  const bool in_range = x > -700.0;  // false for NaN
  const double xc = in_range ? x : 0.0;
  // Round to nearest by the 1.5 * 2^52 shift, which leaves k in the low bits of t; k lies in
  // [-1010, 0], so 2^k is a normal double, built from k's bits directly.
  constexpr double kShift = 6755399441055744.0;
  const double t = xc * kLog2e + kShift;
  const double kd = t - kShift;
  const double r = (xc - kd * kLn2Hi) - kd * kLn2Lo;
  double p = 1.0 / 39916800;
  p = p * r + 1.0 / 3628800;
  p = p * r + 1.0 / 362880;
  p = p * r + 1.0 / 40320;
  p = p * r + 1.0 / 5040;
  p = p * r + 1.0 / 720;
  p = p * r + 1.0 / 120;
  p = p * r + 1.0 / 24;
  p = p * r + 1.0 / 6;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const double scale = std::bit_cast<double>((std::bit_cast<std::uint64_t>(t) + 1023) << 52);
  const double y = p * scale;  // computed in every case: a pure select below lets loops vectorize
  return in_range ? y : 0.0;
}

// The sum of exp_nonpositive(v[i] - m) over i < n, added in index order: the exponentials are
// taken eight at a time (a loop that vectorizes), the additions stay in sequence.
inline double sum_exp_nonpositive(const double* v, std::size_t n, double m) {
  double s = 0.0, e[8];
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (std::size_t k = 0; k < 8; ++k) e[k] = exp_nonpositive(v[i + k] - m);
    for (std::size_t k = 0; k < 8; ++k) s += e[k];
  }
  for (; i < n; ++i) s += exp_nonpositive(v[i] - m);
  return s;
}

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

// Weighted means; w == nullptr means equal weights.
double weighted_mean(const double* v, const double* w, std::size_t n);
// The weighted means of K arrays in one pass over the weights (w != nullptr).
template <std::size_t K>
std::array<double, K> weighted_means(const std::array<const double*, K>& v, const double* w, std::size_t n) {
  std::array<double, K> s{};
  double ws = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < K; ++k) s[k] += w[i] * v[k][i];
    ws += w[i];
  }
  for (double& x : s) x = n ? x / ws : 0.0;
  return s;
}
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

// sin(phi) / phi and (1 - cos phi) / phi (1 and 0 at phi = 0), by their Taylor series where
// |phi| <= 0.5 (a particle's turn in one step almost always is; the truncation error there is
// below 1e-19, far below rounding), by the library otherwise. The series need no division and
// are free of the cancellation in 1 - cos phi.
inline void sinc_versinc(double phi, double& sinc, double& versinc) {
  if (std::abs(phi) > 0.5) {
    const double h = std::sin(0.5 * phi);
    sinc = std::sin(phi) / phi;
    versinc = 2.0 * h * h / phi;
    return;
  }
  const double p2 = phi * phi;
  // sum (-1)^k phi^(2k) / (2k+1)! and sum (-1)^k phi^(2k+1) / (2k+2)!, k < 8.
  sinc = 1.0 + p2 * (-1.0 / 6 +
                     p2 * (1.0 / 120 +
                           p2 * (-1.0 / 5040 +
                                 p2 * (1.0 / 362880 + p2 * (-1.0 / 39916800 +
                                                            p2 * (1.0 / 6227020800 + p2 * (-1.0 / 1307674368000)))))));
  versinc =
      phi *
      (0.5 + p2 * (-1.0 / 24 +
                   p2 * (1.0 / 720 +
                         p2 * (-1.0 / 40320 +
                               p2 * (1.0 / 3628800 + p2 * (-1.0 / 479001600 + p2 * (1.0 / 87178291200 +
                                                                                    p2 * (-1.0 / 20922789888000))))))));
}

// Turns a heading's kept cosine c and sine s by phi (the sine and cosine of the sum, from
// sinc_versinc), renormalized so that rounding cannot let (c, s) drift off the unit circle over
// many steps (a first-order correction: the norm is 1 to within 1e-15 before it).
inline void turn_heading(double& c, double& s, double phi, double sinc, double versinc) {
  const double sin_phi = phi * sinc, cos_phi = 1.0 - phi * versinc;
  const double c_new = c * cos_phi - s * sin_phi, s_new = s * cos_phi + c * sin_phi;
  const double k = 1.5 - 0.5 * (c_new * c_new + s_new * s_new);
  c = c_new * k;
  s = s_new * k;
}

// One pose + twist particle through dt seconds: the body-frame twist takes a white-noise
// acceleration step (standard deviations sv and sw, already scaled by sqrt(dt)), then the pose
// moves by holding the new twist for dt (docs/thesis.md §4, the exact twist integration of
// integrate_twist). The heading's cosine c and sine s are kept beside it and turned by the same
// angle, so a step costs two short polynomials of the small turn and no trigonometry of the
// heading. Returns the displacement, in the body frame at the start.
inline Pose2 propagate_pose_twist(double& x, double& y, double& theta, double& c, double& s, double& vx, double& vy,
                                  double& omega, double dt, double sv, double sw, Rng& rng) {
  vx += sv * standard_normal(rng);
  vy += sv * standard_normal(rng);
  omega += sw * standard_normal(rng);
  const double phi = omega * dt;
  double sinc, versinc;
  sinc_versinc(phi, sinc, versinc);
  // (sin phi) / omega and (1 - cos phi) / omega, as twist_displacement.
  const double a = dt * sinc, b = dt * versinc;
  const Pose2 delta{{vx * a - vy * b, vx * b + vy * a}, phi};
  x += c * delta.p.x - s * delta.p.y;
  y += s * delta.p.x + c * delta.p.y;
  theta = wrap_angle(theta + phi);
  turn_heading(c, s, phi, sinc, versinc);
  return delta;
}

// Working arrays of one filter, sized once, reused every update (no allocation per step).
struct ParticleScratch {
  static constexpr std::size_t kMaxArrays = 8;  ///< the most arrays a cloud has (pose + twist + heading's cos, sin)
  std::vector<double> log_w, w, aux;
  std::vector<std::uint32_t> idx;
  std::array<std::vector<double>, kMaxArrays> spare;  ///< what gather() swaps the cloud's arrays with
  void resize(std::size_t n) {
    log_w.resize(n);
    w.resize(n);
    aux.resize(n);
    idx.resize(n);
    for (auto& v : spare) v.resize(n);
  }

  // Resampling's copy: every array v of the cloud becomes v[idx[i]] at i, in one pass over the
  // indices. The new arrays are written into `spare` and swapped in, so nothing is allocated and
  // the old arrays become the spares. Arrays must have idx.size() elements.
  template <std::size_t K>
  void gather(const std::array<std::vector<double>*, K>& cloud) {
    static_assert(K <= kMaxArrays);
    const std::size_t n = idx.size();
    std::array<const double*, K> from;
    std::array<double*, K> to;
    for (std::size_t k = 0; k < K; ++k) {
      from[k] = cloud[k]->data();
      to[k] = spare[k].data();
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t j = idx[i];
      for (std::size_t k = 0; k < K; ++k) to[k][i] = from[k][j];
    }
    for (std::size_t k = 0; k < K; ++k) cloud[k]->swap(spare[k]);
  }
};

// Particle i of a structure-of-arrays cloud drawn around a pose (x, y, then heading, with its
// cosine and sine kept) and, for clouds that carry one, around a twist (vx, vy, then omega).
// The draw order is part of every run's output: keep it.
template <class Cloud>
void draw_pose(Cloud& s, std::size_t i, Rng& rng, const Pose2& mean, double sigma_xy, double sigma_theta) {
  s.x[i] = gaussian(rng, mean.p.x, sigma_xy);
  s.y[i] = gaussian(rng, mean.p.y, sigma_xy);
  s.theta[i] = wrap_angle(gaussian(rng, mean.theta, sigma_theta));
  s.cos_theta[i] = std::cos(s.theta[i]);
  s.sin_theta[i] = std::sin(s.theta[i]);
}
template <class Cloud>
void draw_twist(Cloud& s, std::size_t i, Rng& rng, const Twist2& mean, double sigma_v, double sigma_omega) {
  s.vx[i] = gaussian(rng, mean.v.x, sigma_v);
  s.vy[i] = gaussian(rng, mean.v.y, sigma_v);
  s.omega[i] = gaussian(rng, mean.omega, sigma_omega);
}

// AMCL recovery after resampling: each of the cloud's n particles is, with probability `prob`,
// replaced by one drawn around `pose` (and around `twist`, for clouds that carry one) with the
// recovery spreads. Particle by particle, the coin and then the draws: the order is part of
// every run's output.
template <class Cloud>
void inject_recovery(Cloud& s, std::size_t n, Rng& rng, double prob, const RecoveryParams& r, Pose2 pose,
                     Twist2 twist = {}) {
  if (!(prob > 0.0)) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (!rng.bernoulli(prob)) continue;
    draw_pose(s, i, rng, pose, r.sigma_xy, r.sigma_theta);
    if constexpr (requires { s.omega; }) draw_twist(s, i, rng, twist, r.sigma_v, r.sigma_omega);
  }
}

}  // namespace wmsim
