#pragma once
// Sweeps (README "wmsim sweep"): the grid variant x network x axis values x seed, its run
// folders, its definition file and the pooled summary. Running the grid (worker processes,
// signals, the lock, progress) is the application's job: sim/sweep_runner.hpp.
//
// Axes. Besides variants, networks and seeds a grid may have axes: scenario key paths with their
// values (`--grid KEY=V1,V2`) and the world itself (`--scenarios`, key "scenario", values the
// scenario files' names without .yaml). A cell is one combination of axis values; cells are
// numbered with the first axis varying slowest.
//
// One at a time (`--vary KEY=V1,V2`): a grid whose `baseline` holds each axis's value in the
// scenario is a one-at-a-time design instead of a product. Its cells are the baseline (cell 0,
// folder "baseline": every axis at its scenario value) and, axis by axis in order, one cell per
// other value of that axis with every other axis at its baseline (folder "KEY=VALUE"). Each
// axis's values include its baseline value. Jobs keep one value per axis, so slices, summary.csv
// and plots read the design as they read a product; at_baseline() pins the axes a slice leaves
// open to their baselines.
//
// Layout: DIR/sweep.yaml (the grid: what --collect, --status, compare and report read), one run
// folder per job: DIR/runs/VARIANT-NETWORK-SEED/ without axes, DIR/runs/CELL/VARIANT-NETWORK-SEED/
// with them, CELL being "KEY=VALUE,KEY=VALUE" over the axes in order (cell_folder_name), and
// DIR/summary.csv, one row per variant x network x cell x statistic, ordered by variant (thesis
// order O, P, Q, R, RB, S, SB, SC, SD, T; other names after, alphabetically), network (good,
// medium, bad; others after, alphabetically), cell and statistic (eval/samples.hpp); its axis
// columns, named by their keys, stand between network and target_kind.
//
// Pooling: over the seeds of a (variant, network, cell), in seed order. Quantiles are exact when
// every run kept its samples (errors.bin, record level samples or more) and come from the merged
// sketches (errors.sketch, eval/sketch.hpp: within 0.5 %) otherwise; n, min and max are exact
// either way. The result is byte-identical whatever the worker count, the sharding and however
// often the sweep was interrupted.

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/variants.hpp"
#include "eval/samples.hpp"
#include "eval/statistics.hpp"

namespace wmsim {

inline constexpr std::string_view kScenarioAxis = "scenario";
inline constexpr std::string_view kSweepFile = "sweep.yaml";

// An axis of a grid: a scenario key path (or "scenario") and its values, as YAML text.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
  bool operator==(const GridAxis&) const = default;
};

struct SweepGrid {
  std::vector<std::string> variants, networks;
  std::vector<std::uint64_t> seeds;
  std::vector<GridAxis> axes;
  // One-at-a-time design: each axis's baseline value, one of its values (as text); empty for a
  // product grid.
  std::vector<std::string> baseline;
  // A design of points (`--design lhs:N`): the axes are read together, cell i taking value i of
  // every axis; this says how they were made ("lhs:30, design seed 1"). Empty for the others.
  std::string points;

  bool one_at_a_time() const { return !baseline.empty(); }
  bool design_points() const { return !points.empty(); }
  // The product of the axes' sizes (1 without axes); one at a time: 1 + the axes' other values;
  // a design of points: its number of points.
  std::size_t cells() const;
  std::size_t runs() const;  ///< variants x networks x cells x seeds
  // The values of cell c, one per axis (first axis slowest; one at a time, as described above).
  std::vector<std::string> cell_values(std::size_t c) const;
  // The folder of cell c: cell_folder_name of its values; one at a time "baseline" or the
  // varied axis's "KEY=VALUE".
  std::string cell_name(std::size_t c) const;
  bool operator==(const SweepGrid&) const = default;
};

// The names a grid's jobs share, held once however many jobs there are: a planned job is a few
// indices and two numbers (sizeof(SweepJob) is 40 bytes), so a grid of millions of runs fits in
// memory.
struct SweepJobNames {
  std::string runs_dir;  ///< DIR/runs
  std::vector<std::string> variants;
  std::vector<std::string> networks;
  std::vector<std::vector<std::string>> cell_values;  ///< per cell, one value per axis
  std::vector<std::string> cell_names;                ///< per cell; "" without axes
};

