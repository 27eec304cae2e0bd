#pragma once
// Sweeps (DESIGN.md, `wmsim sweep`): the grid variant x network x seed, its run folders and the
// pooled summary. Running the grid (worker processes, signals, the lock, progress) is the
// application's job: sim/sweep_runner.hpp.
//
// Layout: DIR/runs/VARIANT-NETWORK-SEED/ per run (its summary.csv marks it finished) and
// DIR/summary.csv over all seeds, one row per variant x network x statistic, ordered by variant
// (thesis order O, P, Q, R, RB, S, SB, SC, SD, T; other names after, alphabetically), network
// (good, medium, bad; others after, alphabetically) and statistic (eval/samples.hpp). The pooled
// statistics come from the runs' errors.bin, concatenated in seed order, so the file is
// byte-identical whatever the worker count and however often the sweep was interrupted.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/variants.hpp"
#include "eval/samples.hpp"

namespace wmsim {

struct SweepJob {
  std::string variant;
  std::string network;
  std::uint64_t seed = 0;
  std::string run_dir;  ///< DIR/runs/VARIANT-NETWORK-SEED
  // The scenario.yaml the run writes, if known: a finished run whose scenario.yaml differs (the
  // scenario, an override or a default changed since) is stale and run again. Empty: any
  // finished run counts.
  std::string scenario;

  std::string name() const;  ///< VARIANT-NETWORK-SEED, e.g. "R-good-3"
};

// "R-good-3".
std::string run_name(std::string_view variant, std::string_view network, std::uint64_t seed);

// Sort ranks: the thesis order of variants (core/variants.hpp variant_rank), and good < medium <
// bad; unknown names rank after.
int network_rank(std::string_view network);
// Orders by (variant, network, seed) as above.
bool canonical_less(std::string_view variant_a, std::string_view network_a, std::uint64_t seed_a,
                    std::string_view variant_b, std::string_view network_b, std::uint64_t seed_b);

// The grid's jobs under dir, in canonical order. Names must be non-empty letters, digits or '_'
// (the '-' separates the parts of a run's folder name); duplicates and empty lists are
// InputErrors.
std::vector<SweepJob> make_sweep_jobs(const std::string& dir, const std::vector<std::string>& variants,
                                      const std::vector<std::string>& networks,
                                      const std::vector<std::uint64_t>& seeds);

// Whether run_dir holds a finished run (its summary.csv, written last).
bool is_finished_run(const std::string& run_dir);
// Whether the finished run in job.run_dir was made from job.scenario (always, if that is empty).
bool made_from_scenario(const SweepJob& job);

// Pools the jobs' errors.bin per (variant, network), in seed order, and writes summary.csv at
// path atomically. Each run must be finished; a run's missing or corrupt summary.csv or
// errors.bin, or one whose summary.csv disagrees with its folder name or sample counts, is an
// InputError naming the file.
void write_sweep_summary(const std::string& path, const std::vector<SweepJob>& jobs);

// The finished runs found under DIR/runs, for compare and report.
struct SweepIndex {
  std::string dir;
  std::vector<SweepJob> runs;         ///< finished, in canonical order
  std::vector<std::string> unfinished;///< names of run folders without summary.csv

  std::vector<std::string> variants() const;  ///< in canonical order
  std::vector<std::string> networks() const;  ///< in canonical order
  std::vector<std::uint64_t> seeds(std::string_view variant, std::string_view network) const;
  bool has(std::string_view variant, std::string_view network) const;
};

// Lists DIR/runs. A missing DIR or DIR/runs is an InputError; folders whose names are not
// VARIANT-NETWORK-SEED are ignored.
SweepIndex scan_sweep(const std::string& dir);

// The samples of every finished run of (variant, network), concatenated in seed order.
ErrorSamples pooled_samples(const SweepIndex& index, std::string_view variant, std::string_view network);

}  // namespace wmsim
