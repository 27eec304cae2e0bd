#pragma once
// `wmsim report DIR`: DIR/report.md with the sweep's summary tables, the figures of the nine
// comparisons of docs/thesis.md §7 and, for each of the thesis's nine findings, the claim, the measured
// medians and means, and a verdict; the consistency of every variant's reported covariances
// (eval/consistency.hpp) with its figure; and, where the sweep ran the variants beyond the thesis,
// a "Beyond the thesis" section: each hypothesis judged the same way, the best variant U against T
// on every target, quantity and network (with means and 95th percentiles), and, for a sweep with
// an estimators.ball_walls axis, what the walls do to every ball variant's mean and tail.
//
// Verdict rule. Runs are the independent units (samples within a run are autocorrelated), so a
// check compares the per-run medians of variant B with those of variant A, paired by seed (one
// seed gives the same truth and sensor noise to every variant). For the paired differences
// d_k = median_k(B) - median_k(A) the distribution-free sign-test interval of their median is
// taken (eval/statistics.hpp, coverage at least `confidence`, exact binomial):
//   B lower than A:  agrees if the interval lies below 0, differs if above 0;
//   B higher than A: the mirror image;
//   B close to A:    agrees if the interval lies within +-similar_tolerance x (median of A's
//                    per-run medians), differs if it lies wholly outside that band;
//   gain shrinks:    d_k is the gain of B over A on the judged network minus that on the
//                    reference network; agrees if the interval lies below 0, differs if above;
// otherwise (including too few seeds: 5 at least for 90 %) inconclusive. A finding agrees when
// all its checks agree, differs when any differs, and is inconclusive otherwise; checks whose
// variants or networks were not run are listed as not run.

#include <cmath>
#include <string>
#include <vector>

#include "study/plot.hpp"
#include "eval/samples.hpp"
#include "eval/statistics.hpp"
#include "study/sweep.hpp"

namespace wmsim {

enum class Verdict { agrees, differs, inconclusive, not_run };
std::string_view verdict_name(Verdict v);  // agrees | differs | inconclusive | not run

// What a check expects of variant b against variant a.
enum class Expectation { lower, higher, similar, gain_shrinks };

struct FindingCheck {
  std::string a, b;     ///< variants: b is judged against a
  std::string network;  ///< the network judged on
  Statistic statistic;
  Expectation expect;
  std::string reference_network;  ///< kGainShrinks: the network where the gain should be larger
};

struct Finding {
  int number = 0;
  std::string a, b;            ///< the comparison of docs/thesis.md §7 (and its figure)
  std::string figure_network;  ///< "good", or "all" for the findings about every network
  std::string claim;           ///< in English, from docs/thesis.md §7
  std::vector<FindingCheck> checks;
};

// The nine findings of docs/thesis.md §7, with the checks the report judges them by.
const std::vector<Finding>& thesis_findings();

// A hypothesis beyond the thesis (docs/results.md, "Beyond the thesis"): a new component's variant
// (finding.b) against the variant it changes one part of (finding.a), judged by the same rule.
// finding.number is 0; `tag` names it (a to f, as in the report).
struct Hypothesis {
  std::string tag;
  Finding finding;
};
const std::vector<Hypothesis>& beyond_thesis_hypotheses();
// The best variant's check: U against T, lower on every target and quantity, on each of
// `networks`.
Finding best_variant_finding(const std::vector<std::string>& networks);

struct ReportOptions {
  PlotOptions plot;
  bool figures = true;              ///< draw the nine comparisons' figures (needs gnuplot)
  double confidence = 0.90;         ///< least coverage of the paired sign-test interval
  double similar_tolerance = 0.10;  ///< "close to": the band, as a fraction of A's median
  Where where;                      ///< the slice of a sweep with axes (`--where`): one cell
  // One-at-a-time sweeps (`--robustness DIR`, study/robustness.hpp) whose runs judge how the
  // verdicts depend on their axes. A one-at-a-time DIR is one itself: the report pools these
  // with it, judges its findings at the baseline and adds "Robustness of the verdicts".
  std::vector<std::string> robustness;
  bool reuse_stale = false;  ///< pool runs made by different code (`--reuse-stale`), else MixedProvenance
  // `--baseline V`: instead of the thesis's findings, every other variant of the sweep against V
  // (baseline_findings), by the same rule; a variant of the sweep.
  std::string baseline;
};

// Each variant of `variants` other than `baseline` against it: for every network of `networks`
// and every target and quantity, "lower than the baseline" (A = the baseline, B = the variant).
std::vector<Finding> baseline_findings(const std::string& baseline, const std::vector<std::string>& variants,
                                       const std::vector<std::string>& networks);

struct CheckResult {
  FindingCheck check;
  Summary pooled_a, pooled_b;  ///< pooled over seeds, on check.network
  // The share of report times each side was scored on (NaN: unknown); sides that differ by more
  // than kCoverageTolerance are flagged: a model that reports only when it is sure looks better.
  double coverage_a = std::nan(""), coverage_b = std::nan("");
  bool coverage_differs() const;
  bool ran = false;            ///< both variants ran on check.network (a not_run verdict then means n = 0)
  std::vector<double> paired;  ///< per-seed differences (see the verdict rule)
  Interval interval;
  double tolerance = 0;  ///< kSimilar: the band's half-width
  Verdict verdict = Verdict::not_run;
};

struct FindingResult {
  Finding finding;
  std::vector<CheckResult> checks;
  Verdict verdict = Verdict::not_run;
};

// Judges every finding on the finished runs of a sweep.
std::vector<FindingResult> evaluate_findings(const SweepIndex& index, const ReportOptions& options = {});
// Judges any findings (the hypotheses', the best variant's) on them.
std::vector<FindingResult> evaluate_findings(const SweepIndex& index, const std::vector<Finding>& findings,
                                             const ReportOptions& options = {});

// Writes DIR/report.md (DIR/report-WHERE.md for a slice, WHERE as where_label writes it;
// atomically) and, when options.figures, DIR/figures/compare-*.png; returns the report's path. A
// missing sweep folder, bad run files, and a sweep with axes not pinned to one cell by
// options.where are InputErrors.
std::string write_report(const std::string& dir, const ReportOptions& options = {});

}  // namespace wmsim
