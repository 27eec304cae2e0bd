#pragma once
// The findings across worlds (`wmsim report DIR` of a design of points, `wmsim sweep --design
// lhs:N`; report.md's "The findings across worlds"): every finding judged at every point of the
// design by the report's rule (study/report.hpp) on the same seeds, each point's runs apart. The
// hypotheses of every point (two per distinct check) are one family whose false discovery rate
// is held at alpha (Benjamini-Hochberg): over hundreds of evaluations the family-wise rate would
// leave almost no power, and a share of worlds is what is asked, not whether one world errs.
//
// For each finding: how many points agree, differ or are inconclusive, and where it flips: for
// each key of the design, the share of the points with the finding's most common verdict among
// those in the lower and in the upper half of the key's values (for a key of levels, at each
// level), and a figure of the relative effect of the finding's check whose verdict varies most,
// against every key, each point marked by the finding's verdict there. worlds.csv beside
// report.md holds every point's checks: values, effect, p-values, decisions.

#include <iosfwd>
#include <string>
#include <vector>

#include "study/report.hpp"
#include "study/sweep.hpp"

namespace wmsim {

struct Worlds {
  std::vector<std::string> folders;  ///< the pooled sweeps of the design
  std::string design;                ///< how the points were made ("lhs:30, design seed 1")
  std::vector<Finding> findings;
  std::vector<GridAxis> keys;                       ///< the design's keys: keys[j].values[p] is point p's value
  std::vector<std::size_t> cells;                   ///< per point, its cell of the grid (the points with runs)
  std::vector<std::vector<FindingResult>> results;  ///< [point][finding]
  std::size_t runs = 0;                             ///< finished runs pooled
  std::size_t seeds = 0;                            ///< most seeds of a (variant, network, point)

  std::size_t points() const { return cells.size(); }
  // How many points judge finding f `v`.
  std::size_t count(std::size_t f, Verdict v) const;
};

// Judges `findings` at every point of the pooled sweeps (pool_design of `folders`: designs of
// points), the false discovery rate controlled over all of them.
Worlds judge_worlds(const SweepIndex& pooled, const std::vector<std::string>& folders,
                    const std::vector<Finding>& findings, const ReportOptions& options = {});

// A key's points split in two for "where it flips": for numbers, the points below the median
// value and the others; for levels, one group per level. groups[g] are point indices, labels[g]
// says which ("below 1.5", "1.5 or more", "shared").
struct KeyGroups {
  bool numeric = false;   ///< split at the median (two groups), not by level
  double median = 0;      ///< numeric: the median value
  double lo = 0, hi = 0;  ///< numeric: the smallest and largest value
  std::vector<std::string> labels;
  std::vector<std::vector<std::size_t>> groups;
};
KeyGroups key_groups(const GridAxis& key);

// DIR/worlds.csv: one row per point, finding and check: point (the design's, from 1), the keys' values, finding, check,
// network, n, effect (Hodges-Lehmann), lo, hi, relative, margin, p_direction, p_equivalence,
// q_direction, q_equivalence (Benjamini-Hochberg), decision, verdict, finding_verdict. Atomic.
void write_worlds_csv(const std::string& path, const Worlds& w);

// The section "## The findings across worlds": the design, the family, the table of verdicts, the
// table of where each finding flips and, when options.figures, DIR/figures/worlds-FINDING.png
// for each finding whose verdict is not the same at every point.
void write_worlds(std::ostream& md, const std::string& dir, const Worlds& w, const ReportOptions& options);

}  // namespace wmsim
