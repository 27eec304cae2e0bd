#pragma once
// Box-plot figures (`wmsim compare DIR A B [--network NET]`): variant A against variant B, like
// the thesis figures IV.2.1 to IV.3.13, from the pooled samples of a sweep.
//
// One PNG per comparison, DIR/figures/compare-A-B-NET.png, a 2 x 3 grid of panels: the columns
// are self, teammate and ball; the top row pose / position errors, the bottom row twist / velocity
// errors. In each panel the boxes of A and B stand side by side, one pair per network (NET is the
// network, or "all" for every network both variants ran). Boxes span the quartiles (type-7), the
// bar is the median, the cross the mean, whiskers reach the most extreme samples within 1.5 IQR
// of the box; samples beyond are not drawn, their share is printed above the whisker, and the y
// axis is clipped to the whiskers so the boxes stay readable (a mean beyond them is not drawn).
// A panel whose medians differ more than PlotOptions::log_ratio times gets a log axis.
//
// Drawn by gnuplot (pngcairo terminal): the data and the script go to a temporary folder, the
// program is spawned and its exit status checked; the PNG is written under a temporary name and
// renamed when whole.

#include <array>
#include <string>
#include <vector>

#include "eval/samples.hpp"
#include "eval/statistics.hpp"
#include "study/sweep.hpp"

