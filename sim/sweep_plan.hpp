#pragma once
// The one planner of a sweep, for the command line (`wmsim sweep`) and for `import wmsim`
// (wmsim.sweep): the grid from what the caller asked, every cell's scenario built and checked
// (keys, values, plugin parameters, the memory and CPU time the runs need), the jobs listed. A
// caller names its own options (SweepOptionNames), so each message speaks the caller's words.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "scenarios/scenario_io.hpp"
#include "study/design.hpp"
#include "study/sweep.hpp"

namespace wmsim {

// One axis as the caller gave it: the key and values as typed, and the whole option's text for
// messages (e.g. "sensors.vision.range=3,4").
struct SweepAxisRequest {
  std::string key;
  std::vector<std::string> values;  ///< each YAML
  std::string text;
};

// A space-filling design instead of axes (--design lhs:N --range KEY=LO:HI ...).
struct SweepDesignRequest {
  std::string text;        ///< the design as given, e.g. "lhs:30", for messages
  std::size_t points = 0;  ///< N
  std::uint64_t seed = 1;  ///< the design's own seed (--design-seed), apart from the runs' seeds
  std::vector<DesignRange> ranges;
  std::vector<std::string> range_texts;  ///< each range as given, for messages
};

struct SweepRequest {
  // The worlds: one, or one per value of the scenario axis (`world_labels`, non-empty then).
  std::vector<Scenario> worlds;
  std::vector<std::string> sources;          ///< each world's file, for messages
  std::vector<std::string> world_labels;     ///< the scenario axis' values; empty: no world axis
  std::vector<SweepAxisRequest> axes;        ///< in the order given
  bool one_at_a_time = false;                ///< the axes vary one at a time (--vary)
  std::optional<SweepDesignRequest> design;  ///< a design of points instead of axes
  std::vector<std::string> set_texts;        ///< KEY=VALUE given fixed values (--set), as typed
  std::optional<std::string> duration;       ///< a duration given apart from the axes, as typed
  std::vector<std::string> variants;         ///< empty: the thesis's ten
  std::vector<std::string> networks = {"good", "medium", "bad"};
  std::uint64_t seeds = 20;  ///< how many seeds: first_seed, first_seed + 1, ...
  std::uint64_t first_seed = 1;
  double max_memory_bytes = 0;  ///< the memory the runs that run at once may need
  unsigned concurrent = 1;      ///< how many of the grid's runs run at once
  double max_time_s = 0;        ///< the CPU time one run may need
  SweepOptionNames names;
};

// The grid, the checked scenario of each variant, network and cell (seed 0) and the jobs.
struct SweepPlan {
  SweepGrid grid;
  std::vector<SweepJob> jobs;  ///< every job of the grid
  std::map<std::tuple<std::string, std::string, std::size_t>, Scenario> scenarios;

  // The scenario job `j` runs: its cell's, with its seed.
  Scenario scenario_of(const SweepJob& j) const;
};

// The values of --grid KEY=V1,V2,... (and a design's levels): split at the commas outside
// brackets, braces and quotes, so a value may be a YAML list or a quoted text; an empty value is an
// InputError naming `option`.
std::vector<std::string> split_axis_values(const std::string& option, const std::string& text);

// A design from its text ("lhs:N"), its ranges ("KEY=LO:HI" or levels "KEY=A,B,..." each) and its seed; InputError
// naming the option as the caller spells it for a design or range it cannot read.
SweepDesignRequest design_request(const std::string& text, const std::vector<std::string>& ranges, std::uint64_t seed,
                                  const SweepOptionNames& names);

// The most runs one plan holds (a grid past it is refused, its product named).
inline constexpr std::size_t kMaxSweepRuns = 5000000;

// Plans the sweep into `out`. Bad requests are InputErrors naming the option as the caller spells
// it. Past a second of planning, a progress line on stderr each second.
SweepPlan plan_sweep(const SweepRequest& request, const std::string& out);

// Sets each job's scenario_hash to what its run will write as its scenario.yaml
// (scenario_yaml_hash): a finished run made from anything else is stale. One YAML text per cell.
void hash_scenarios(SweepPlan& plan);

// Applies key=value as --set does, the message naming `option` (the option the user typed) instead.
void apply_option(Scenario& s, const std::string& option, const std::string& key, const std::string& value);

// An axis value in one spelling: a YAML list or mapping in flow form with single spaces, a scalar
// as written (so [1,2] and [1, 2] are one value).
std::string canonical_yaml_value(const std::string& option, const std::string& value);

}  // namespace wmsim
