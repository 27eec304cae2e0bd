#pragma once
// Sweeps (DESIGN.md, `wmsim sweep`): the grid variant x network x seed, run in parallel worker
// processes, resumable, then pooled into one summary.
//
// Layout: DIR/runs/VARIANT-NETWORK-SEED/ per run (its summary.csv marks it finished) and
// DIR/summary.csv over all seeds, one row per variant x network x statistic, ordered by variant
// (thesis order O, P, Q, R, RB, S, SB, SC, SD, T; other names after, alphabetically), network
// (good, medium, bad; others after, alphabetically) and statistic (eval/samples.hpp). The pooled
// statistics come from the runs' errors.bin, concatenated in seed order, so the file is
// byte-identical whatever the worker count and however often the sweep was interrupted.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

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

// Sort ranks: the thesis order of variants, and good < medium < bad; unknown names rank after.
int variant_rank(std::string_view variant);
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

enum class ProgressStyle {
  automatic,   ///< a live bar when the stream is a terminal, plain lines otherwise
  bar,    ///< "[#####-----] 12/150  8 %  2 running  ETA 40 s", redrawn in place
  lines,  ///< "[12/150] R-good-3 done (ETA 40 s)", one line per finished run
  none,
};

struct SweepOptions {
  std::string dir;                 ///< the sweep folder DIR (created if needed)
  unsigned jobs = 0;               ///< worker processes; 0: std::thread::hardware_concurrency()
  ProgressStyle progress = ProgressStyle::automatic;
  std::FILE* progress_stream = nullptr;  ///< nullptr: stderr
  bool keep_going = false;         ///< after a failed run, still start the remaining ones
  double term_grace_s = 5.0;       ///< on interruption, SIGKILL what SIGTERM has not ended by then
  double lock_wait_s = 3.0;        ///< how long to wait for the folder's lock (a killed sweep's dying workers)
};

struct SweepResult {
  std::size_t total = 0;    ///< jobs in the grid
  std::size_t skipped = 0;  ///< already finished before this sweep, with the same scenario
  std::size_t stale = 0;    ///< finished before with another scenario, so run again
  std::size_t ran = 0;      ///< run (successfully) by this sweep
  std::string summary_path; ///< DIR/summary.csv
};

// Thrown when SIGINT or SIGTERM stopped the sweep; the CLI exits non-zero (128 + signal_number
// by convention).
class SweepInterrupted : public std::runtime_error {
 public:
  SweepInterrupted(int signal_number, const std::string& what) : std::runtime_error(what), signal_(signal_number) {}
  int signal_number() const { return signal_; }

 private:
  int signal_;
};

// Runs one job inside a forked worker process; returns its exit status (0: success). It must
// leave a finished run (summary.csv) in job.run_dir, which exists and is empty when it starts.
// An InputError thrown by it ends the worker with status 2, any other exception with 1; the
// message goes back to the sweep.
using SweepCallback = std::function<int(const SweepJob&)>;

// Runs the jobs, at most options.jobs at a time, one forked process per job. Finished runs are
// skipped; a run folder without summary.csv is cleared and rerun. A failed run (non-zero exit
// status, a signal, or no summary.csv) stops new starts (unless keep_going), lets the running
// ones finish, and then the sweep throws: an InputError when a run failed on bad input (status
// 2), else std::runtime_error, naming the runs and their messages. SIGINT or SIGTERM: the
// workers get SIGTERM, are waited for, their runs stay unfinished (the next sweep reruns them),
// and SweepInterrupted is thrown. DIR/summary.csv is removed at the start and written again, by
// write_sweep_summary, only when every run has finished.
//
// Only one sweep at a time may use a folder (DIR/.sweep.lock; a second is an InputError). The
// workers die with the sweep (PR_SET_PDEATHSIG), also when it is killed outright, so running the
// sweep again resumes at once. The process must not be multi-threaded when it calls this (fork).
SweepResult run_sweep(const std::vector<SweepJob>& jobs, const SweepOptions& options, const SweepCallback& run_job);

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