namespace wmsim {

struct PlotOptions {
  std::string gnuplot = "gnuplot";  ///< the gnuplot program (looked up in PATH)
  int width_px = 1500;              ///< PNG size, pixels
  int height_px = 950;
  double log_ratio = 8.0;  ///< log y axis in a panel whose largest median exceeds its smallest this
                           ///< many times; 0: always linear
};

struct CompareOptions {
  std::string network;  ///< good | medium | bad | ...; empty or "all": every network both ran
  PlotOptions plot;
  // Another sweep folder to take variant B from (a study of one variant in two worlds, say);
  // empty: B comes from the same sweep as A. The series are then labelled "A (folder)".
  std::string against;
  // The slice of the sweep (`--where KEY=VALUE`): each side must be one cell of its grid.
  Where where;
  // B's slice, when it differs from A's (`--against-where`): one variant in two worlds of one
  // sweep, say; empty: B's slice is `where`.
  Where against_where;
  bool reuse_stale = false;  ///< pool runs made by different code (`--reuse-stale`), else MixedProvenance
};

// One figure: for each statistic (kAllStatistics order) and each group (network), the boxes of
// the two series (variants); six panels, from statistic `first` on: the six of docs/thesis.md §6 (0), or the
// opponents' (kNumStatistics). A box with summary.n == 0 is drawn as "no data".
struct CompareFigure {
  std::string title;
  std::array<std::string, 2> series;
  std::vector<std::string> groups;
  std::array<std::vector<std::array<BoxStats, 2>>, kNumAllStatistics> boxes;  ///< [statistic][group][series]
  std::size_t first = 0;
  std::string made_by;  ///< the code that made the runs (eval/provenance.hpp), printed under the title
  // Where the two series were scored on different shares of their report times (a model that
  // reports only when sure): one line per statistic, printed in red at the bottom.
  std::vector<std::string> coverage_notes;
};

// Draws fig into png_path; throws std::runtime_error when gnuplot cannot be run or fails.
void write_compare_figure(const CompareFigure& fig, const std::string& png_path, const PlotOptions& options = {});

// The file name compare writes: "compare-A-B-NET.png" (NET: the network, or "all").
std::string compare_figure_name(const std::string& a, const std::string& b, const std::string& network);

// `wmsim compare`: reads the sweep in dir (and B's from options.against when given), draws A
// against B, returns the PNG's path: DIR/figures/compare-A-B-NET.png, with "-WHERE" (the slice,
// as where_label writes it) and "-vs-FOLDER" and/or "-vs-...-AGAINST_WHERE" added before ".png"
// when the slice is given or B comes from elsewhere. When the runs have opponents, the opponents'
// statistics go into a second figure beside it, named with "-opponents" before ".png"
// (opponents_figure_path). Variants or networks without finished runs,
// slices that leave more than one cell, and bad sweep files are InputErrors.
std::string compare_variants(const std::string& dir, const std::string& a, const std::string& b,
                             const CompareOptions& options = {});
// The opponents' figure beside a comparison figure: "-opponents" inserted before ".png".
std::string opponents_figure_path(const std::string& png);

// Sensitivity figures (`wmsim plot DIR --x KEY`): for one statistic, each variant's median (a
// line with points) and quartile band against the values of the axis KEY, one panel per network,
// pooled over seeds as summary.csv is. Numeric values sit at their values, on a log axis when
// they are positive and span a factor 10 or more; other values stand side by side. The y axis is
// logarithmic when the medians differ more than PlotOptions::log_ratio times. The other axes must
// be fixed by `where` (or hold one value). Written to DIR/figures/sensitivity-KEY-TARGET-QUANTITY
// [-WHERE].png, with the plotted numbers beside it in a .csv of the same name (columns variant,
// network, KEY, seeds, n, q1, median, q3, mean).
struct SensitivityOptions {
  std::string x;                      ///< the axis key
  std::vector<std::string> variants;  ///< empty: every variant of the sweep
  Statistic statistic{TargetKind::ball, Quantity::position};
  Where where;
  PlotOptions plot;
  bool reuse_stale = false;  ///< pool runs made by different code (`--reuse-stale`), else MixedProvenance
};
std::string sensitivity_figure_name(const std::string& x, const Statistic& statistic, const Where& where);
std::string plot_sensitivity(const std::string& dir, const SensitivityOptions& options);

// A run's errors over time (`wmsim plot RUN_DIR --over-time`): one panel per quantity of the
// target kind (opponents: GOSPA, its parts, the cardinality error and OSPA; ball: position and
// velocity; self and teammate: pose and twist), one line per observer (and, for teammates, per
// observed teammate), from the run's errors.csv (record level errors or more). Written to
// RUN_DIR/time-TARGET.png (a file the run folder may hold: run_layout::is_run_figure); returns its
// path. A run without errors.csv, or without rows of
// the target kind, is an InputError.
std::string plot_over_time(const std::string& run_dir, TargetKind target, const PlotOptions& options = {});

// The goodness of fit of `wmsim network fit` (study/network_fit.hpp), four panels: the latency CDF
// of the trace against the fitted model's, their QQ plot, the autocorrelation of latency at lags
// 1-50 of each, and the shares of loss runs by length (the last bin: that long or longer).
struct NetworkFitFigure {
  std::string title;
  std::vector<double> cdf_x, cdf_trace, cdf_model;  ///< s and probabilities
  std::vector<double> qq_trace, qq_model;           ///< s
  std::vector<double> acf_trace, acf_model;         ///< lags 1, 2, ...
  std::vector<double> runs_trace, runs_model;       ///< lengths 1, 2, ...
};
void write_network_fit_figure(const NetworkFitFigure& fig, const std::string& png_path,
                              const PlotOptions& options = {});

// One bar of the consistency figure: the share of a variant's samples of one NEES target inside
// the 95 % ellipse, on one network.
struct ConsistencyBar {
  std::string variant, network;
  std::size_t target = 0;  ///< index into kNeesTargets (eval/consistency.hpp)
  double inside_share = 0;
};
// Draws DIR/figures/consistency[-WHERE].png: one panel per NEES target, the variants along x, one
// bar per network, a line at the ideal 0.95; returns its path.
std::string plot_consistency(const std::string& dir, const std::vector<ConsistencyBar>& bars, const Where& where,
                             const PlotOptions& options = {});

// A robustness figure (report.md's "Robustness of the verdicts", study/robustness.hpp): one
// finding along one parameter. The values stand side by side, labelled; each panel (a check
// whose verdict changes) draws the pooled median (line) and quartiles (band) of its two variants
// and the check's verdict at each value (a tick, a cross or a query); a dashed line between two values marks each flip
// of the finding's verdict, a grey one the baseline.
struct RobustnessPanel {
  std::string title;
  Statistic statistic{TargetKind::ball, Quantity::position};  ///< for the y axis's label
  std::array<std::string, 2> series;                          ///< the check's variants A and B
  std::array<std::vector<Summary>, 2> values;                 ///< [series][value]; n == 0: no data
  std::vector<std::string> verdicts;                          ///< the check's verdict at each value
};
struct RobustnessFigure {
  std::string title;
  std::string x_label;
  std::vector<std::string> xs;        ///< the values, in order
  std::vector<std::string> verdicts;  ///< the finding's verdict at each value
  std::size_t baseline = 0;
  std::vector<std::size_t> flips;  ///< k: the verdict at xs[k] is not that at xs[k - 1]
  std::vector<RobustnessPanel> panels;
};
// The seeds figure (report.md's "How the intervals narrow with the seeds"): one row per check,
// its relative effect (Hodges-Lehmann estimate / A's median, in %) with its interval at each seed
// count, the practical margin shaded. NaN estimates or bounds are not drawn.
struct NarrowingRow {
  std::string label;
  std::vector<double> estimate, lo, hi;  ///< per seed count, in % of A's median
};
struct NarrowingFigure {
  std::string title;
  std::vector<std::size_t> seed_counts;
  double margin_pct = 0;  ///< the band +-margin_pct
  std::vector<NarrowingRow> rows;
};
// Draws fig into png_path; throws std::runtime_error when gnuplot cannot be run or fails.
void write_narrowing_figure(const NarrowingFigure& fig, const std::string& png_path, const PlotOptions& options = {});

// A worlds figure (report.md's "The findings across worlds", study/worlds.hpp): one finding over
// the points of a design, one panel per key of the design. Along x the key's value at each point
// (numbers at their values; levels side by side, labelled), along y one check's relative effect
// at that point, the practical margin shaded; each point is marked by the finding's verdict there.
struct WorldsPanel {
  std::string key;
  std::vector<std::string> levels;  ///< a key of levels: their names (x is then the level's index)
  std::vector<double> x;            ///< per point
};
struct WorldsFigure {
  std::string title, y_label;
  double margin_pct = 0;
  std::vector<WorldsPanel> panels;
  std::vector<double> effect_pct;     ///< per point; NaN: not drawn
  std::vector<std::string> verdicts;  ///< per point: agrees, differs, inconclusive or not run
};
// Draws fig into png_path; throws std::runtime_error when gnuplot cannot be run or fails.
void write_worlds_figure(const WorldsFigure& fig, const std::string& png_path, const PlotOptions& options = {});

// The benchmark's figure of ratios (study/benchmark.hpp): one panel per world, a row per entry,
// and in it one point per cell of that world (network x target): the entry's median over the
// reference's, on a log axis with a line at 1; the point's shape is the target.
struct BenchmarkRatioPoint {
  std::size_t world = 0, entry = 0, target = 0;
  double ratio = 0;
};
struct BenchmarkRatioFigure {
  std::string title;
  std::vector<std::string> worlds, entries, targets;
  std::vector<BenchmarkRatioPoint> points;
};
// The benchmark's cost against its error: one point per entry, x its median CPU seconds per
// simulated second (log), y its score with the score's interval.
struct BenchmarkCostFigure {
  std::string title;
  std::vector<std::string> entries;
  std::vector<double> cost, score, lo, hi;  ///< per entry
};
// Draw into png_path; throw std::runtime_error when gnuplot cannot be run or fails.
void write_benchmark_ratio_figure(const BenchmarkRatioFigure& fig, const std::string& png_path,
                                  const PlotOptions& options = {});
void write_benchmark_cost_figure(const BenchmarkCostFigure& fig, const std::string& png_path,
                                 const PlotOptions& options = {});

// Draws fig into png_path; throws std::runtime_error when gnuplot cannot be run or fails.
void write_robustness_figure(const RobustnessFigure& fig, const std::string& png_path, const PlotOptions& options = {});

}  // namespace wmsim
