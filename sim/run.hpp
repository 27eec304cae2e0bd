#pragma once
// One run: wires the physics, sensors, network, world models and evaluator together in a
// discrete-event loop over simulated time, and records what the record level asks for.

#include <stdexcept>
#include <string>

#include "model/params.hpp"
#include "eval/samples.hpp"

namespace wmsim {

// What a run keeps (README "Outputs of a run"): summary (scenario.yaml, summary.csv,
// errors.sketch), samples (and errors.bin, every error sample), errors (and errors.csv,
// truth.csv, estimates.csv), full (and sensors.csv, messages.csv), particles (and particles.csv).
enum class RecordLevel { summary, samples, errors, full, particles };
WMSIM_ENUM_NAMES(RecordLevel, "summary", "samples", "errors", "full", "particles");

// Parses summary|samples|errors|full|particles; throws InputError otherwise.
RecordLevel parse_record_level(const std::string& s);
inline std::string_view to_string(RecordLevel level) { return enum_name(level); }

struct RunConfig {
  // The run folder. The run is built in out_dir.partial/ (locked while the run lives) and renamed
  // to out_dir when complete; an existing out_dir must hold an earlier run's files only, and is
  // removed when the run starts (base/files.hpp StagedFolder). Created with its parents.
  std::string out_dir;
  RecordLevel record = RecordLevel::full;
  // Polled once per period: when it returns true the run stops, removes its unfinished files and
  // throws RunInterrupted. Empty: never.
  bool (*should_stop)() = nullptr;
  // Refuse (InputError) a scenario whose estimated memory (sim/memory.hpp) exceeds this many
  // bytes; 0: default_memory_limit().
  double max_memory_bytes = 0;
  // Refuse (InputError) a scenario estimated to take more CPU than this (sim/memory.hpp
  // estimate_run_seconds); 0: kDefaultRunTimeLimitS.
  double max_time_s = 0;
  // Wall-clock limit of one call of a plugin's world model or opponent tracker (sim/plugins.hpp),
  // s: a call still running then is ended (sim/supervisor.hpp).
  double plugin_call_budget_s = 10.0;
  // A run that uses a plugin runs in a supervised child process (sim/supervisor.hpp), so that the
  // plugin can neither hang nor crash the caller. false: in this process (the budget is then only
  // checked when a call returns).
  bool supervise_plugins = true;
  // Threads that share out the robots' sensors and world models within each period (this one
  // included); at most the team's size, and 1 when a plugin's model runs. Every output is the same
  // for every count.
  int threads = 1;
  // true: every period's loops are shared among the threads; false (`run` without --threads):
  // a loop is shared only while its own timing says it gains (ThreadTeam::Gauge), so a small world
  // is not slowed by handing out work shorter than the handing.
  bool always_share = true;
};

class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunResult {
  long long periods = 0;  ///< period ticks simulated
  long long physics_steps = 0;
  std::vector<SummaryRow> summary;  ///< what summary.csv holds
};

// Runs the scenario to its duration (in a supervised child process when it uses a plugin). A pure function of
// (scenario, record level): the files in out_dir are byte-identical for the same inputs. out_dir appears under its real
// name only when the run is complete; an interrupted or failed run leaves neither it nor the earlier run there.
RunResult run_scenario(const Scenario& scenario, const RunConfig& config);

}  // namespace wmsim
