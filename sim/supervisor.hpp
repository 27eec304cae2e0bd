#pragma once
// Supervised runs: a run that uses a plugin (its variant's world model or its opponent tracker)
// runs in a child process that its supervisor, the calling process, watches. A plugin can then
// neither hang the run, nor crash or end the calling process (the wmsim program, a sweep's
// worker, the Python interpreter of `import wmsim`), nor leave a folder that looks finished:
//
// - every call into a plugin is announced in memory shared with the supervisor (WatchedCall): the
//   call, the robot, the simulated time and the wall time it started;
// - a call still running past the budget (RunConfig::plugin_call_budget_s) is ended by SIGKILL;
// - a child that dies by a signal (SIGSEGV, SIGABRT of std::terminate, a stack overflow), or ends
//   without finishing the run (a plugin's exit(0) or os._exit(0)), is reported with what it was
//   doing;
// - SIGINT or SIGTERM to the supervisor (should_stop) is passed on, and a child that does not stop
//   within a second (a plugin busy in a call) is killed.
// Each of these is a PluginError (or RunInterrupted for a signal), one line naming the plugin,
// the variant or tracker, the robot, the call and the simulated time; the run's folder is removed.

#include <string>

#include "wmsim/types.hpp"
#include "sim/run.hpp"

namespace wmsim {

// Whether a run of `scenario` calls plugin code (and so is supervised).
bool run_uses_plugin(const Scenario& scenario);

// Runs `run` (run_scenario's work, in process) in a supervised child process and returns its
// result, read back from the finished folder. Used by run_scenario for runs that use plugins.
RunResult run_supervised(const Scenario& scenario, const RunConfig& config,
                         RunResult (*run)(const Scenario&, const RunConfig&));

// Where plugin calls are made from: "plugin P", "variant V" or "opponent tracker N", and the
// robot's name. Registered once per guard; -1 when the process is not supervised.
int watch_site(const std::string& plugin, const std::string& what, const std::string& robot);

// Announces one call into a plugin for its lifetime (nothing when site is -1).
class WatchedCall {
 public:
  WatchedCall(int site, const char* call, TimeNs t);
  ~WatchedCall();
  WatchedCall(const WatchedCall&) = delete;
  WatchedCall& operator=(const WatchedCall&) = delete;

 private:
  bool active_ = false;
};

}  // namespace wmsim
