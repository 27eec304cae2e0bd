#pragma once
// The robustness of verdicts to parameters a study does not state (`wmsim report --robustness`,
// report.md's "Robustness of the verdicts"): on one-at-a-time sweeps (`wmsim sweep --vary`,
// study/sweep.hpp), every finding is judged at every value of every axis, the other axes at their
// baselines, by the report's rule (study/report.hpp) on the same seeds.
//
// A finding depends on an axis when some number it is judged by changes along the axis: a pooled
// summary (n, quartiles, extremes, mean) of either variant on a judged network, or a per-seed
// difference. Runs are pure functions of their scenario, so a variant whose components do not
// read the key gives the same bytes at every value, and a finding neither of whose variants reads
// it is "independent" exactly, not by a threshold. Where a finding depends on an axis, its
// verdict holds over the values next to the baseline (in increasing order for numbers, else the
// grid's) whose verdict is the baseline's: the range the report quotes.

#include <iosfwd>
#include <string>
#include <vector>

#include "study/report.hpp"
#include "study/sweep.hpp"

namespace wmsim {

// One axis of the study: its values in order and each finding's results at each.
struct RobustnessAxis {
  std::string key;
  std::vector<std::string> values;  ///< numbers increasing, else the grid's order
  std::size_t baseline = 0;         ///< index of the baseline value in `values`
  // results[f][k]: finding f judged in the cell where this axis has values[k].
  std::vector<std::vector<FindingResult>> results;
  std::vector<bool> depends;  ///< per finding: some number it is judged by changes along the axis

  // Whether finding f's verdict is the same at every value (and was judged at every value).
  bool holds_everywhere(std::size_t f) const;
  // Whether some check of finding f has another verdict at some value than at the baseline.
  bool checks_change(std::size_t f) const;
  // The first and last index of the values around the baseline where f's verdict is the baseline's.
  std::pair<std::size_t, std::size_t> holding_range(std::size_t f) const;
};

struct Robustness {
  std::vector<std::string> folders;  ///< the pooled one-at-a-time sweeps
  std::vector<Finding> findings;
  std::vector<RobustnessAxis> axes;  ///< in the design's order
  std::size_t runs = 0;              ///< finished runs pooled
  std::size_t seeds = 0;             ///< most seeds of a (variant, network, cell)
};

// The runs of the sweeps in `folders` as one index: one-at-a-time sweeps, or designs of points
// (study/worlds.hpp), all of one design (the same axes, values, baselines and points); a run two
// hold counts once (the first folder's). Another design, a product grid or a folder without
// sweep.yaml is an InputError.
// Runs made by different code are refused (MixedProvenance) unless allow_mixed_code.
SweepIndex pool_design(const std::vector<std::string>& folders, bool allow_mixed_code = false);

// Judges `findings` along every axis of the pooled sweeps.
Robustness judge_robustness(const std::vector<std::string>& folders, const std::vector<Finding>& findings,
                            const ReportOptions& options = {});
// The same on sweeps already pooled (pool_design of `folders`).
Robustness judge_robustness(const SweepIndex& pooled, const std::vector<std::string>& folders,
                            const std::vector<Finding>& findings, const ReportOptions& options = {});

// "25–1000" style text of a range of an axis's values, or the one value.
std::string value_range(const RobustnessAxis& axis, std::size_t first, std::size_t last);
// What the findings table says of finding f over every axis: "every value of the N parameters it
// depends on" when it holds everywhere, else each axis where it does not, with the range where it holds; and the axes
// along which only a check's verdict changes.
std::string holds_over(const Robustness& r, std::size_t f);

// The section "## Robustness of the verdicts": the method, the table finding x parameter, and for
// each finding and axis along which its verdict or a check's changes, every check's verdict value
// by value with, when options.figures and the finding's verdict flips, its figure,
// DIR/figures/robustness-FINDING-KEY.png. `verdicts_here` (may
// be empty) are the report's own verdicts, checked against the study's at its baseline.
void write_robustness(std::ostream& md, const std::string& dir, const Robustness& r,
                      const std::vector<FindingResult>& verdicts_here, const ReportOptions& options);

}  // namespace wmsim