class SweepJob {
 public:
  SweepJob() = default;
  // Job (variant, network, cell, seed) of `names`, by index.
  SweepJob(std::shared_ptr<const SweepJobNames> names, std::uint16_t variant, std::uint16_t network, std::uint32_t cell,
           std::uint64_t seed);
  // A run outside any grid: DIR/runs/VARIANT-NETWORK-SEED for runs_dir = DIR/runs.
  static SweepJob alone(const std::string& runs_dir, const std::string& variant, const std::string& network,
                        std::uint64_t seed);

  const std::string& variant() const { return names_->variants[variant_]; }
  const std::string& network() const { return names_->networks[network_]; }
  const std::vector<std::string>& axis_values() const { return names_->cell_values[cell]; }  ///< one per axis
  const std::string& cell_name() const { return names_->cell_names[cell]; }  ///< cell_folder_name; "" without axes
  std::string name() const;                                                  ///< VARIANT-NETWORK-SEED, e.g. "R-good-3"
  std::string folder() const;   ///< relative to DIR/runs: [CELL/]VARIANT-NETWORK-SEED
  std::string run_dir() const;  ///< DIR/runs/[CELL/]VARIANT-NETWORK-SEED
  const std::string& runs_dir() const { return names_->runs_dir; }  ///< DIR/runs

  std::uint64_t seed = 0;
  // scenario_yaml_hash of the scenario.yaml the run writes, if known: a finished run whose
  // scenario.yaml differs (the scenario, an override or a default changed since) is stale and run
  // again. 0: any finished run counts.
  std::uint64_t scenario_hash = 0;
  std::uint32_t cell = 0;  ///< index of the cell (0 without axes)

 private:
  std::shared_ptr<const SweepJobNames> names_;
  std::uint16_t variant_ = 0;
  std::uint16_t network_ = 0;
};

// A text as a part of a file name: letters, digits and . _ + - stand for themselves, every other
// byte is %XX (hex).
std::string file_name_part(std::string_view s);
// An axis value as a number, if it is one (the whole text, as from_chars reads it).
std::optional<double> axis_number(std::string_view s);
// Puts an axis's values in increasing numeric order (stable) when every one is a finite number,
// and leaves them in the given order otherwise; returns whether they are all finite numbers. The
// figures and the robustness tables order an axis this way.
bool order_axis_values(std::vector<std::string>& values);
// Whether two values of an axis are one: equal as text or as numbers (1 and 1.0).
bool same_axis_value(std::string_view a, std::string_view b);
// "R-good-3".
std::string run_name(std::string_view variant, std::string_view network, std::uint64_t seed);
// The folder of a cell: "KEY=VALUE" per axis joined by ",", each KEY and VALUE as
// file_name_part writes it; a name longer than 200 bytes is cut and ends in "~" and 16 hex
// digits of its hash, so it stays unique. Empty for no axes.
std::string cell_folder_name(const std::vector<GridAxis>& axes, const std::vector<std::string>& values);

// Sort ranks: the thesis order of variants (model/variants.hpp variant_rank), and good < medium <
// bad; unknown names rank after.
int network_rank(std::string_view network);

// Makes `grid` a one-at-a-time design whose axes' baselines are `scenario_values` (each axis's
// value in the scenario, as YAML text): a baseline is written as the axis's value equal to it (as
// text or as a number) when the axis lists one, else added to its values (in increasing order
// when they are all numbers).
void set_one_at_a_time_baselines(SweepGrid& grid, const std::vector<std::string>& scenario_values);

// How the caller spells each of its options, for messages ("--grid" or "grid=").
struct SweepOptionNames {
  std::string grid = "--grid";
  std::string vary = "--vary";
  std::string set = "--set";
  std::string duration = "--duration";
  std::string variants = "--variants";
  std::string networks = "--networks";
  std::string seeds = "--seeds";
  std::string scenarios = "--scenarios";
  std::string design = "--design";
  std::string range = "--range";
};

