#include "eval/statistics.hpp"

#include <boost/math/distributions/binomial.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wmsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median_of(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  return quantile_sorted(v, 0.5);
}

Summary summarize_sorted(std::span<const double> sorted, double mean) {
  Summary s;
  s.n = sorted.size();
  if (s.n == 0) {
    s.min = s.q1 = s.median = s.q3 = s.max = s.mean = kNaN;
    return s;
  }
  s.min = sorted.front();
  s.q1 = quantile_sorted(sorted, 0.25);
  s.median = quantile_sorted(sorted, 0.5);
  s.q3 = quantile_sorted(sorted, 0.75);
  s.max = sorted.back();
  // Rounding can put the mean of equal samples an ulp outside them.
  s.mean = std::clamp(mean, s.min, s.max);
  return s;
}

template <class T>
double neumaier_mean(std::span<const T> xs) {
  double sum = 0.0, c = 0.0;
  for (T xf : xs) {
    const double x = static_cast<double>(xf);
    const double t = sum + x;
    c += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  return (sum + c) / static_cast<double>(xs.size());
}

// The summary reads only some order statistics (summarize_sorted and quantile_sorted): the
// first and the last, and the two around each quartile. They are selected in ascending order, each
// nth_element working on what lies above the one before, so each of those positions holds exactly
// what a full sort would put there; the rest is left unsorted.
template <class T>
Summary summarize_any(std::span<const T> samples) {
  std::vector<double> v(samples.begin(), samples.end());
  const std::size_t n = v.size();
  if (n == 0) return summarize_sorted(v, kNaN);
  std::array<std::size_t, 8> at{};
  std::size_t k = 0;
  at[k++] = 0;
  at[k++] = n - 1;
  for (const double p : {0.25, 0.5, 0.75}) {
    const auto lo = static_cast<std::size_t>(std::floor(static_cast<double>(n - 1) * p));
    at[k++] = lo;
    if (lo + 1 < n) at[k++] = lo + 1;
  }
  std::sort(at.begin(), at.begin() + static_cast<std::ptrdiff_t>(k));
  auto first = v.begin();
  for (std::size_t i = 0; i < k; ++i) {
    if (i > 0 && at[i] == at[i - 1]) continue;
    const auto nth = v.begin() + static_cast<std::ptrdiff_t>(at[i]);
    std::nth_element(first, nth, v.end());
    first = nth + 1;
  }
  return summarize_sorted(v, neumaier_mean(samples));
}

// The percentile interval of bootstrap replicates.
Interval percentile_interval(std::vector<double>& reps, double estimate, double confidence) {
  std::sort(reps.begin(), reps.end());
  const double alpha = 0.5 * (1.0 - confidence);
  return {estimate, quantile_sorted(reps, alpha), quantile_sorted(reps, 1.0 - alpha), confidence, true};
}

void resample(std::span<const double> from, std::vector<double>& to, Rng& rng) {
  to.resize(from.size());
  for (auto& x : to) x = from[rng.below(from.size())];
}

void check_bootstrap(const BootstrapParams& p) {
  if (p.resamples < 1 || !(p.confidence > 0.0 && p.confidence < 1.0)) {
    throw std::invalid_argument("bootstrap needs resamples >= 1 and 0 < confidence < 1");
  }
}

}  // namespace

double median(std::span<const double> v) {
  std::vector<double> copy(v.begin(), v.end());
  return median_of(copy);
}

double quantile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile of no data");
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const double lo_d = std::floor(h);
  const auto lo = static_cast<std::size_t>(lo_d);
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - lo_d) * (sorted[lo + 1] - sorted[lo]);
}

Summary summarize(std::span<const double> samples) { return summarize_any(samples); }
Summary summarize(std::span<const float> samples) { return summarize_any(samples); }

WhiskerScan::WhiskerScan(const Summary& summary) {
  box_.summary = summary;
  if (summary.n == 0) {
    box_.whisker_lo = box_.whisker_hi = kNaN;
    return;
  }
  const double iqr = summary.q3 - summary.q1;
  fence_lo_ = summary.q1 - 1.5 * iqr;
  fence_hi_ = summary.q3 + 1.5 * iqr;
  box_.whisker_lo = summary.q1;
  box_.whisker_hi = summary.q3;
}

void WhiskerScan::add(double x, std::size_t count) {
  if (count == 0 || box_.summary.n == 0) return;
  if (x < fence_lo_) {
    box_.outliers_below += count;
  } else if (x > fence_hi_) {
    box_.outliers_above += count;
  } else {
    box_.whisker_lo = std::min(box_.whisker_lo, x);
    box_.whisker_hi = std::max(box_.whisker_hi, x);
  }
}

BoxStats box_stats(std::span<const float> samples) {
  WhiskerScan scan(summarize(samples));
  for (float x : samples) scan.add(x);
  return scan.box();
}

Interval bootstrap_median_difference(std::span<const double> a, std::span<const double> b, Rng& rng,
                                     const BootstrapParams& params) {
  check_bootstrap(params);
  if (a.empty() || b.empty()) return {};
  std::vector<double> wa(a.begin(), a.end()), wb(b.begin(), b.end());
  const double estimate = median_of(wb) - median_of(wa);
  std::vector<double> reps(static_cast<std::size_t>(params.resamples));
  for (auto& r : reps) {
    resample(a, wa, rng);
    resample(b, wb, rng);
    r = median_of(wb) - median_of(wa);
  }
  return percentile_interval(reps, estimate, params.confidence);
}

Interval bootstrap_median(std::span<const double> d, Rng& rng, const BootstrapParams& params) {
  check_bootstrap(params);
  if (d.empty()) return {};
  std::vector<double> w(d.begin(), d.end());
  const double estimate = median_of(w);
  std::vector<double> reps(static_cast<std::size_t>(params.resamples));
  for (auto& r : reps) {
    resample(d, w, rng);
    r = median_of(w);
  }
  return percentile_interval(reps, estimate, params.confidence);
}

Interval sign_test_median_interval(std::span<const double> d, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must lie in (0, 1)");
  Interval r;
  const std::size_t n = d.size();
  if (n == 0) return r;
  std::vector<double> s(d.begin(), d.end());
  std::sort(s.begin(), s.end());
  r.estimate = quantile_sorted(s, 0.5);
  // The interval [s_(k), s_(n+1-k)] covers the median with probability 1 - 2 P(Bin(n, 1/2) <= k - 1).
  const boost::math::binomial_distribution<double> bin(static_cast<double>(n), 0.5);
  std::size_t best_k = 0;
  double best_cov = 0.0;
  for (std::size_t k = 1; 2 * k <= n + 1; ++k) {
    const double cov = 1.0 - 2.0 * boost::math::cdf(bin, static_cast<double>(k - 1));
    if (cov < confidence) break;
    best_k = k;
    best_cov = cov;
  }
  if (best_k == 0) return r;
  r.lo = s[best_k - 1];
  r.hi = s[n - best_k];
  r.confidence = best_cov;
  r.valid = true;
  return r;
}

}  // namespace wmsim
