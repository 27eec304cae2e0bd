#include "study/inference.hpp"

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace wmsim {

namespace {

// The number of sign patterns of values with these whole-number weights by the sum of the
// positive values' weights: the signed-rank statistic's distribution times 2^n (the weights are
// the ranks, or twice the midranks under ties). Doubles hold the counts exactly up to 2^53;
// beyond n = 50 they are rounded relative to each other only, which the probabilities do not feel.
std::vector<double> subset_sum_counts(std::span<const std::size_t> weights) {
  std::size_t top = 0;
  for (std::size_t w : weights) top += w;
  std::vector<double> c(top + 1, 0.0);
  c[0] = 1.0;
  std::size_t reach = 0;
  for (std::size_t w : weights) {
    reach += w;
    for (std::size_t s = reach; s >= w; --s) c[s] += c[s - w];
  }
  return c;
}

// The counts of the untied statistic: weights 1..n.
std::vector<double> signed_rank_counts(std::size_t n) {
  std::vector<std::size_t> ranks(n);
  std::iota(ranks.begin(), ranks.end(), std::size_t{1});
  return subset_sum_counts(ranks);
}

// P(T+ <= t) of the signed-rank statistic under the null, exactly.
double signed_rank_cdf(const std::vector<double>& counts, std::size_t n, double t) {
  if (t < 0) return 0.0;
  double below = 0.0;
  const auto top = static_cast<std::size_t>(std::min<double>(std::floor(t), static_cast<double>(counts.size() - 1)));
  for (std::size_t s = 0; s <= top; ++s) below += counts[s];
  return std::min(1.0, below / std::ldexp(1.0, static_cast<int>(n)));
}

// Up to this many nonzero differences the signed-rank test counts its distribution exactly
// (2^n stays far inside a double); beyond, the normal approximation with the tie correction.
constexpr std::size_t kExactSignedRankLimit = 200;

}  // namespace

PairedEffect paired_effect(std::span<const double> d, double confidence) {
  PairedEffect e;
  e.n = d.size();
  if (d.empty()) return e;
  e.median = median(d);
  e.median_interval = sign_test_median_interval(d, confidence);
  std::vector<double> walsh;
  walsh.reserve(d.size() * (d.size() + 1) / 2);
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i; j < d.size(); ++j) walsh.push_back(0.5 * (d[i] + d[j]));
  std::sort(walsh.begin(), walsh.end());
  e.hodges_lehmann = median(walsh);
  // The interval [W_(k), W_(M+1-k)] (1-based) with the largest k whose exact coverage
  // 1 - 2 P(T+ <= k - 1) reaches the confidence.
  const std::size_t M = walsh.size();
  Interval& iv = e.hl_interval;
  iv.estimate = e.hodges_lehmann;
  if (d.size() > kExactSignedRankLimit) {
    // k from the normal approximation of the signed-rank statistic.
    const double nn = static_cast<double>(d.size());
    const double mean = nn * (nn + 1.0) / 4.0, sd = std::sqrt(nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0);
    const boost::math::normal_distribution<double> normal;
    const double z = boost::math::quantile(normal, 0.5 + 0.5 * confidence);
    const auto k = static_cast<std::size_t>(std::max(1.0, std::floor(mean - z * sd)));
    if (2 * k <= M) {
      iv.lo = walsh[k - 1];
      iv.hi = walsh[M - k];
      iv.confidence = confidence;
      iv.valid = true;
    }
    return e;
  }
  const std::vector<double> counts = signed_rank_counts(d.size());
  for (std::size_t k = 1; 2 * k <= M; ++k) {
    const double coverage = 1.0 - 2.0 * signed_rank_cdf(counts, d.size(), static_cast<double>(k - 1));
    if (coverage < confidence) break;
    iv.lo = walsh[k - 1];
    iv.hi = walsh[M - k];
    iv.confidence = coverage;
    iv.valid = true;
  }
  return e;
}

