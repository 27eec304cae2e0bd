#pragma once
// The memory a run will need, estimated from its scenario before anything is built, so that a
// scenario too large for the machine is refused up front (exit 2, naming the keys that cost)
// instead of failing half-way with an allocation error.

#include <string>
#include <vector>

#include "model/params.hpp"
#include "sim/run.hpp"

namespace wmsim {

struct MemoryItem {
  std::string keys;  ///< what drives it, as scenario keys ("estimators.ball_pf.particles x robots.team")
  double bytes = 0;
};

struct MemoryEstimate {
  double total = 0;               ///< bytes
  std::vector<MemoryItem> items;  ///< the parts, largest first
};

// An upper bound of one run's peak memory: the world models of every robot, the error samples
// the evaluator keeps for the run's duration (and their copies when summarized and written), and
// a fixed base for the program, the physics and the recorders' buffers.
MemoryEstimate estimate_run_memory(const Scenario& s);

// Half the machine's physical memory: the default limit of one run (or of a sweep's concurrent
// runs together).
double default_memory_limit();

// "800M", "16G", "2.5G", "1T", "500000000": bytes (K, M, G, T are powers of 1024); InputError
// naming the option otherwise.
double parse_memory_size(const std::string& option, const std::string& text);
// "1.5 GiB".
std::string format_bytes(double bytes);

// InputError when `concurrent` runs of the scenario would together exceed limit_bytes: names the
// estimate, the limit, the costliest keys and the option that raises the limit.
void check_run_memory(const Scenario& s, double limit_bytes, unsigned concurrent = 1);

// The CPU seconds a run of `s` takes on one core, roughly (an upper estimate for the machines
// wmsim is measured on): periods x robots x its world model's work, and physics steps x bodies.
double estimate_run_seconds(const Scenario& s);
// The default limit of check_run_time: 24 hours of CPU for one run.
inline constexpr double kDefaultRunTimeLimitS = 24.0 * 3600.0;
// Refuses (InputError) a run estimated to take more than limit_s, naming the keys that cost and
// the option that raises the limit (--max-hours).
void check_run_time(const Scenario& s, double limit_s);

}  // namespace wmsim
