#pragma once
// The memory a run will need, estimated from its scenario before anything is built, so that a
// scenario too large for the machine is refused up front (exit 2, naming the keys that cost)
// instead of failing half-way with an allocation error.

#include <string>
#include <vector>

#include "core/params.hpp"
#include "sim/run.hpp"

namespace wmsim {

struct MemoryItem {
  std::string keys;  ///< what drives it, as scenario keys ("estimators.ball_pf.particles x robots.team")
  double bytes = 0;
};

struct MemoryEstimate {
  double total = 0;              ///< bytes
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

}  // namespace wmsim
