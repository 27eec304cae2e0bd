#pragma once
// The latency law of docs/thesis.md §3: a gamma distribution shifted by a minimum latency.

#include "model/params.hpp"
#include "base/rng.hpp"

namespace wmsim {

// Regularized lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a), for a > 0 and
// x >= 0: the CDF of Gamma(a, 1) at x, by Boost.Math (boost::math::gamma_p). NaN outside the
// domain, 1 at x = infinity.
double regularized_gamma_p(double a, double x);

// min + Gamma(shape, scale), everything in seconds.
struct ShiftedGamma {
  double shift_s = 0.0;
  double shape = 1.0;
  double scale_s = 1.0;

  // k = ((mean - min) / sd)^2, theta = sd^2 / (mean - min) (docs/thesis.md §3).
  static ShiftedGamma of(const LinkStateParams& p) { return {p.latency_min, p.gamma_shape(), p.gamma_scale()}; }

  double sample(Rng& rng) const { return shift_s + rng.gamma(shape, scale_s); }
  double mean() const { return shift_s + shape * scale_s; }
  double variance() const { return shape * scale_s * scale_s; }
  double cdf(double x_s) const { return x_s <= shift_s ? 0.0 : regularized_gamma_p(shape, (x_s - shift_s) / scale_s); }
};

}  // namespace wmsim