// Checks a grid: names are non-empty letters, digits or '_' (the '-' separates the parts of a
// run's folder name), no list is empty, nothing is listed twice, axis keys are distinct. Problems
// are InputErrors naming the option as the caller spells it (`names`: the command line's
// --variants, --networks, --grid, --vary, --scenarios by default; Python's variants=...).
void check_grid(const SweepGrid& grid, const SweepOptionNames& names = {});
// The grid's jobs under dir, in canonical order: variant, network, cell, seed.
std::vector<SweepJob> make_sweep_jobs(const std::string& dir, const SweepGrid& grid);
// The grid without axes.
std::vector<SweepJob> make_sweep_jobs(const std::string& dir, const std::vector<std::string>& variants,
                                      const std::vector<std::string>& networks,
                                      const std::vector<std::uint64_t>& seeds);
// Shard k of n (1 <= k <= n): the jobs whose position in canonical order is k - 1 modulo n, so
// the variants' costs spread evenly over the shards.
std::vector<SweepJob> shard_jobs(const std::vector<SweepJob>& jobs, std::size_t k, std::size_t n);

// DIR/sweep.yaml: the grid, written atomically; read back with its errors (file, line, column)
// as InputErrors.
std::string sweep_definition_yaml(const SweepGrid& grid);
void write_sweep_definition(const std::string& dir, const SweepGrid& grid);
SweepGrid read_sweep_definition(const std::string& dir);

// DIR/.sweep.plan: each job's scenario hash (SweepJob::scenario_hash), in canonical order, as the
// latest unsharded sweep, submission or --collect planned them: what `--status` compares the
// finished runs' scenario.yaml with. Written atomically; read back only when it holds `expected`
// hashes (else empty: another grid's, or none).
inline constexpr std::string_view kPlanFile = ".sweep.plan";
void write_sweep_plan(const std::string& dir, const std::vector<SweepJob>& jobs);
std::vector<std::uint64_t> read_sweep_plan(const std::string& dir, std::size_t expected);

// What a finished run of a sweep cost, measured by the sweep that ran it (the worker's CPU time,
// user + system, and its peak resident memory), kept apart from the run's own files in
// DIR/.costs/[CELL/]VARIANT-NETWORK-SEED.cost, because it is a measurement and differs from run to
// run while the run's files do not. Written atomically; a missing or malformed file: nullopt.
inline constexpr std::string_view kCostDir = ".costs";
struct RunCost {
  double cpu_s = 0;
  double peak_rss_bytes = 0;
};
void write_run_cost(const SweepJob& job, const RunCost& cost);
std::optional<RunCost> read_run_cost(const SweepJob& job);

// Whether run_dir holds a finished run (its summary.csv, written last).
bool is_finished_run(const std::string& run_dir);
// The identity of a scenario.yaml text: FNV-1a 64 of the text with its top-level seed line left
// out, mixed with the seed. So the hash of every seed of one cell follows from one text:
// scenario_yaml_hash(text of seed s) == seeded_scenario_hash(scenario_yaml_hash_unseeded(any
// seed's text), s), and planning a grid costs one text per cell, not one per run.
std::uint64_t scenario_yaml_hash_unseeded(std::string_view yaml);
std::uint64_t seeded_scenario_hash(std::uint64_t unseeded, std::uint64_t seed);
std::uint64_t scenario_yaml_hash(std::string_view yaml);
// Whether the finished run in job.run_dir was made from the job's scenario (always, if its hash is 0).
bool made_from_scenario(const SweepJob& job);

// Pooled statistics of some runs, kStatistics order: exact from the runs' errors.bin when every
// run has one, else from their merged sketches. Each run must be finished; a run's missing or
// corrupt files, or a summary.csv that disagrees with its folder name or sample counts, is an
// InputError naming the file.
struct PooledRuns {
  std::array<BoxStats, kNumAllStatistics> stats;  ///< kAllStatistics order (opponents' n = 0 without them)
  // Whether the runs had opponents: their statistics have samples.
  bool has_opponents() const { return stats[kNumStatistics].summary.n > 0; }
  bool exact = true;  ///< the quantiles are exact (every run kept its samples)
  // The runs' report slots per statistic, summed (SummaryRow::report_times; 0 where a run's
  // summary.csv does not say), and the share of them scored.
  std::array<std::size_t, kNumAllStatistics> report_times{};
  double coverage(std::size_t statistic) const;
};
PooledRuns pool_runs(const std::vector<const SweepJob*>& runs);
// Whether every run kept its samples (errors.bin), so pooling them is exact.
bool runs_kept_samples(const std::vector<const SweepJob*>& runs);

