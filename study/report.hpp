#pragma once
// `wmsim report DIR`: DIR/report.md with the sweep's summary tables, the figures of the nine
// comparisons of docs/thesis.md §7 and, for each of the thesis's nine findings, the claim, the measured
// medians and means, and a verdict; the consistency of every variant's reported covariances
// (eval/consistency.hpp) with its figure; and, where the sweep ran the variants beyond the thesis,
// a "Beyond the thesis" section: each hypothesis judged the same way, the best variant U against T
// on every target, quantity and network (with means and 95th percentiles), and, for a sweep with
// an estimators.ball_walls axis, what the walls do to every ball variant's mean and tail.
//
// Verdict rule (docs/cli.md, "wmsim report"). Runs are the independent units (samples within a
// run are autocorrelated), so a check pairs the per-run medians of variants B and A by seed (one
// seed gives the same truth and sensor noise to every variant): d_k = median_k(B) - median_k(A)
// (a "gain shrinks" check: d_k = the gain of B over A on the judged network minus that on the
// reference network). With the margin m = margin x (median of A's per-run medians on the judged
// network) and the Wilcoxon signed-rank test (study/inference.hpp), each check carries two
// hypotheses: a direction (two-sided: B lower than A by more than m, or higher by more than m)
// and equivalence (two one-sided tests of |delta| < m). Holm's step-down adjustment runs over all
// hypotheses of the report's family (the findings judged together), a check whose paired
// differences are identical to an earlier check's (own localization does not depend on the
// network) counted once. The decision: "lower" or "higher" where the adjusted direction p is below
// alpha, else "equivalent" where the adjusted equivalence p is, else "inconclusive". The verdict
// maps the decision on the claim:
//   B lower than A:  agrees if lower, differs if higher or equivalent;
//   B higher than A: the mirror image;
//   B close to A:    agrees if equivalent, differs if lower or higher;
//   gain shrinks:    agrees if lower, differs if higher or equivalent;
// otherwise inconclusive. A finding agrees when all its checks agree, differs when any differs,
// and is inconclusive otherwise; checks whose variants or networks were not run are listed as not
// run. The effect printed beside it is the Hodges-Lehmann estimate with its exact 1 - alpha
// signed-rank interval (not adjusted), absolute and relative to A's median. A sweep of 10 seeds
// or more also gets the family judged again on its first 5, 10, 20 seeds, with a figure
// (figures/seeds.png), to show how the intervals narrow.

#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "study/inference.hpp"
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

// The seeds defaults are tuned on (docs/tuning.md, scripts/tuning-study.sh), disjoint from the
// evaluation seeds 1..N every study uses; a report says whether its seeds are in this range.
struct SeedRange {
  std::uint64_t first, last;
};
inline constexpr SeedRange kTuningSeeds{1001, 1100};

struct ReportOptions {
  PlotOptions plot;
  bool figures = true;   ///< draw the nine comparisons' figures (needs gnuplot)
  double alpha = 0.05;   ///< the family-wise error rate; intervals have coverage 1 - alpha
  double margin = 0.02;  ///< the practical margin, as a fraction of A's median
  Where where;           ///< the slice of a sweep with axes (`--where`): one cell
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
  bool ran = false;                ///< both variants ran on check.network (a not_run verdict then means n = 0)
  std::vector<double> paired;      ///< per-seed differences (see the verdict rule)
  PairedEffect effect;             ///< of `paired`, at 1 - alpha
  double a_median = std::nan("");  ///< median of A's per-run medians: the relative effect's base
  double margin = 0;               ///< the margin's absolute value
  MarginTests tests;               ///< p-values before the family's adjustment
  // Adjusted within the family: by Holm in a report, by Benjamini-Hochberg over a design's points
  // (study/worlds.hpp).
  double adjusted_direction = 1, adjusted_equivalence = 1;
  // The network of an earlier check of the family with the same variants, statistic and paired
  // differences: this check is counted once, as that one (empty: it counts itself).
  std::string same_as;
  Decision decision = Decision::inconclusive;
  Verdict verdict = Verdict::not_run;
};

struct FindingResult {
  Finding finding;
  std::vector<CheckResult> checks;
  Verdict verdict = Verdict::not_run;
};

// How a family's p-values are adjusted: Holm's family-wise error rate (a report's family), or
// Benjamini and Hochberg's false discovery rate (the evaluations over a design's points).
enum class Correction { holm, false_discovery_rate };

// The distinct checks of a family (each counted once) and its hypotheses (two per distinct check).
struct FamilySize {
  std::size_t checks = 0, distinct = 0, hypotheses = 0;
};
FamilySize family_size(const std::vector<FindingResult>& results);
// The "## Protocol" section at the top of a report: seeds and the tuning split, unit, test,
// margin, correction (of `results`, the report's family: with Correction::false_discovery_rate,
// the checks of `points` points of a design) and rule.
void write_protocol(std::ostream& md, const SweepIndex& index, const std::vector<FindingResult>& results,
                    const ReportOptions& options, Correction correction = Correction::holm, std::size_t points = 1);

// Judges `findings` in each of `cells` (the runs of one cell each), all their checks one family
// adjusted by `correction`: a check counted once within its cell as in a report. results[c] is
// cell c's.
std::vector<std::vector<FindingResult>> evaluate_cells(const std::vector<SweepIndex>& cells,
                                                       const std::vector<Finding>& findings,
                                                       const ReportOptions& options, Correction correction);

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