double sign_test_p(std::span<const double> d, double shift, bool less) {
  std::size_t below = 0, above = 0;
  for (double x : d) {
    if (x < shift) ++below;
    if (x > shift) ++above;
  }
  const std::size_t n = below + above;  // values at the shift itself carry no sign
  if (n == 0) return 1.0;
  const boost::math::binomial_distribution<double> bin(static_cast<double>(n), 0.5);
  // P(count on the alternative's side >= observed).
  const std::size_t k = less ? below : above;
  return k == 0 ? 1.0 : boost::math::cdf(boost::math::complement(bin, static_cast<double>(k - 1)));
}

double signed_rank_p(std::span<const double> d, double shift, bool less) {
  std::vector<std::pair<double, int>> z;  // |d - shift|, sign
  z.reserve(d.size());
  for (double x : d) {
    const double y = x - shift;
    if (y != 0.0) z.push_back({std::abs(y), y > 0 ? 1 : -1});
  }
  const std::size_t n = z.size();
  if (n == 0) return 1.0;
  std::sort(z.begin(), z.end());
  // Midranks, doubled to whole numbers; T+ is the sum of the ranks of the positive values.
  std::vector<std::size_t> twice;
  twice.reserve(n);
  double t_plus = 0.0, tie_term = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && z[j + 1].first == z[i].first) ++j;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    for (std::size_t k = i; k <= j; ++k) {
      twice.push_back(i + j + 2);
      if (z[k].second > 0) t_plus += 0.5 * static_cast<double>(i + j + 2);
    }
    i = j + 1;
  }
  const double total = static_cast<double>(n * (n + 1)) / 2.0;
  // The alternative "below the shift" makes T+ small; "above" makes it large (T- small).
  const double t = less ? t_plus : total - t_plus;
  // Exact, conditionally on the midranks under ties: under the null each sign is a fair coin, so
  // the sign patterns are counted by the sum of the doubled midranks they give.
  if (n <= kExactSignedRankLimit) return signed_rank_cdf(subset_sum_counts(twice), n, 2.0 * t);
  const double nn = static_cast<double>(n);
  const double mean = total / 2.0;
  const double var = nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - tie_term / 48.0;
  if (!(var > 0.0)) return 1.0;
  const boost::math::normal_distribution<double> normal;
  return boost::math::cdf(normal, (t - mean + 0.5) / std::sqrt(var));  // continuity-corrected
}

namespace {

// The indices of p from its smallest value to its largest (ties in the order given).
std::vector<std::size_t> ascending_order(std::span<const double> p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  return order;
}

}  // namespace

std::vector<double> holm_adjust(std::span<const double> p) {
  const std::size_t m = p.size();
  const std::vector<std::size_t> order = ascending_order(p);
  std::vector<double> out(m);
  double running = 0.0;
  for (std::size_t r = 0; r < m; ++r) {
    const double adjusted = std::min(1.0, static_cast<double>(m - r) * p[order[r]]);
    running = std::max(running, adjusted);  // step-down: never below an earlier, smaller p's
    out[order[r]] = running;
  }
  return out;
}

std::vector<double> benjamini_hochberg_adjust(std::span<const double> p) {
  const std::size_t m = p.size();
  const std::vector<std::size_t> order = ascending_order(p);
  std::vector<double> out(m);
  double running = 1.0;
  for (std::size_t r = m; r-- > 0;) {
    const double adjusted = static_cast<double>(m) * p[order[r]] / static_cast<double>(r + 1);
    running = std::min(running, adjusted);  // step-up: never above a later, larger p's
    out[order[r]] = running;
  }
  return out;
}

MarginTests margin_tests(std::span<const double> d, double margin) {
  if (!(margin >= 0.0)) throw std::invalid_argument("margin_tests: the margin must be 0 or more");
  MarginTests t;
  t.lower = signed_rank_p(d, -margin, true);
  t.higher = signed_rank_p(d, margin, false);
  t.above_lower = signed_rank_p(d, -margin, false);
  t.below_upper = signed_rank_p(d, margin, true);
  return t;
}

Decision decide(double p_lower, double p_higher, double p_equivalence, double alpha) {
  // A direction is a two-sided question (either variant may be the lower): alpha / 2 each side.
  if (p_lower < 0.5 * alpha) return Decision::lower;
  if (p_higher < 0.5 * alpha) return Decision::higher;
  if (p_equivalence < alpha) return Decision::equivalent;
  return Decision::inconclusive;
}

}  // namespace wmsim
