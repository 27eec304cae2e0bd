#pragma once
// Paired comparisons of two variants over independent runs (seeds), as a referee expects them:
// the effect with its confidence interval, exact p-values, a family-wise error rate, and a
// practical margin (docs/cli.md, "wmsim report"). The runs are the independent units: each seed
// gives one difference d_k = B_k - A_k of the two variants' per-run statistics.
//
// - The effect: the Hodges-Lehmann estimate (the median of the Walsh averages (d_i + d_j) / 2,
//   i <= j) with its distribution-free interval from the signed-rank distribution, and the median
//   of the differences with the sign-test interval (eval/statistics.hpp), both exact.
// - The tests: the sign test and the Wilcoxon signed-rank test, each of the null "the
//   differences are centred on `shift`" against one side; the signed-rank test is exact (its
//   distribution counted, tied |d - shift| over their midranks) up to 200 nonzero differences,
//   and the normal approximation with the tie correction beyond.
// - The family: Holm's step-down adjustment of a family's p-values.
// - The decision against a margin m >= 0 at level alpha: "lower" when H0: delta >= -m is rejected
//   at alpha / 2 (B is lower than A by more than m), "higher" when H0: delta <= m is, "equivalent"
//   when both one-sided H0s delta <= -m and delta >= m are at alpha (two one-sided tests), else
//   "inconclusive".

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "base/reflect.hpp"
#include "eval/statistics.hpp"

namespace wmsim {

// The paired effect of d = B - A.
struct PairedEffect {
  std::size_t n = 0;
  double median = 0;          ///< median of d
  double hodges_lehmann = 0;  ///< median of the Walsh averages
  Interval median_interval;   ///< sign-test interval of the median
  Interval hl_interval;       ///< signed-rank interval of the Hodges-Lehmann estimate
};
PairedEffect paired_effect(std::span<const double> d, double confidence = 0.95);

// One-sided p-values for the differences d, against the null of centre `shift`:
// `less`: the alternative "the centre is below shift"; otherwise "above".
double sign_test_p(std::span<const double> d, double shift, bool less);
double signed_rank_p(std::span<const double> d, double shift, bool less);

// Holm's step-down adjustment: the adjusted p-values, in the order given, each at most 1.
// Rejecting where the adjusted p is below alpha holds the family-wise error rate at alpha.
std::vector<double> holm_adjust(std::span<const double> p);
// Benjamini and Hochberg's (1995) step-up adjustment: the i-th smallest p of m becomes
// min over j >= i of m p_(j) / j, at most 1, in the order given. Rejecting where it is below alpha
// holds the false discovery rate (the expected share of false claims among the claims made) at
// alpha for independent or positively dependent p-values; for the many evaluations of a design,
// where the family-wise rate would leave almost no power.
std::vector<double> benjamini_hochberg_adjust(std::span<const double> p);

enum class Decision { lower, higher, equivalent, inconclusive };
WMSIM_ENUM_NAMES(Decision, "lower", "higher", "equivalent", "inconclusive");

// The four one-sided p-values a decision needs for differences d and a margin m >= 0: B lower than
// A by more than m, higher by more than m, and the two halves of equivalence (above -m, below m).
struct MarginTests {
  double lower = 1, higher = 1;             ///< H0 delta >= -m, H0 delta <= m
  double above_lower = 1, below_upper = 1;  ///< H0 delta <= -m, H0 delta >= m (equivalence)
  double equivalence() const { return above_lower > below_upper ? above_lower : below_upper; }
  // The direction, two-sided: twice the smaller of lower and higher, at most 1.
  double direction() const {
    const double p = lower < higher ? lower : higher;
    return 2 * p < 1 ? 2 * p : 1;
  }
};
// With the signed-rank test (exact up to 200 nonzero differences, ties included).
MarginTests margin_tests(std::span<const double> d, double margin);
// The decision from p-values already adjusted for the family: lower or higher where that p is
// below alpha / 2 (which of the two is lower is itself the question, so the pair is a two-sided
// test at alpha: the 1 - alpha interval lies beyond the margin), else equivalent where the
// equivalence p (two one-sided tests, each at alpha) is below alpha, else inconclusive.
Decision decide(double p_lower, double p_higher, double p_equivalence, double alpha = 0.05);

}  // namespace wmsim
