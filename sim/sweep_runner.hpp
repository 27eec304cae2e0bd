#pragma once
// Runs a sweep's grid (study/sweep.hpp) in parallel worker processes: one forked process per run,
// resumable, interruptible, one sweep per folder, progress on a terminal; then pools it.

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/provenance.hpp"
#include "study/sweep.hpp"

namespace wmsim {

enum class ProgressStyle {
  automatic,  ///< a live bar when the stream is a terminal, plain lines otherwise
  bar,        ///< "[#####-----] 12/150  8 %  2 running  ETA 40 s", redrawn in place
  lines,      ///< "[12/150] R-good-3 done (ETA 40 s)", one line per finished run
  none,
};

struct SweepOptions {
  std::string dir;    ///< the sweep folder DIR (created if needed)
  unsigned jobs = 0;  ///< worker processes; 0: the CPUs this process may run on (available_cpus)
  ProgressStyle progress = ProgressStyle::automatic;
  std::FILE* progress_stream = nullptr;  ///< nullptr: stderr
  bool keep_going = false;               ///< after a failed run, still start the remaining ones
  double term_grace_s = 5.0;             ///< on interruption, SIGKILL what SIGTERM has not ended by then
  double lock_wait_s = 3.0;              ///< how long to wait for the folder's lock (a killed sweep's dying workers)
  // A shard (`--shard K/N`): the jobs are one slice of the grid, other shards may run in the same
  // folder at the same time (the folder's lock is shared), and nothing is pooled.
  bool shard = false;
  // Finished runs without errors.bin count as stale (record level samples or more asked for), so
  // the pooled quantiles are exact.
  bool require_samples = false;
  // The code identity a run of the job would record now (sim/provenance.hpp code_identity): a
  // finished run whose provenance.yaml names other code (another build, another plugin file) is
  // stale and run again. Empty: the code is not compared.
  std::function<RunIdentity(const SweepJob&)> code_identity;
  // Keep finished runs made by other code instead of running them again (`--reuse-stale`): the
  // sweep says how many it kept and why they are stale. Runs of another scenario are rerun still.
  bool reuse_stale = false;
  // CPU seconds one run may take (`--cpu-limit`): past them the worker is stopped (RLIMIT_CPU,
  // SIGXCPU) and the run fails. 0: no limit.
  double run_cpu_limit_s = 0;
  // The grid, written to DIR/sweep.yaml once the folder's lock is held (a shard refuses a folder
  // whose sweep.yaml holds another grid); its axes are summary.csv's axis columns. No variants:
  // no sweep.yaml is written.
  SweepGrid grid;
};

// DIR/.sweep.lock: held exclusively by a sweep, --collect or a --slurm submission, shared by shards.
std::string sweep_lock_path(const std::string& dir);

// The CPUs this process may run on (its affinity mask, which Slurm and taskset restrict), at
// least 1.
unsigned available_cpus();

struct SweepResult {
  std::size_t total = 0;    ///< jobs in the grid
  std::size_t skipped = 0;  ///< already finished before this sweep, with the same scenario
  std::size_t stale = 0;    ///< finished before from another scenario or by other code, so run again
  // Why the stale runs were stale, each distinct reason with its count, in order of first sight.
  std::vector<std::pair<std::string, std::size_t>> stale_reasons;
  std::size_t reused_stale = 0;  ///< made by other code, kept because of reuse_stale
  std::size_t ran = 0;           ///< run (successfully) by this sweep
  std::size_t elsewhere = 0;     ///< a shard's runs found running in another process, left to it
  std::string summary_path;      ///< DIR/summary.csv; empty for a shard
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

// Runs the jobs, at most options.jobs at a time, one forked process per job. Each run that
// succeeds gets its cost (write_run_cost: the worker's CPU time and peak memory). Finished runs are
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

// `--collect`: pools the whole grid's jobs into DIR/summary.csv once every run is finished and
// was made from its job's scenario. Takes the folder's lock (no sweep or shard may be running).
// Otherwise throws SweepIncomplete, naming the missing runs (the first 20) and their count.
class SweepIncomplete : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
std::string collect_sweep(const std::vector<SweepJob>& jobs, const SweepOptions& options);

// `wmsim sweep DIR --status`: how far the sweep of DIR/sweep.yaml has got, wherever it runs.
struct SweepStatus {
  SweepGrid grid;  ///< DIR/sweep.yaml's
  std::size_t total = 0, finished = 0;
  std::size_t in_progress = 0;  ///< a run folder or RUN.partial exists, without summary.csv
  // Finished runs not made by this wmsim's build, or by a plugin file that has changed since (or
  // is gone), with the distinct reasons and their counts; they are counted in `finished` too.
  std::size_t stale = 0;
  std::vector<std::pair<std::string, std::size_t>> stale_reasons;
  bool plan_known = false;           ///< DIR/.sweep.plan holds this grid's plan, so changed scenarios are counted
  std::vector<std::string> started;  ///< their folders (relative to DIR/runs)
  bool summary = false;              ///< DIR/summary.csv exists (the grid was pooled)
  bool locked = false;               ///< a sweep, shard or collect holds DIR/.sweep.lock now
  bool lock_known = true;            ///< false: the lock could not be probed (a read-only folder)
};
SweepStatus sweep_status(const std::string& dir);

}  // namespace wmsim
