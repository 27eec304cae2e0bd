#pragma once
// `wmsim benchmark` (docs/benchmark.md): a fixed, versioned suite of worlds, networks and
// evaluation seeds, run for the entries (built-in or plugin variants) and a reference, and judged
// into one scorecard.
//
// The suite is data: scenarios/suites/NAME.yaml, built into the program (scenarios/shipped.hpp),
// or a file given with --suite. Its version changes whenever anything in it changes; a scorecard
// names the suite's name, version and the SHA-256 of its text.
//
// The scorecard (DIR/scorecard.md for people, DIR/scorecard.json for tools, schema
// "wmsim-scorecard 1") holds per entry, world, network and target the median over seeds of the
// per-run medians, the mean of the per-run means and the median of the per-run 95th percentiles,
// each with its interval over the seeds (sign-test intervals for the medians, Student t for the
// mean); the paired verdict against the reference by the rule of `wmsim report` (per-seed
// differences of the per-run medians, signed-rank tests against the suite's margin, Holm's
// correction over the entry's cells); the coverage; the consistency over runs (the share of report
// times whose ANEES over the seeds lies in its band); and the one-number score defined in it. It
// depends on nothing but the runs, so it is byte-identical for the same build, plugins and suite.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "eval/statistics.hpp"
#include "study/plot.hpp"
#include "study/report.hpp"  // kTuningSeeds: no benchmark seed may fall in it

namespace wmsim {

inline constexpr std::string_view kScorecardSchema = "wmsim-scorecard 1";

struct BenchmarkWorld {
  std::string name;  ///< a shipped scenario's name (scenarios/NAME.yaml)
  std::string why;   ///< why it is in the suite
};

struct BenchmarkSuite {
  std::string name;
  long long version = 0;
  std::vector<BenchmarkWorld> worlds;
  std::vector<std::string> networks;
  std::uint64_t first_seed = 0, last_seed = 0;  ///< evaluation seeds first..last
  double duration = 0;                          ///< simulated seconds per run
  double margin = 0;                            ///< practical margin, a share of the reference's median
  double alpha = 0.05;                          ///< family-wise error rate of an entry's verdicts
  double min_coverage = 0;                      ///< a cell scored at fewer report times is marked
  double max_cpu_s = 0;                         ///< CPU seconds one run may take
  std::string source;                           ///< where it was read from, for messages
  std::string sha256;                           ///< of its text
};

// Reads a suite; anything missing, unknown or out of range is an InputError naming the source,
// line and column, the key, the value and what is allowed. Worlds must be shipped scenarios, and
// the seeds must not meet the tuning split.
BenchmarkSuite parse_benchmark_suite(std::string_view text, const std::string& source);
// The shipped suite of that name (default: the one shipped suite, "wmsim-bench").
BenchmarkSuite shipped_benchmark_suite(std::string_view name = "wmsim-bench");
// What `wmsim benchmark --list` prints.
std::string benchmark_suite_listing(const BenchmarkSuite& suite);

struct ScorecardRequest {
  std::vector<std::string> entries;  ///< variants, in the order given
  std::string reference;
  // A failed entry's first failure line (from the sweep), by variant; an entry with unfinished
  // runs and no line here is failed with "N of M runs not finished".
  std::map<std::string, std::string> failures;
};

struct Scorecard {
  std::string markdown, json;
  BenchmarkRatioFigure ratios;  ///< figures/benchmark-ratios.png
  // Per entry (not the reference) with a score: its name and score.
  std::vector<std::pair<std::string, Interval>> scores;
};

// The scorecard of the benchmark sweep in dir (its sweep.yaml grid: the suite's worlds as the
// scenario axis). InputError if dir holds no such sweep.
Scorecard make_scorecard(const std::string& dir, const BenchmarkSuite& suite, const ScorecardRequest& request);
// Writes DIR/scorecard.md, DIR/scorecard.json and DIR/figures/benchmark-ratios.png atomically.
Scorecard write_scorecard(const std::string& dir, const BenchmarkSuite& suite, const ScorecardRequest& request);

// The cost of the entries, apart from the scorecard because it is measured (it differs from
// machine to machine and run to run, the scorecard does not): per entry and world, the median and
// the largest CPU seconds per simulated second of its runs and their largest peak memory, from
// DIR/.costs/ (write_run_cost), in DIR/cost.md and DIR/cost.json (schema "wmsim-cost 1"). Runs
// without a cost (made before costs were kept, or pooled from elsewhere) are counted apart.
// With figures/benchmark-cost.png: each entry's score (from `card`) against its median cost.
// Returns the markdown's path.
std::string write_cost(const std::string& dir, const BenchmarkSuite& suite, const ScorecardRequest& request,
                       const Scorecard& card);

}  // namespace wmsim
