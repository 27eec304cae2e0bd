#include "estimators/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/assert.hpp"

namespace wmsim {

double log_mean_exp(const double* v, std::size_t n) {
  if (n == 0) return -std::numeric_limits<double>::infinity();
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, v[i]);
  if (!std::isfinite(m)) return m;
  return m + std::log(sum_exp_nonpositive(v, n, m) / static_cast<double>(n));
}

double normalize_log_weights(const double* log_w, std::size_t n, double* w) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The largest finite log-weight, in four independent lanes (a maximum does not depend on the
  // order in which it is taken).
  double lane[4] = {-kInf, -kInf, -kInf, -kInf};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (std::size_t k = 0; k < 4; ++k) {
      const double v = log_w[i + k];
      lane[k] = v > lane[k] && v < kInf ? v : lane[k];
    }
  }
  for (; i < n; ++i) lane[0] = log_w[i] > lane[0] && log_w[i] < kInf ? log_w[i] : lane[0];
  const double m = std::max(std::max(lane[0], lane[1]), std::max(lane[2], lane[3]));
  if (!std::isfinite(m)) {
    for (std::size_t j = 0; j < n; ++j) w[j] = 1.0 / static_cast<double>(n);
    return -kInf;
  }
  // exp_nonpositive gives 0 for -infinity and NaN; +infinity is the one other non-finite value.
  for (std::size_t j = 0; j < n; ++j) {
    const double e = exp_nonpositive(log_w[j] - m);
    w[j] = log_w[j] < kInf ? e : 0.0;
  }
  double s = 0.0;
  for (std::size_t j = 0; j < n; ++j) s += w[j];
  // The largest weight is exp(0) = 1 before normalizing, so the sum is at least 1.
  WMSIM_ASSERT(s >= 1.0 && std::isfinite(s), "normalize_log_weights: the weights do not sum to a finite total >= 1");
  const double inv = 1.0 / s;
  for (std::size_t j = 0; j < n; ++j) w[j] *= inv;
  return m + std::log(s / static_cast<double>(n));
}

void systematic_resample(const double* w, std::size_t n, double u, std::uint32_t* out) {
  if (n == 0) return;
  // Branch-free form of the usual two-pointer walk (whose data-dependent branch mispredicts about
  // once per particle): target m = (u + m) / n goes to the first particle whose cumulative weight
  // W_i exceeds it, i.e. out[m] = #{i : W_i <= target m}. Particle i has k_i = ceil(n W_i - u)
  // targets below W_i, so counting the k_i at out[k_i] and summing the counts gives out[].
  const double nd = static_cast<double>(n);
  for (std::size_t m = 0; m < n; ++m) out[m] = 0;
  double cum = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    cum += w[i];
    const double x = std::min(cum * nd - u, nd);
    const double fl = static_cast<double>(static_cast<std::int64_t>(x));
    std::int64_t k = static_cast<std::int64_t>(fl) + (fl < x ? 1 : 0);  // ceil(x), x > -1
    k = k < 0 ? 0 : k;
    // Rounding can leave the sum just short of 1: the last particle takes whatever is left.
    if (k < static_cast<std::int64_t>(n)) ++out[k];
  }
  std::uint32_t run = 0;
  for (std::size_t m = 0; m < n; ++m) {
    run += out[m];
    out[m] = run;
  }
}

double weighted_mean(const double* v, const double* w, std::size_t n) {
  if (n == 0) return 0.0;
  double s = 0.0;
  if (w == nullptr) {
    for (std::size_t i = 0; i < n; ++i) s += v[i];
    return s / static_cast<double>(n);
  }
  double ws = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s += w[i] * v[i];
    ws += w[i];
  }
  return s / ws;
}

double circular_mean(const double* theta, const double* w, std::size_t n) {
  double c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w ? w[i] : 1.0;
    c += wi * std::cos(theta[i]);
    s += wi * std::sin(theta[i]);
  }
  return std::atan2(s, c);
}

double circular_mean(const double* cos_theta, const double* sin_theta, const double* w, std::size_t n) {
  double c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w ? w[i] : 1.0;
    c += wi * cos_theta[i];
    s += wi * sin_theta[i];
  }
  return std::atan2(s, c);
}

double effective_sample_size(const double* w, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += w[i] * w[i];
  return s > 0.0 ? 1.0 / s : 0.0;
}

namespace {
// log((1 - a) e^x + a e^y), 0 < a <= 1.
double log_blend(double x, double y, double a) {
  if (a >= 1.0) return y;
  const double lx = std::log1p(-a) + x, ly = std::log(a) + y;
  const double m = std::max(lx, ly);
  return m + std::log(std::exp(lx - m) + std::exp(ly - m));
}
}  // namespace

double update_recovery(RecoveryState& s, const RecoveryParams& p, double log_w_avg) {
  if (p.slow_rate <= 0.0 || p.fast_rate <= 0.0) return 0.0;  // recovery off
  if (!(log_w_avg > -1e300)) {
    // Every weight was zero: the average is zero, so both decay.
    if (!s.started) return 0.0;
    s.log_w_slow += p.slow_rate < 1.0 ? std::log1p(-p.slow_rate) : -1e300;
    s.log_w_fast += p.fast_rate < 1.0 ? std::log1p(-p.fast_rate) : -1e300;
  } else if (!s.started) {
    // Thrun et al. start both at zero: after the first update they are rate * w_avg.
    s.log_w_slow = std::log(p.slow_rate) + log_w_avg;
    s.log_w_fast = std::log(p.fast_rate) + log_w_avg;
    s.started = true;
  } else {
    s.log_w_slow = log_blend(s.log_w_slow, log_w_avg, p.slow_rate);
    s.log_w_fast = log_blend(s.log_w_fast, log_w_avg, p.fast_rate);
  }
  s.log_w_slow = std::max(s.log_w_slow, -1e300);
  s.log_w_fast = std::max(s.log_w_fast, -1e300);
  return std::min(p.max_probability, std::max(0.0, 1.0 - std::exp(std::min(0.0, s.log_w_fast - s.log_w_slow))));
}

}  // namespace wmsim
