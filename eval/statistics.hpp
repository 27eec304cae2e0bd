#pragma once
// Summary statistics of error samples (docs/thesis.md §6) and the intervals the report judges findings by.
//
// Quantiles use linear interpolation between order statistics, Hyndman and Fan's definition 7
// (the default of R's quantile() and of NumPy): for sorted x_0..x_{n-1} and probability p,
// h = (n - 1) p, Q(p) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)).

#include <cstddef>
#include <span>
#include <vector>

#include "base/rng.hpp"

namespace wmsim {

// Five-number summary, mean and count. With n == 0 every statistic is NaN.
struct Summary {
  std::size_t n = 0;
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0, mean = 0;
};

// Type-7 quantile of already sorted, non-empty data, 0 <= p <= 1.
double quantile_sorted(std::span<const double> sorted, double p);

// Summary of samples in any order; the mean is summed in the given order (Neumaier
// compensation), so equal inputs in equal order give bit-identical results.
Summary summarize(std::span<const double> samples);
Summary summarize(std::span<const float> samples);

// A box of a box plot: the summary plus Tukey whiskers (the most extreme samples within 1.5 IQR
// of the box) and how many samples lie beyond them.
struct BoxStats {
  Summary summary;
  double whisker_lo = 0, whisker_hi = 0;
  std::size_t outliers_below = 0, outliers_above = 0;
};
BoxStats box_stats(std::span<const float> samples);

// The whiskers and outlier counts of a box over data whose summary is known, the data given value
// by value (each with how many samples have it): what box_stats does for samples and the quantile
// sketch for its buckets.
class WhiskerScan {
 public:
  explicit WhiskerScan(const Summary& summary);
  void add(double x, std::size_t count = 1);
  const BoxStats& box() const { return box_; }

 private:
  BoxStats box_;
  double fence_lo_ = 0, fence_hi_ = 0;
};

struct Interval {
  double estimate = 0;  ///< the point estimate
  double lo = 0, hi = 0;
  double confidence = 0;  ///< achieved (sign test) or nominal (bootstrap) coverage
  bool valid = false;     ///< false when the data are too few for the asked confidence
};

struct BootstrapParams {
  int resamples = 2000;      ///< bootstrap replicates
  double confidence = 0.95;  ///< two-sided, percentile interval
};

// The median of v (the mean of the two middle values for an even count); throws
// std::invalid_argument for no data.
double median(std::span<const double> v);

// Percentile bootstrap of median(b) - median(a), resampling a and b independently (unpaired).
// Every draw comes from rng.
Interval bootstrap_median_difference(std::span<const double> a, std::span<const double> b, Rng& rng,
                                     const BootstrapParams& params = {});

// Percentile bootstrap of the median of paired differences d_k = b_k - a_k.
Interval bootstrap_median(std::span<const double> d, Rng& rng, const BootstrapParams& params = {});

// Distribution-free interval for the median of d (the sign-test interval): [d_(k), d_(n+1-k)]
// with the largest k whose exact binomial coverage 1 - 2 P(Bin(n, 1/2) <= k - 1) is at least
// `confidence`. Invalid (too few values) when even k = 1 falls short: n >= 5 for 0.9.
Interval sign_test_median_interval(std::span<const double> d, double confidence = 0.9);

}  // namespace wmsim