// The rows of a sweep's summary: the jobs pooled per (variant, network, cell), in seed order,
// each row with its cell's axis values, in canonical order.
std::vector<SummaryRow> sweep_summary_rows(const std::vector<SweepJob>& jobs);
// The code that made finished runs, from their provenance.yaml (eval/provenance.hpp): per
// variant the label of its runs' code (RunIdentity::code_label). Every run must have been made by
// one build, and the runs of one variant with one set of plugin files: otherwise MixedProvenance
// naming two runs that differ and how, unless allow_mixed, when a variant of mixed runs gets a
// label "mixed: A | B" of its distinct identities.
std::map<std::string, std::string> runs_made_by(const std::vector<SweepJob>& runs, bool allow_mixed);
// Writes those rows as summary.csv at path atomically, with one column per axis (named by its
// key) between network and target_kind, and a last column made_by: the code that made the row's
// runs (runs_made_by; MixedProvenance unless allow_mixed).
void write_sweep_summary(const std::string& path, const std::vector<SweepJob>& jobs,
                         const std::vector<GridAxis>& axes = {}, bool allow_mixed = false);

// The finished runs of a sweep folder, for compare, report and plot.
struct SweepIndex {
  std::string dir;
  std::optional<SweepGrid> grid;               ///< the grid of DIR/sweep.yaml, if the folder has one
  std::vector<GridAxis> axes;                  ///< its axes; empty for a flat sweep
  std::vector<SweepJob> runs;                  ///< finished, in canonical order
  std::vector<std::string> unfinished;         ///< folders (relative to DIR/runs) of runs not finished
  std::map<std::string, std::string> made_by;  ///< per variant, the code of its finished runs (runs_made_by)

  std::vector<std::string> variants() const;  ///< in canonical order
  std::vector<std::string> networks() const;  ///< in canonical order
  std::vector<std::uint64_t> seeds(std::string_view variant, std::string_view network) const;
  bool has(std::string_view variant, std::string_view network) const;
  bool has_variant(std::string_view variant) const;
  // The finished runs of (variant, network), in seed order.
  std::vector<const SweepJob*> runs_of(std::string_view variant, std::string_view network) const;
  // The fewest and the most seeds of a (variant, network, cell) among the finished runs (0, 0
  // without runs).
  std::pair<std::size_t, std::size_t> seeds_per_cell() const;
  // The values of an axis that the finished runs hold, in the grid's order, each once.
  std::vector<std::string> values_of(std::string_view key) const;
};

// Lists the sweep in DIR: the jobs of DIR/sweep.yaml's grid if it exists (none finished while
// DIR/runs does not exist yet), else every DIR/runs/VARIANT-NETWORK-SEED folder. A missing DIR, or
// DIR/runs without DIR/sweep.yaml, is an InputError.
// The runs' code is checked (runs_made_by): runs made by different code are refused
// (MixedProvenance) unless allow_mixed_code.
SweepIndex scan_sweep(const std::string& dir, bool allow_mixed_code = false);

// KEY=VALUE slices (`--where`): the runs whose axis KEY has VALUE (equal as text or as numbers).
using Where = std::vector<std::pair<std::string, std::string>>;
// Parses "KEY=VALUE" given to `option`.
std::pair<std::string, std::string> parse_where(const std::string& option, const std::string& text);
// The index restricted to the slice; an unknown key or value is an InputError listing what the
// sweep has.
SweepIndex select_runs(const SweepIndex& index, const Where& where, const std::string& option = "--where");
// `where` with every axis of a one-at-a-time sweep that it leaves open (other than `except`)
// pinned to its baseline value: the cell the slice means. Unchanged for a product grid.
Where at_baseline(const SweepIndex& index, const Where& where, std::string_view except = {});
// Throws an InputError naming the axes that still hold more than one value (except `except`):
// the slice a comparison pools over must be one cell.
void require_one_cell(const SweepIndex& index, const std::string& command, std::string_view except = {});
// "KEY=VALUE,..." of a slice, for file names (cell_folder_name's escaping); empty for none.
std::string where_label(const Where& where);

// The samples of the runs, concatenated in their order, each run checked against its summary.csv;
// the runs must have kept them (errors.bin).
ErrorSamples pooled_samples(const std::vector<const SweepJob*>& runs);
// Those of every finished run of (variant, network), in seed order.
ErrorSamples pooled_samples(const SweepIndex& index, std::string_view variant, std::string_view network);

}  // namespace wmsim
