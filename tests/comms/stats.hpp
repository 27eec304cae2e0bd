#pragma once
// Small statistics shared by the comms tests. Bounds are 5 sigma unless said otherwise, so that
// a correct model fails a check by chance with probability below about 1e-6.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace wmsim::test {

inline constexpr double kSigmas = 5.0;

// Kolmogorov's asymptotic critical value: P(sqrt(n) D_n > c) ~ 2 exp(-2 c^2) = 1e-6.
inline double ks_critical(std::size_t n) {
  return std::sqrt(0.5 * std::log(2.0 / 1e-6)) / std::sqrt(static_cast<double>(n));
}

// One-sample Kolmogorov-Smirnov statistic D_n of `xs` (sorted in place) against `cdf`.
inline double ks_statistic(std::vector<double>& xs, const std::function<double(double)>& cdf) {
  std::sort(xs.begin(), xs.end());
  const double n = static_cast<double>(xs.size());
  double d = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double f = cdf(xs[i]);
    d = std::max({d, (static_cast<double>(i) + 1.0) / n - f, f - static_cast<double>(i) / n});
  }
  return d;
}

struct Moments {
  double mean = 0.0;
  double variance = 0.0;  ///< unbiased
  double min = 0.0;
};

inline Moments moments(const std::vector<double>& xs) {
  Moments m;
  m.min = xs.empty() ? 0.0 : *std::min_element(xs.begin(), xs.end());
  for (double x : xs) m.mean += x;
  m.mean /= static_cast<double>(xs.size());
  for (double x : xs) m.variance += (x - m.mean) * (x - m.mean);
  m.variance /= static_cast<double>(xs.size()) - 1.0;
  return m;
}

// 5-sigma half-widths for the sample mean and the sample variance of n draws of a law with
// variance `var` and excess kurtosis `kurtosis_excess`: Var(s^2) = var^2 (2 / (n - 1) + kurt / n).
inline double mean_bound(double var, std::size_t n) { return kSigmas * std::sqrt(var / static_cast<double>(n)); }
inline double variance_bound(double var, double kurtosis_excess, std::size_t n) {
  const double nd = static_cast<double>(n);
  return kSigmas * var * std::sqrt(2.0 / (nd - 1.0) + kurtosis_excess / nd);
}
inline double proportion_bound(double p, std::size_t n) {
  return kSigmas * std::sqrt(p * (1.0 - p) / static_cast<double>(n));
}

}  // namespace wmsim::test
