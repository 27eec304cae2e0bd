#include "sim/sweep_plan.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "base/errors.hpp"
#include "estimators/world_model.hpp"
#include "model/variants.hpp"
#include "sim/memory.hpp"
#include "sim/plugins.hpp"

namespace wmsim {

// Applies key=value as --set does, the message naming the option the user typed instead.
void apply_option(Scenario& s, const std::string& option, const std::string& key, const std::string& value) {
  try {
    // A plugin's parameter set here is refused (if it is) as this option's.
    apply_override(s, key + "=" + value, option + (option.find('=') == std::string::npos ? "=" : " ") + value);
  } catch (const InputError& e) {
    std::string msg = e.what();
    const std::string prefix = "--set " + key + "=" + value + ": ";
    if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
    throw InputError(option + " " + value + ": " + msg);
  }
}

// An axis value in one spelling: a YAML list or mapping in flow form with single spaces, a
// scalar as written.
std::string canonical_yaml_value(const std::string& option, const std::string& value) {
  if (value.empty() || (value.front() != '[' && value.front() != '{')) return value;
  try {
    const YAML::Node n = YAML::Load(value);
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.good() ? std::string(e.c_str()) : value;
  } catch (const YAML::Exception& e) {
    throw InputError(option + ": " + value + " is not valid YAML: " + e.msg);
  }
}

Scenario SweepPlan::scenario_of(const SweepJob& j) const {
  Scenario s = scenarios.at({j.variant(), j.network(), j.cell});
  s.seed = j.seed;
  return s;
}

void hash_scenarios(SweepPlan& plan) {
  // The jobs come in canonical order, each cell's seeds one after another: a cell's text is made
  // when its first job comes.
  const SweepJob* previous = nullptr;
  std::uint64_t unseeded = 0;
  for (SweepJob& job : plan.jobs) {
    if (!previous || job.cell != previous->cell || job.variant() != previous->variant() ||
        job.network() != previous->network()) {
      unseeded =
          scenario_yaml_hash_unseeded(scenario_to_yaml(plan.scenarios.at({job.variant(), job.network(), job.cell})));
    }
    job.scenario_hash = seeded_scenario_hash(unseeded, job.seed);
    previous = &job;
  }
}

namespace {

// The baselines of a one-at-a-time design: each axis's value in the scenario
// (set_one_at_a_time_baselines).
std::vector<std::string> axis_keys(const SweepGrid& grid) {
  std::vector<std::string> keys;
  for (const GridAxis& axis : grid.axes) keys.push_back(axis.key);
  return keys;
}

void set_baseline(SweepGrid& grid, const Scenario& scenario, const std::string& vary_option) {
  for (const GridAxis& axis : grid.axes) {
    // An unknown key is reported as --set reports it (with the keys allowed there).
    Scenario probe = scenario;
    apply_option(probe, vary_option + " " + axis.key, axis.key, axis.values.front());
  }
  set_one_at_a_time_baselines(grid, scenario_values_yaml(scenario, axis_keys(grid)));
}

// A variant or network preset may set a varied key itself; the design has one baseline, so a
// baseline cell whose value differs from it is refused.
void check_baseline(const SweepGrid& grid, const Scenario& s, const std::string& variant, const std::string& network,
                    const std::string& vary_option, const std::string& grid_option) {
  const std::vector<std::string> values = scenario_values_yaml(s, axis_keys(grid));
  for (std::size_t i = 0; i < grid.axes.size(); ++i) {
    const std::string& here = values[i];
    const std::string& base = grid.baseline[i];
    if (!same_axis_value(here, base)) {
      throw InputError(vary_option + " " + grid.axes[i].key + ": variant " + variant + " on network " + network +
                       " has " + here + ", the scenario " + base +
                       "; a one-at-a-time design needs one baseline value (vary it with " + grid_option + " instead)");
    }
  }
}

}  // namespace

std::vector<std::string> split_axis_values(const std::string& option, const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  const auto trimmed = [](const std::string& s) {
    const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if ((c == '"' || c == '\'') && trimmed(cur).empty()) {
      quote = c;  // a quoted YAML scalar (a quote inside a plain one, as in o'neil, is a letter)
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(trimmed(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(trimmed(cur));
  for (const auto& v : out) {
    if (v.empty()) throw InputError(option + ": an empty value in the list");
  }
  return out;
}

SweepDesignRequest design_request(const std::string& text, const std::vector<std::string>& range_texts,
                                  std::uint64_t seed, const SweepOptionNames& names) {
  SweepDesignRequest d;
  d.text = text;
  d.seed = seed;
  const std::string option = names.design + " " + text;
  const auto whole = [](const std::string& s, long long& n) {
    const auto res = std::from_chars(s.data(), s.data() + s.size(), n);
    return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
  };
  long long n = 0;
  if (text.rfind("lhs:", 0) != 0 || !whole(text.substr(4), n) || n < 2 || n > 100000) {
    throw InputError(option + ": allowed: lhs:N (a Latin hypercube of N points, N from 2 to 100000)");
  }
  d.points = static_cast<std::size_t>(n);
  for (const std::string& r : range_texts) {
    const auto eq = r.find('='), colon = r.rfind(':');
    const auto bad = [&](const std::string& why) {
      return InputError(names.range + " " + r + ": " + why +
                        "; expected KEY=LO:HI (two numbers, LO below HI) or KEY=A,B,... (two levels or more)");
    };
    if (eq != std::string::npos && eq > 0 && r.find(',', eq) != std::string::npos) {
      // Levels: split at the commas outside brackets, as an axis's values are.
      DesignRange range{r.substr(0, eq), 0, 1, false, split_axis_values(names.range + " " + r, r.substr(eq + 1))};
      if (range.levels.size() < 2) throw bad("one level only");
      std::set<std::string> seen;
      for (const std::string& level : range.levels) {
        if (!seen.insert(level).second) throw bad("the level '" + level + "' is given twice");
      }
      d.ranges.push_back(range);
      d.range_texts.push_back(r);
      continue;
    }
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos || colon < eq) throw bad("not KEY=LO:HI");
    const std::string lo = r.substr(eq + 1, colon - eq - 1), hi = r.substr(colon + 1);
    const auto number = [&](const std::string& s) {
      double x = 0;
      const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
      if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(x)) {
        throw bad("'" + s + "' is not a number");
      }
      return x;
    };
    DesignRange range{r.substr(0, eq), number(lo), number(hi), false, {}};
    if (!(range.lo < range.hi)) throw bad(lo + " is not below " + hi);
    d.ranges.push_back(range);
    d.range_texts.push_back(r);
  }
  return d;
}

SweepPlan plan_sweep(const SweepRequest& r, const std::string& out) {
  SweepPlan plan;
  const std::vector<Scenario>& worlds = r.worlds;
  const std::vector<std::string>& sources = r.sources;
  if (worlds.empty() || worlds.size() != sources.size() ||
      (!r.world_labels.empty() && r.world_labels.size() != worlds.size())) {
    throw std::invalid_argument("plan_sweep: one source per world, and one label per world or none");
  }
  const bool world_axis = !r.world_labels.empty();  // then axis 0
  if (world_axis) plan.grid.axes.push_back(GridAxis{std::string(kScenarioAxis), r.world_labels});
  const std::map<std::string, std::string> reserved = {{"estimators.variant", r.names.variants},
                                                       {"network.condition", r.names.networks},
                                                       {"seed", r.names.seeds},
                                                       {std::string(kScenarioAxis), r.names.scenarios}};
  const bool vary = r.one_at_a_time;
  if (vary && world_axis) {
    throw InputError("sweep: " + r.names.vary + " cannot be combined with " + r.names.scenarios +
                     " (a one-at-a-time design varies each key from the one scenario's value; sweep another world "
                     "by giving its file as SCENARIO)");
  }
  std::vector<SweepAxisRequest> axes = r.axes;  // with a design: its ranges' values
  if (r.design) {
    const SweepDesignRequest& d = *r.design;
    if (vary || !r.axes.empty()) {
      throw InputError("sweep: " + r.names.design + " " + d.text + " cannot be combined with " + r.names.grid + " or " +
                       r.names.vary + " (the design's points are its cells)");
    }
    if (world_axis) {
      throw InputError("sweep: " + r.names.design + " " + d.text + " cannot be combined with " + r.names.scenarios +
                       " (sweep the design once per world)");
    }
    if (d.ranges.empty())
      throw InputError(r.names.design + " " + d.text + ": give each key's range with " + r.names.range);
    // A key that takes whole numbers only (a particle count) gets whole numbers: the scenario's own
    // parser tells, refusing a fractional value inside the range and taking its rounding.
    std::vector<DesignRange> ranges = d.ranges;
    for (std::size_t j = 0; j < ranges.size(); ++j) {
      DesignRange& g = ranges[j];
      const std::string option = r.names.range + " " + d.range_texts[j];
      const auto text = [](double x) {
        char buf[40];
        return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
      };
      Scenario s = worlds[0];
      if (!g.levels.empty()) {
        for (const std::string& level : g.levels) apply_option(s, option, g.key, level);  // each, or its error
        continue;
      }
      apply_option(s, option, g.key, text(g.lo));  // the key and both ends, or the key's own error
      apply_option(s, option, g.key, text(g.hi));
      try {
        apply_option(s, option, g.key, text(g.lo + 0.3713 * (g.hi - g.lo)));
      } catch (const InputError&) {
        g.integer = true;
      }
    }
    const auto values = latin_hypercube_values(ranges, d.points, d.seed);
    for (std::size_t j = 0; j < d.ranges.size(); ++j) axes.push_back({d.ranges[j].key, values[j], d.range_texts[j]});
    plan.grid.points = d.text + ", design seed " + std::to_string(d.seed);
  }
  const std::string& axis_option = vary ? r.names.vary : r.design ? r.names.range : r.names.grid;
  for (const SweepAxisRequest& given : axes) {
    const std::string& text = given.text;
    // The key in its canonical form (robots.team[0].x is robots.team.0.x), so no axis hides another.
    GridAxis axis{canonical_key_path(given.key), given.values};
    if (axis.key.empty()) {
      throw InputError(axis_option + " " + text + ": expected KEY=V1,V2,... (KEY a scenario key path as for " +
                       r.names.set + ")");
    }
    // One spelling per value: a list or mapping in YAML's flow form ([1,2] and [1, 2] are one).
    for (std::string& v : axis.values) v = canonical_yaml_value(axis_option + " " + text, v);
    // A key given a value by --set or --duration and made an axis too: the axis would win silently.
    for (const std::string& set : r.set_texts) {
      const auto set_eq = set.find('=');
      if (set_eq != std::string::npos && canonical_key_path(set.substr(0, set_eq)) == axis.key) {
        throw InputError(r.names.set + " " + set + ": " + axis.key + " is an axis of the sweep too (" + axis_option +
                         " " + text + "); give its values there only");
      }
    }
    if (axis.key == "duration" && r.duration) {
      throw InputError(r.names.duration + " " + *r.duration + ": duration is an axis of the sweep too (" + axis_option +
                       " " + text + "); give its values there only");
    }
    if (auto res = reserved.find(axis.key); res != reserved.end()) {
      throw InputError(axis_option + " " + text + ": " + axis.key + " is an axis of every sweep; give it with " +
                       res->second);
    }
    plan.grid.axes.push_back(std::move(axis));
  }
  plan.grid.variants = r.variants.empty() ? thesis_variant_names() : r.variants;
  plan.grid.networks = r.networks;
  if (r.seeds < 1) throw InputError(r.names.seeds + " " + std::to_string(r.seeds) + ": allowed: 1 or more");
  if (r.first_seed < 1) throw InputError(r.names.seeds + ": the first seed is 1 or more");
  for (std::uint64_t i = 0; i < r.seeds; ++i) plan.grid.seeds.push_back(r.first_seed + i);
  if (vary) set_baseline(plan.grid, worlds[0], r.names.vary);
  check_grid(plan.grid, r.names);
  // Counted before anything is built: a grid past the bound is refused, with its product.
  {
    const double runs = static_cast<double>(plan.grid.variants.size()) *
                        static_cast<double>(plan.grid.networks.size()) * static_cast<double>(plan.grid.cells()) *
                        static_cast<double>(plan.grid.seeds.size());
    if (runs > kMaxSweepRuns) {
      std::string product = std::to_string(plan.grid.variants.size()) + " variants x " +
                            std::to_string(plan.grid.networks.size()) + " networks x " +
                            std::to_string(plan.grid.cells()) + " cells";
      if (!plan.grid.axes.empty()) {
        product += " (";
        for (std::size_t i = 0; i < plan.grid.axes.size(); ++i) {
          product += (i ? " x " : "") + std::to_string(plan.grid.axes[i].values.size()) + " " + plan.grid.axes[i].key;
        }
        product += ")";
      }
      product += " x " + std::to_string(plan.grid.seeds.size()) + " seeds";
      char n[32];
      std::snprintf(n, sizeof n, "%.4g", runs);
      throw InputError("sweep: the grid has " + product + " = " + n + " runs; at most " +
                       std::to_string(kMaxSweepRuns) + " are planned at once (split it: " + r.names.variants + ", " +
                       r.names.networks + " or fewer values per axis)");
    }
  }

  // Every scenario of the grid (each variant, network and cell) is checked before the first run
  // starts, so a bad grid fails at once, naming the option the user typed; so is the memory the
  // runs need together.
  const std::size_t cells = plan.grid.cells();
  const unsigned together = static_cast<unsigned>(std::min<std::size_t>(r.concurrent, plan.grid.runs()));
  // Cells are numbered with the first axis slowest, so with the world axis first each world's
  // cells are one consecutive block.
  const std::size_t cells_per_world = cells / worlds.size();
  // Planning a large grid takes a while: past a second, a line on stderr each second says how far.
  const auto plan_start = std::chrono::steady_clock::now();
  auto last_said = plan_start;
  const std::size_t to_check = plan.grid.variants.size() * plan.grid.networks.size() * cells;
  std::size_t checked = 0;
  const auto progress = [&] {
    const auto now = std::chrono::steady_clock::now();
    if (now - plan_start < std::chrono::seconds(1) || now - last_said < std::chrono::seconds(1)) return;
    last_said = now;
    std::fprintf(stderr, "wmsim sweep: planning: %zu of %zu cells checked\n", checked, to_check);
  };
  for (const auto& v : plan.grid.variants) {
    for (const auto& n : plan.grid.networks) {
      for (std::size_t c = 0; c < cells; ++c, ++checked) {
        if ((checked & 63) == 0) progress();
        const auto values = plan.grid.cell_values(c);
        const std::size_t world = c / cells_per_world;
        Scenario s = worlds[world];
        std::string cell_text;
        for (std::size_t i = world_axis ? 1 : 0; i < values.size(); ++i) {
          // One at a time, the axes at their baseline keep the scenario's value untouched.
          if (vary && values[i] == plan.grid.baseline[i]) continue;
          apply_option(s, axis_option + " " + plan.grid.axes[i].key, plan.grid.axes[i].key, values[i]);
          cell_text += " " + axis_option + " " + plan.grid.axes[i].key + "=" + values[i];
        }
        apply_option(s, r.names.variants, "estimators.variant", v);
        apply_option(s, r.names.networks, "network.condition", n);
        if (vary && c == 0) check_baseline(plan.grid, s, v, n, r.names.vary, r.names.grid);
        const std::string& where = sources[world];
        try {
          validate_scenario(s, where);
          validate(s.estimators);
          check_plugin_params(s);
        } catch (const InputError& e) {
          throw InputError(std::string(e.what()) + (cell_text.empty() ? "" : " (in the cell" + cell_text + ")"));
        }
        check_run_memory(s, r.max_memory_bytes, together);
        check_run_time(s, r.max_time_s);
        plan.scenarios.emplace(std::make_tuple(v, n, c), std::move(s));
      }
    }
  }
  if (std::chrono::steady_clock::now() - plan_start > std::chrono::seconds(1)) {
    std::fprintf(stderr, "wmsim sweep: planning: %zu cells checked; listing %zu runs\n", to_check, plan.grid.runs());
  }
  plan.jobs = make_sweep_jobs(out, plan.grid);
  return plan;
}

}  // namespace wmsim
