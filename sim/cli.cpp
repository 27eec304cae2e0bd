#include "sim/cli.hpp"

#include <charconv>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "base/rng.hpp"
#include "comms/network.hpp"
#include "model/run_layout.hpp"
#include "model/variants.hpp"
#include "estimators/components.hpp"
#include "estimators/world_model.hpp"
#include "scenarios/shipped.hpp"
#include "study/benchmark.hpp"
#include "study/network_fit.hpp"
#include "study/plot.hpp"
#include "study/text.hpp"
#include "study/report.hpp"
#if WMSIM_WITH_MCAP
#include "export/mcap_export.hpp"
#endif
#include "sim/sweep_runner.hpp"
#include "replay/recording.hpp"
#include "render/render_run.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/memory.hpp"
#include "sim/plugins.hpp"
#include "sim/build_info.hpp"
#include "sim/provenance.hpp"
#include "sim/run.hpp"
#include "sim/slurm.hpp"
#include "sim/sweep_plan.hpp"

namespace wmsim {

namespace {

constexpr const char* kUsage = R"(usage: wmsim COMMAND [ARGS]

commands:
  run [SCENARIO] [--variant V] [--network good|medium|bad] [--seed N] [--duration S]
      [--set key.path=value]... [--record summary|samples|errors|full|particles] [--out DIR]
      [--max-memory SIZE] [--max-hours H] [--plugin PATH.so]... [--plugin-budget S] [--threads N]
      one run (SCENARIO defaults to the shipped scenarios/thesis.yaml, - reads standard input);
      writes its files into DIR (default runs/VARIANT-NETWORK-SEED), built in DIR.partial and
      renamed when complete; an earlier run in DIR is replaced; a run estimated to need more than
      SIZE (default half the physical memory) or more CPU than H hours (default 24) is refused;
      the robots' world models share N threads (default the CPUs it may run on, each period's
      work shared only when long enough to gain), same outputs
  sweep [SCENARIO | --scenarios A.yaml,B.yaml] [--variants O,P,...] [--networks good,medium,bad]
      [--seeds K|FIRST-LAST] [--grid KEY=V1,V2,...]... [--vary KEY=V1,V2,...]...
      [--design lhs:N [--range KEY=LO:HI|A,B,...]... [--design-seed S]] [--duration S]
      [--set key.path=value]... [--jobs N] [--record LEVEL] [--max-memory SIZE] [--max-hours H]
      [--cpu-limit S] [--plugin PATH.so]... [--plugin-budget S] [--reuse-stale] --out DIR
      [--shard K/N | --collect | --slurm [--slurm-tasks N] [--slurm-option ARG]...]
      the grid variants x networks x scenarios x grid values x seeds 1..K or FIRST..LAST (default:
      every built-in variant, the three networks, 20 seeds, the scenario's 180 s) in N worker
      processes (default: the CPUs it may use); resumable; DIR/runs/[CELL/]VARIANT-NETWORK-SEED/
      per run (record level summary by default), DIR/sweep.yaml (the grid), DIR/summary.csv (a
      column per axis), DIR/.costs/ (each run's CPU time and peak memory); a run past S CPU
      seconds (--cpu-limit) is stopped and fails;
      --vary instead of --grid: one key at a time, the others at the scenario's values (a baseline
      cell and one cell per other value: DIR/runs/baseline/, DIR/runs/KEY=VALUE/);
      --design lhs:N instead: N points of a Latin hypercube over the --range keys (a range of
      numbers, or levels shared out evenly), one cell each;
      --shard K/N runs only the K-th of N slices, --collect pools the shards' runs (or says which
      are missing), --slurm submits the shards as a Slurm array job and a collect job
  sweep DIR --status
      how far the sweep in DIR has got (wherever its shards run)
  benchmark [--suite FILE] --list
  benchmark [--suite FILE] --variants A,B,... [--reference U] [--plugin PATH.so]... --out DIR
      [--jobs N] [--plugin-budget S] [--shard K/N | --collect | --slurm [--slurm-tasks N]]
      the suite (default: the shipped wmsim-bench; --list prints it) for the entries and the
      reference, as a resumable sweep into DIR; then DIR/scorecard.md and DIR/scorecard.json
      (docs/benchmark.md); an entry whose runs fail is listed as failed (exit 1), the others scored
  compare DIR A B [--network NET] [--where KEY=VALUE]... [--against DIR2] [--against-where KEY=VALUE]...
      box plots of variant A against B from the sweep in DIR: DIR/figures/compare-A-B-NET.png;
      --where picks one cell of a sweep with axes; with --against, B comes from the sweep in DIR2
      (one variant in two worlds, say), with --against-where from another cell of DIR (or DIR2)
  report DIR [--where KEY=VALUE]... [--robustness DIR2]... [--baseline V] [--margin F] [--alpha A]
      DIR/report.md (report-SLICE.md): the sweep's tables, the nine comparisons' figures, the
      thesis's findings checked; for a --vary sweep (or with --robustness and such sweeps,
      pooled), how each verdict holds as each varied key moves; for a --design sweep (and the
      --robustness sweeps of its design, pooled), every finding at every point, the false
      discovery rate held over all (Benjamini-Hochberg), and DIR/worlds.csv; --baseline V: every
      other variant against V (paired by seed, the same rule) instead of the thesis's findings;
      the rule's practical margin F (a fraction of A's median, default 0.02) and error rate A
      (family-wise by Holm; over a design, the false discovery rate; default 0.05)
  plot DIR --x KEY [--variants A,B,...] [--target ball] [--quantity position] [--where KEY=VALUE]...
      each variant's median and quartile band against the axis KEY, one panel per network:
      DIR/figures/sensitivity-KEY-TARGET-QUANTITY[-WHERE].png and .csv
  plot RUN_DIR --over-time [--target opponents|ball|self|teammate]
      one run's errors over time, a panel per quantity, a line per observer (from its errors.csv):
      RUN_DIR/time-TARGET.png (default target: opponents if the run has them, else ball)
  render RUN_DIR (--out FILE.mp4 | --frames DIR) [--size WxH] [--fps N] [--speed X] [--from S]
      [--to S] [--focus ROBOT] [--quality small|fast] [--max-frames N]
      replay a finished run (record level errors or more) as an H.264 MP4 or as PNG frames; at
      most N frames (default 100000), said before the first is drawn; --focus shows that robot's
      world model in full and the messages to it (in flight with their age, the last arrived
      with their latency, the lost); --quality small (default: about 30 MB for 3 minutes at
      1280x720) or fast (the earlier encoding: about 5 times the size, much the same CPU)
  export RUN_DIR --mcap FILE.mcap
      a finished run (record level errors or more) as an MCAP file for Foxglove: the 3-D scene,
      frames, estimates, particles, error series, sensor readings and messages (docs/mcap.md);
      written as FILE.mcap.partial-PID and renamed when complete (removed if interrupted)
  validate [SCENARIO] [--variant V] [--network NET] [--seed N] [--duration S] [--set key.path=value]...
      [--max-memory SIZE] [--max-hours H] [--plugin PATH.so]...
      check a scenario with run's options applied; print it fully resolved, or say what is wrong
  network fit TRACE [--states K] [--unit s|ms] [--interval S] [--link SENDER->RECEIVER] [--seed N]
      [--out DIR]
      the network's hidden-Markov model fitted to a measured trace (docs/network.md): K states
      (default 2; 1, 2 and 3 compared by BIC), each a loss and a shifted-gamma latency, by
      Baum-Welch; prints the scenario block run accepts and writes it with the goodness of fit to
      DIR (default out/fit-TRACE): network.yaml, fit.yaml, cdf, qq, acf and loss-run CSVs, fit.png
  variants [--plugin PATH.so]...
      every variant name with its components and a one-line description
  components [--plugin PATH.so]...
      every component the estimators.* keys may name (localization, ball, teammates, opponents),
      built-in and from plugins, with a one-line description
  help
      this text, after the version line
  --version
      the version, the build id (what a run's provenance.yaml records), the git commit, the build type

options of compare, report, plot and sweep:
  --reuse-stale  pool (and, for sweep, keep) runs made by other code than this build and the plugin
      files loaded now; a warning is printed and every output names the code of its runs

exit status: 0 success, 2 bad input, 1 anything else; a run or sweep stopped by SIGINT or
SIGTERM: 128 + the signal (130 for Ctrl-C)
)";

// Parsed command-line words: positionals and --options (each option may repeat).
struct Args {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> options;
};

Args parse_args(const std::vector<std::string>& words, std::size_t first, const std::vector<std::string>& value_options,
                const std::vector<std::string>& flag_options) {
  Args a;
  auto known = [](const std::vector<std::string>& list, const std::string& w) {
    for (const auto& x : list)
      if (x == w) return true;
    return false;
  };
  for (std::size_t i = first; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w.rfind("--", 0) == 0) {
      std::string name = w, value;
      bool inline_value = false;
      if (auto eq = w.find('='); eq != std::string::npos) {
        name = w.substr(0, eq);
        value = w.substr(eq + 1);
        inline_value = true;
      }
      if (known(flag_options, name)) {
        a.options.emplace(name, "");
        continue;
      }
      if (!known(value_options, name)) {
        std::string list;
        for (const auto& o : value_options) list += " " + o;
        for (const auto& o : flag_options) list += " " + o;
        throw InputError("unknown option '" + name + "'; allowed:" + list);
      }
      if (!inline_value) {
        if (i + 1 >= words.size()) throw InputError("option " + name + " needs a value");
        value = words[++i];
      }
      a.options.emplace(name, value);
    } else {
      a.positional.push_back(w);
    }
  }
  return a;
}

std::optional<std::string> single(const Args& a, const std::string& name) {
  auto [b, e] = a.options.equal_range(name);
  if (b == e) return std::nullopt;
  if (std::next(b) != e) throw InputError("option " + name + " given more than once");
  return b->second;
}

// Loads the scenario named by the first positional word (or the default) and applies the
// command-line settings, in the order: file, --set, then the dedicated options.
Scenario resolve_scenario(const Args& a) {
  if (a.positional.size() > 1)
    throw InputError("expected at most one scenario file, got '" + a.positional[1] + "' too");
  Scenario s = a.positional.empty() ? load_default_scenario() : load_scenario_file(a.positional[0]);
  for (auto [b, e] = a.options.equal_range("--set"); b != e; ++b) apply_override(s, b->second);
  auto set_from = [&](const char* option, const char* key) {
    if (auto v = single(a, option)) {
      if (v->empty()) throw InputError(std::string(option) + ": empty value");
      apply_option(s, option, key, *v);
    }
  };
  set_from("--variant", "estimators.variant");
  set_from("--network", "network.condition");
  set_from("--seed", "seed");
  set_from("--duration", "duration");
  const std::string source = a.positional.empty() ? "scenarios/thesis.yaml" : a.positional[0];
  validate_scenario(s, source);
  // The world model's components are the estimators' registry's to check (the message names the key).
  validate(s.estimators);
  check_plugin_params(s);
  // A trace is read and matched to the team now, before anything is written.
  if (s.network.model == NetworkModel::trace) {
    std::vector<std::string> names;
    for (const RobotSpec& r : s.robots.team) names.push_back(r.name);
    try {
      const Network check(s.network, names, s.seed);
    } catch (const InputError& e) {
      // A key the trace cannot serve is the scenario's to answer for.
      if (std::string_view(e.what()).starts_with("network.")) throw InputError(source + ": " + e.what());
      throw;
    }
  }
  return s;
}

void print_summary(const std::vector<SummaryRow>& rows) {
  // The quantity column as wide as its longest name (the opponents' are longer).
  int w = 9;
  for (const SummaryRow& r : rows) w = std::max(w, static_cast<int>(quantity_name(r.quantity).size()));
  std::printf("%-9s %-*s %8s %9s %9s %9s %9s %9s  %s\n", "target", w, "quantity", "n", "coverage", "q1", "median", "q3",
              "mean", "unit");
  for (const SummaryRow& r : rows) {
    const Summary& m = r.summary;
    std::printf("%-9s %-*s %8zu %8.1f%% %9.4f %9.4f %9.4f %9.4f  %s\n", std::string(target_kind_name(r.kind)).c_str(),
                w, std::string(quantity_name(r.quantity)).c_str(), m.n, 100.0 * r.coverage(), m.q1, m.median, m.q3,
                m.mean, std::string(quantity_unit(r.quantity)).c_str());
  }
}

std::vector<std::string> split_list(const std::string& option, const std::string& text) {
  std::vector<std::string> out;
  std::size_t a = 0;
  for (;;) {
    const std::size_t c = text.find(',', a);
    out.push_back(text.substr(a, c == std::string::npos ? std::string::npos : c - a));
    if (out.back().empty()) throw InputError(option + " " + text + ": empty entry in the list");
    if (c == std::string::npos) break;
    a = c + 1;
  }
  return out;
}

// A whole number in [lo, hi] given to `option`.
long long parse_count(const std::string& option, const std::string& text, long long lo, long long hi) {
  long long v = 0;
  auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi) {
    throw InputError(option + " " + text + ": expected a whole number from " + std::to_string(lo) + " to " +
                     std::to_string(hi));
  }
  return v;
}

double parse_real(const std::string& option, const std::string& text) {
  double v = 0;
  auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v)) {
    throw InputError(option + " " + text + ": expected a number");
  }
  return v;
}

// Every --plugin PATH, in the order given.
void load_plugins(const Args& a) {
  for (auto [b, e] = a.options.equal_range("--plugin"); b != e; ++b) {
    if (b->second.empty()) throw InputError("--plugin: empty path");
    load_plugin(b->second);
  }
}

double parse_plugin_budget(const Args& a) {
  if (auto v = single(a, "--plugin-budget")) {
    const double s = parse_real("--plugin-budget", *v);
    if (!(s > 0)) throw InputError("--plugin-budget " + *v + ": must be more than 0 seconds");
    return s;
  }
  return RunConfig{}.plugin_call_budget_s;
}

// --max-hours H (of CPU for one run), or the default limit, in seconds.
double parse_max_time(const Args& a) {
  if (auto v = single(a, "--max-hours")) {
    const double h = parse_real("--max-hours", *v);
    if (!(h > 0)) throw InputError("--max-hours " + *v + ": must be more than 0 hours");
    return h * 3600.0;
  }
  return kDefaultRunTimeLimitS;
}

// --max-memory SIZE, or the default limit.
double parse_max_memory(const Args& a) {
  if (auto v = single(a, "--max-memory")) return parse_memory_size("--max-memory", *v);
  return default_memory_limit();
}

// The most runs one sweep plans (their jobs are held in memory, each a few hundred bytes).

int sweep_status_command(const Args& a) {
  if (a.positional.size() != 1) throw InputError("usage: wmsim sweep DIR --status");
  const std::string dir = a.positional[0];
  const SweepStatus st = sweep_status(dir);
  const SweepGrid& grid = st.grid;
  std::printf("wmsim sweep: %s: %zu of %zu runs finished, %zu started and not finished, %zu not started\n", dir.c_str(),
              st.finished, st.total, st.in_progress, st.total - st.finished - st.in_progress);
  if (st.stale) {
    std::printf("  stale: %zu of the finished runs are not what the sweep would make now; it runs them again:\n",
                st.stale);
    for (const auto& [why, n] : st.stale_reasons) std::printf("    %zu %s\n", n, why.c_str());
  }
  if (!st.plan_known && st.finished > 0) {
    std::printf(
        "  (runs made from a changed scenario are not counted: no unsharded sweep, submission or --collect has "
        "planned this grid here)\n");
  }
  std::printf("  grid: %zu variants x %zu networks x %zu cells%s x %zu seeds", grid.variants.size(),
              grid.networks.size(), grid.cells(), grid.one_at_a_time() ? " (one axis at a time)" : "",
              grid.seeds.size());
  for (std::size_t i = 0; i < grid.axes.size(); ++i) {
    std::printf("%s%s (%zu values)", i ? ", " : "; axes ", grid.axes[i].key.c_str(), grid.axes[i].values.size());
  }
  std::printf("\n");
  for (std::size_t i = 0; i < st.started.size() && i < 10; ++i) std::printf("  started: %s\n", st.started[i].c_str());
  if (st.started.size() > 10) std::printf("  started: ... and %zu more\n", st.started.size() - 10);
  std::printf("  %s\n",
              !st.lock_known ? "whether a sweep is running here cannot be told (the folder is read-only to us)"
              : st.locked    ? "a sweep, shard or collect is running in this folder now"
                          : "no sweep, shard or collect is running in this folder now (on this file system's locks)");
  if (st.summary) {
    std::printf("  summary.csv: written (%s)\n", (std::filesystem::path(dir) / run_layout::kSummary).c_str());
  } else {
    std::printf(
        "  summary.csv: not yet; it is written when every run has finished (by the sweep, or by --collect after "
        "shards)\n");
  }
  std::ifstream jobs(std::filesystem::path(dir) / "slurm" / "jobs");
  std::string array, collect, line;
  while (std::getline(jobs, line)) {
    std::istringstream ls(line);
    ls >> array >> collect;
  }
  if (!array.empty()) {
    std::printf(
        "  Slurm: array job %s, collect job %s (the latest submission); watch them with\n"
        "    squeue -j %s,%s    or    sacct -j %s,%s --format=JobID,State,Elapsed\n",
        array.c_str(), collect.c_str(), array.c_str(), collect.c_str(), array.c_str(), collect.c_str());
  }
  return 0;
}

// The command a Slurm task runs: this sweep's words, with absolute paths, without the --slurm
// options (the scripts add --shard or --collect).
std::vector<std::string> slurm_command(const Args& a, const std::string& out) {
  namespace fs = std::filesystem;
  std::vector<std::string> cmd;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  cmd.push_back(ec ? std::string("wmsim") : exe.string());
  cmd.push_back("sweep");
  for (const auto& p : a.positional) cmd.push_back(fs::absolute(p).string());
  for (const auto& [name, value] : a.options) {
    if (name == "--slurm" || name == "--slurm-tasks" || name == "--slurm-option") continue;
    std::string v = value;
    if (name == "--out") {
      v = fs::absolute(out).lexically_normal().string();
    } else if (name == "--plugin" || name == "--scenarios") {
      std::string joined;
      for (const auto& f : name == "--plugin" ? std::vector<std::string>{value} : split_list(name, value)) {
        joined += (joined.empty() ? "" : ",") + fs::absolute(f).string();
      }
      v = joined;
    }
    cmd.push_back(name);
    cmd.push_back(v);
  }
  return cmd;
}

// ", 3 of them stale: 2 made by another build (...), 1 made from another scenario" and, with
// --reuse-stale, ", 4 kept though made by other code".
void print_stale(const SweepResult& r) {
  if (r.stale) {
    std::printf(", %zu of them stale:", r.stale);
    for (std::size_t i = 0; i < r.stale_reasons.size(); ++i) {
      std::printf("%s %zu %s", i ? "," : "", r.stale_reasons[i].second, r.stale_reasons[i].first.c_str());
    }
  }
  if (r.reused_stale) std::printf(", %zu kept though made by other code (--reuse-stale)", r.reused_stale);
}

// --design lhs:N with its --range KEY=LO:HI options and --design-seed S.
SweepDesignRequest parse_design(const Args& a, const std::string& text) {
  std::vector<std::string> ranges;
  for (auto [b, e] = a.options.equal_range("--range"); b != e; ++b) ranges.push_back(b->second);
  std::uint64_t seed = 1;
  if (auto s = single(a, "--design-seed")) seed = static_cast<std::uint64_t>(parse_count("--design-seed", *s, 0, 1e18));
  return design_request(text, ranges, seed, {});
}

// The sweep the command line asks for, planned (sim/sweep_plan.hpp). `concurrent`: how many of the
// grid's runs run at once here (the memory check's multiple).
SweepPlan make_plan(const Args& a, const std::string& out, double max_memory, unsigned concurrent, double max_time) {
  SweepRequest r;
  // The worlds: --scenarios A.yaml,B.yaml (an axis named "scenario"), or the one scenario.
  if (auto list = single(a, "--scenarios")) {
    if (!a.positional.empty()) {
      throw InputError("sweep: give either a SCENARIO or --scenarios, not both ('" + a.positional[0] +
                       "' and --scenarios)");
    }
    for (const auto& file : split_list("--scenarios", *list)) {
      if (file == "-") throw InputError("--scenarios: '-' (standard input) can be read only once; give files");
      Args one = a;
      one.positional = {file};
      r.worlds.push_back(resolve_scenario(one));
      r.sources.push_back(file);
      std::string label = std::filesystem::path(file).stem().string();
      if (label.empty()) label = file;
      if (std::find(r.world_labels.begin(), r.world_labels.end(), label) != r.world_labels.end()) {
        throw InputError("--scenarios: two files are named " + label +
                         " (the scenario axis names a world by its file name)");
      }
      r.world_labels.push_back(label);
    }
  } else {
    r.worlds.push_back(resolve_scenario(a));
    r.sources.push_back(a.positional.empty() ? "scenarios/thesis.yaml" : a.positional[0]);
  }
  // --grid KEY=V1,V2,... (one axis per option, in the order given), or --vary with the same syntax.
  r.one_at_a_time = a.options.count("--vary") > 0;
  if (r.one_at_a_time && a.options.count("--grid")) {
    throw InputError(
        "sweep: --vary cannot be combined with --grid (a one-at-a-time design varies each key from the one scenario's "
        "value; sweep another world by giving its file as SCENARIO)");
  }
  const std::string axis_option = r.one_at_a_time ? "--vary" : "--grid";
  for (auto [b, e] = a.options.equal_range(axis_option); b != e; ++b) {
    const std::string& text = b->second;
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
      throw InputError(axis_option + " " + text + ": expected KEY=V1,V2,... (KEY a scenario key path as for --set)");
    }
    r.axes.push_back({text.substr(0, eq), split_axis_values(axis_option + " " + text, text.substr(eq + 1)), text});
  }
  if (auto design = single(a, "--design"))
    r.design = parse_design(a, *design);
  else if (a.options.count("--range") || a.options.count("--design-seed")) {
    throw InputError("sweep: --range and --design-seed go with --design lhs:N");
  }
  for (auto [b, e] = a.options.equal_range("--set"); b != e; ++b) r.set_texts.push_back(b->second);
  r.duration = single(a, "--duration");
  if (auto v = single(a, "--variants")) r.variants = split_list("--variants", *v);
  r.networks = split_list("--networks", single(a, "--networks").value_or("good,medium,bad"));
  // --seeds K (seeds 1..K) or FIRST-LAST (the tuning split's 1001-1020, say).
  if (auto sd = single(a, "--seeds")) {
    const std::size_t dash = sd->find('-');
    if (dash == std::string::npos) {
      r.seeds = static_cast<std::uint64_t>(parse_count("--seeds", *sd, 1, 100000));
    } else {
      const auto first = parse_count("--seeds " + *sd + ": the first seed", sd->substr(0, dash), 1, 1000000000);
      const auto last = parse_count("--seeds " + *sd + ": the last seed", sd->substr(dash + 1), first, first + 99999);
      r.first_seed = static_cast<std::uint64_t>(first);
      r.seeds = static_cast<std::uint64_t>(last - first + 1);
    }
  }
  r.max_memory_bytes = max_memory;
  r.concurrent = concurrent;
  r.max_time_s = max_time;
  return plan_sweep(r, out);
}

int cmd_sweep(const std::vector<std::string>& words) {
  const Args a = parse_args(
      words, 1, {"--set",    "--variants", "--networks",    "--seeds",     "--duration",    "--jobs",
                 "--record", "--out",      "--max-memory",  "--max-hours", "--plugin",      "--plugin-budget",
                 "--grid",   "--vary",     "--scenarios",   "--shard",     "--slurm-tasks", "--slurm-option",
                 "--design", "--range",    "--design-seed", "--cpu-limit"},
      {"--collect", "--status", "--slurm", "--reuse-stale"});
  if (a.options.count("--status")) return sweep_status_command(a);
  load_plugins(a);
  const auto out = single(a, "--out");
  if (!out || out->empty()) throw InputError("sweep needs --out DIR");
  {
    std::error_code ec;
    if (std::filesystem::exists(*out, ec) && !std::filesystem::is_directory(*out, ec))
      throw InputError("--out " + *out + ": exists and is not a folder");
  }
  const bool collect = a.options.count("--collect") > 0, slurm = a.options.count("--slurm") > 0;
  const auto shard = single(a, "--shard");
  if (int(collect) + int(slurm) + int(shard.has_value()) > 1) {
    throw InputError("sweep: --shard, --collect and --slurm exclude each other");
  }
  if (slurm && !a.positional.empty() && a.positional[0] == "-") {
    throw InputError(
        "--slurm: the scenario comes from standard input, which the cluster's tasks cannot read; give a file");
  }
  if (!slurm && (a.options.count("--slurm-tasks") || a.options.count("--slurm-option"))) {
    throw InputError("sweep: --slurm-tasks and --slurm-option go with --slurm");
  }
  RunConfig config;
  config.record = parse_record_level(single(a, "--record").value_or("summary"));
  config.plugin_call_budget_s = parse_plugin_budget(a);
  config.max_memory_bytes = parse_max_memory(a);
  config.max_time_s = parse_max_time(a);
  SweepOptions options;
  options.dir = *out;
  // A failed run (a plugin's, say) does not stop the others; the sweep lists the failures at the end.
  options.keep_going = true;
  if (auto j = single(a, "--jobs")) options.jobs = static_cast<unsigned>(parse_count("--jobs", *j, 1, 1024));
  if (auto c = single(a, "--cpu-limit")) {
    options.run_cpu_limit_s = parse_real("--cpu-limit", *c);
    if (!(options.run_cpu_limit_s > 0) || options.run_cpu_limit_s > 1e7)
      throw InputError("--cpu-limit " + *c + ": out of range; allowed: more than 0 and at most 1e7 CPU seconds");
  }
  options.require_samples = config.record >= RecordLevel::samples;
  // Runs at once where this command runs them: none for --collect, a task's for --slurm (its
  // --jobs, else the one CPU a task has by default), else --jobs or every CPU.
  const unsigned concurrent = collect ? 1u : options.jobs ? options.jobs : slurm ? 1u : available_cpus();
  std::size_t shard_k = 0, shard_n = 0;
  if (shard) {
    const auto slash = shard->find('/');
    if (slash == std::string::npos) throw InputError("--shard " + *shard + ": expected K/N, e.g. 3/10");
    shard_n = static_cast<std::size_t>(parse_count("--shard " + *shard + ": N", shard->substr(slash + 1), 1, 1000000));
    shard_k = static_cast<std::size_t>(
        parse_count("--shard " + *shard + ": K", shard->substr(0, slash), 1, static_cast<long long>(shard_n)));
  }

  SweepPlan plan = make_plan(a, *out, config.max_memory_bytes, concurrent, config.max_time_s);
  options.grid = plan.grid;
  // A finished run is current only when made by this code: this build and the plugin files loaded now.
  options.code_identity = [&plan](const SweepJob& job) {
    return code_identity(plan.scenarios.at({job.variant(), job.network(), job.cell}));
  };
  options.reuse_stale = a.options.count("--reuse-stale") > 0;

  if (slurm) {
    SlurmPlan sp;
    sp.dir = std::filesystem::absolute(*out).lexically_normal().string();
    sp.command = slurm_command(a, *out);
    const std::size_t tasks = static_cast<std::size_t>(parse_count(
        "--slurm-tasks",
        single(a, "--slurm-tasks").value_or(std::to_string(std::min<std::size_t>(plan.jobs.size(), 100))), 1, 1000000));
    sp.tasks = std::min(tasks, plan.jobs.size());
    for (auto [b, e] = a.options.equal_range("--slurm-option"); b != e; ++b) {
      if (b->second.empty() || b->second.find('\n') != std::string::npos)
        throw InputError("--slurm-option: an empty or multi-line option");
      sp.sbatch_options.push_back(b->second);
    }
    sp.jobs_given = a.options.count("--jobs") > 0;
    if (sp.dir.find_first_of(" \t\n%\"'") != std::string::npos) {
      throw InputError("--out " + sp.dir +
                       ": for --slurm the folder's path may not hold spaces, quotes or '%' "
                       "(sbatch reads them in its #SBATCH lines)");
    }
    // The grid is written and both jobs submitted under the folder's lock, so two submissions
    // into one folder cannot cross.
    std::filesystem::create_directories(*out);
    const FolderLock lock = FolderLock::try_acquire(sweep_lock_path(*out), false, 0.0);
    if (!lock.held()) throw FolderBusy(*out + ": a sweep is running in this folder; submit when it has ended");
    write_sweep_definition(*out, plan.grid);
    hash_scenarios(plan);
    write_sweep_plan(*out, plan.jobs);
    // A summary of an earlier grid must not stand under its real name until this grid is collected.
    std::filesystem::remove(std::filesystem::path(*out) / run_layout::kSummary);
    const SlurmSubmission sub = submit_slurm(sp);
    std::printf("wmsim sweep: submitted %zu runs to Slurm as array job %s (%zu tasks, %s) and collect job %s (%s)\n",
                plan.jobs.size(), sub.array_job.c_str(), sp.tasks, sub.sweep_script.c_str(), sub.collect_job.c_str(),
                sub.collect_script.c_str());
    std::printf(
        "  watch:   squeue -j %s,%s    sacct -j %s,%s --format=JobID,State,Elapsed    wmsim sweep %s --status\n",
        sub.array_job.c_str(), sub.collect_job.c_str(), sub.array_job.c_str(), sub.collect_job.c_str(), out->c_str());
    std::printf("  logs:    %s/slurm/shard-TASK.log, %s/slurm/collect.log; summary: %s/summary.csv\n", sp.dir.c_str(),
                sp.dir.c_str(), sp.dir.c_str());
    return 0;
  }
  if (collect) {
    hash_scenarios(plan);
    const std::string path = collect_sweep(plan.jobs, options);
    std::printf("wmsim sweep: %zu runs collected; summary in %s\n", plan.jobs.size(), path.c_str());
    return 0;
  }
  hash_scenarios(plan);
  const std::vector<SweepJob> sharded = shard ? shard_jobs(plan.jobs, shard_k, shard_n) : std::vector<SweepJob>{};
  const std::vector<SweepJob>& jobs = shard ? sharded : plan.jobs;
  options.shard = shard.has_value();
  const SweepResult r = run_sweep(jobs, options, [&](const SweepJob& job) {
    Scenario s = plan.scenario_of(job);
    RunConfig c = config;
    c.out_dir = job.run_dir();
    run_scenario(s, c);
    return 0;
  });
  if (shard) {
    std::size_t finished = 0;
    for (const SweepJob& j : plan.jobs) finished += is_finished_run(j.run_dir()) ? 1 : 0;
    std::printf("wmsim sweep: shard %zu/%zu: %zu runs (%zu done before, %zu run now", shard_k, shard_n, r.total,
                r.skipped, r.ran);
    print_stale(r);
    if (r.elsewhere) std::printf(", %zu left to another process running them", r.elsewhere);
    std::printf("); %zu of the grid's %zu runs are finished%s\n", finished, plan.jobs.size(),
                finished == plan.jobs.size() ? "; pool them with --collect" : "");
    return 0;
  }
  std::printf("wmsim sweep: %zu runs (%zu done before, %zu run now", r.total, r.skipped, r.ran);
  print_stale(r);
  std::printf("); summary in %s\n", r.summary_path.c_str());
  return 0;
}

// --where KEY=VALUE, each time given.
Where parse_where_options(const Args& a, const std::string& option) {
  Where w;
  for (auto [b, e] = a.options.equal_range(option); b != e; ++b) {
    auto kv = parse_where(option, b->second);
    for (const auto& [k, v] : w) {
      if (k == kv.first) {
        throw InputError(option + " " + kv.first + "=" + kv.second + ": " + k + " is given twice (" + k + "=" + v +
                         " too); a slice fixes each axis to one value");
      }
    }
    w.push_back(std::move(kv));
  }
  return w;
}

// --reuse-stale: pool runs made by different code, with a warning.
bool reuse_stale(const Args& a) {
  if (!a.options.count("--reuse-stale")) return false;
  std::fprintf(stderr,
               "wmsim: warning: --reuse-stale: runs made by different code may be pooled; the numbers are then "
               "not one code's\n");
  return true;
}

// `wmsim benchmark`: the suite's sweep for the entries and the reference, then the scorecard.
BenchmarkSuite read_suite(const Args& a) {
  BenchmarkSuite suite;
  std::string text;
  if (auto file = single(a, "--suite")) {
    text = read_file_bounded(*file, 1u << 20, "benchmark suite");
    suite = parse_benchmark_suite(text, *file);
  } else {
    suite = shipped_benchmark_suite();
    text = std::string(*shipped_text(shipped_suites(), "wmsim-bench"));
  }
  suite.sha256 = sha256_hex(text);
  return suite;
}

int cmd_benchmark(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1,
                            {"--suite", "--variants", "--reference", "--out", "--jobs", "--plugin", "--plugin-budget",
                             "--shard", "--slurm-tasks", "--slurm-option"},
                            {"--list", "--collect", "--slurm"});
  if (!a.positional.empty()) throw InputError("benchmark: unexpected argument '" + a.positional[0] + "'");
  const BenchmarkSuite suite = read_suite(a);
  if (a.options.count("--list")) {
    if (a.options.size() > 1 + a.options.count("--suite")) throw InputError("benchmark --list takes only --suite");
    std::cout << benchmark_suite_listing(suite);
    return 0;
  }
  const auto variants = single(a, "--variants");
  if (!variants) throw InputError("benchmark needs --variants A,B,... (the entries)");
  const std::vector<std::string> entries = split_list("--variants", *variants);
  const std::string reference = single(a, "--reference").value_or("U");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (entries[j] == entries[i]) throw InputError("--variants: '" + entries[i] + "' is entered twice");
    if (entries[i] == reference)
      throw InputError("--variants: '" + reference +
                       "' is the reference (--reference); enter it once, as the reference");
  }
  const auto out = single(a, "--out");
  if (!out || out->empty()) throw InputError("benchmark needs --out DIR");
  // The suite's worlds, as the program carries them, under DIR/worlds/ (the scenario axis names a
  // world by its file name).
  std::error_code ec;
  if (std::filesystem::exists(*out, ec) && !std::filesystem::is_directory(*out, ec))
    throw InputError("--out " + *out + ": exists and is not a folder");
  // A benchmark refused on bad input (an unknown variant, say) leaves no folder it made behind.
  const bool existed = std::filesystem::exists(*out, ec);
  const std::filesystem::path worlds = std::filesystem::path(*out) / "worlds";
  std::filesystem::create_directories(worlds);
  std::string files;
  for (const BenchmarkWorld& w : suite.worlds) {
    const std::string path = (worlds / (w.name + ".yaml")).string();
    const std::string text(*shipped_text(shipped_scenarios(), w.name));
    if (!std::filesystem::exists(path, ec) || read_file_bounded(path, 1u << 20, "world") != text)
      write_file_atomically(path, text);
    files += (files.empty() ? "" : ",") + path;
  }
  std::vector<std::string> sweep = {"sweep", "--scenarios", files, "--variants", *variants + "," + reference};
  std::string nets;
  for (const std::string& n : suite.networks) nets += (nets.empty() ? "" : ",") + n;
  sweep.insert(sweep.end(),
               {"--networks", nets, "--seeds", std::to_string(suite.first_seed) + "-" + std::to_string(suite.last_seed),
                "--duration", fmt(suite.duration, "%.17g"), "--cpu-limit", fmt(suite.max_cpu_s, "%.17g"), "--record",
                "summary", "--out", *out});
  for (const char* o : {"--jobs", "--plugin", "--plugin-budget", "--shard", "--slurm-tasks", "--slurm-option"})
    for (auto [b, e] = a.options.equal_range(o); b != e; ++b) sweep.insert(sweep.end(), {o, b->second});
  for (const char* o : {"--collect", "--slurm"})
    if (a.options.count(o)) sweep.push_back(o);
  ScorecardRequest request{entries, reference, {}};
  try {
    const int rc = cmd_sweep(sweep);
    if (rc != 0) return rc;
  } catch (const InputError& e) {
    if (!existed && std::string(e.what()).find("run(s) of the sweep failed:") == std::string::npos)
      std::filesystem::remove_all(*out, ec);
    throw;
  } catch (const std::runtime_error& e) {
    // Failed runs fail their entries, not the benchmark: of each entry the failure of the first
    // folder in name order (not in the order the workers ended), its paths as the user gave them
    // or by file name, so the scorecard's bytes do not depend on timing or on where DIR is.
    const std::string what = e.what();
    std::vector<std::pair<std::string, std::string>> replace;  // (text, by)
    replace.emplace_back(std::filesystem::absolute(*out).lexically_normal().string(), "DIR");
    replace.emplace_back(*out, "DIR");
    for (auto [pb, pe] = a.options.equal_range("--plugin"); pb != pe; ++pb) {
      const std::string name = std::filesystem::path(pb->second).filename().string();
      replace.emplace_back(std::filesystem::absolute(pb->second).lexically_normal().string(), name);
      replace.emplace_back(pb->second, name);
    }
    const auto portable = [&](std::string text) {
      for (const auto& [from, by] : replace) {
        if (from.empty() || from == by) continue;
        for (std::size_t i = text.find(from); i != std::string::npos; i = text.find(from, i + by.size()))
          text.replace(i, from.size(), by);
      }
      return text;
    };
    std::map<std::string, std::pair<std::string, std::string>> first;  // variant -> (folder, line)
    if (what.find("run(s) of the sweep failed:") == std::string::npos) throw;
    std::cerr << "wmsim: " << what << "\n";
    std::istringstream lines(what);
    std::string line;
    while (std::getline(lines, line)) {
      const auto at = line.find("  run ");
      if (at != 0) continue;
      const std::string rest = line.substr(6);
      const std::string folder = rest.substr(0, rest.find(": "));
      const std::string name = folder.substr(folder.rfind('/') == std::string::npos ? 0 : folder.rfind('/') + 1);
      for (const std::string& v : request.entries) {
        if (name.rfind(v + "-", 0) != 0) continue;
        auto it = first.find(v);
        if (it == first.end() || folder < it->second.first) first[v] = {folder, portable(rest)};
      }
      if (name.rfind(reference + "-", 0) == 0) throw;  // without the reference nothing can be judged
    }
    for (const auto& [v, fl] : first) request.failures[v] = fl.second;
  }
  if (a.options.count("--shard") || a.options.count("--slurm")) return 0;
  const Scorecard card = write_scorecard(*out, suite, request);
  write_cost(*out, suite, request, card);
  const std::string path = (std::filesystem::path(*out) / "scorecard.md").string();
  std::printf("wmsim benchmark: %s %lld, %zu entries against %s; scorecard in %s and scorecard.json, cost in cost.md\n",
              suite.name.c_str(), suite.version, entries.size(), reference.c_str(), path.c_str());
  return request.failures.empty() ? 0 : 1;
}

int cmd_compare(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--network", "--against", "--where", "--against-where"}, {"--reuse-stale"});
  if (a.positional.size() != 3) {
    throw InputError(
        "usage: wmsim compare DIR A B [--network NET] [--where KEY=VALUE]... [--against DIR2] "
        "[--against-where KEY=VALUE]...");
  }
  CompareOptions options;
  options.network = single(a, "--network").value_or("");
  options.against = single(a, "--against").value_or("");
  options.where = parse_where_options(a, "--where");
  options.against_where = parse_where_options(a, "--against-where");
  options.reuse_stale = reuse_stale(a);
  const std::string png = compare_variants(a.positional[0], a.positional[1], a.positional[2], options);
  std::printf("wmsim compare: %s\n", png.c_str());
  if (const std::string opp = opponents_figure_path(png); std::filesystem::exists(opp))
    std::printf("wmsim compare: %s\n", opp.c_str());
  return 0;
}

int cmd_report(const std::vector<std::string>& words) {
  const Args a =
      parse_args(words, 1, {"--where", "--robustness", "--baseline", "--margin", "--alpha"}, {"--reuse-stale"});
  if (a.positional.size() != 1)
    throw InputError(
        "usage: wmsim report DIR [--where KEY=VALUE]... [--robustness DIR2]... [--baseline V] [--margin F] "
        "[--alpha A]");
  ReportOptions options;
  if (auto m = single(a, "--margin")) {
    options.margin = parse_real("--margin", *m);
    if (!(options.margin >= 0.0 && options.margin < 1.0))
      throw InputError("--margin " + *m + ": expected a fraction of A's median from 0 to below 1 (e.g. 0.02)");
  }
  if (auto al = single(a, "--alpha")) {
    options.alpha = parse_real("--alpha", *al);
    if (!(options.alpha > 0.0 && options.alpha < 0.5))
      throw InputError("--alpha " + *al + ": expected a family-wise error rate above 0 and below 0.5 (e.g. 0.05)");
  }
  options.where = parse_where_options(a, "--where");
  for (auto [b, e] = a.options.equal_range("--robustness"); b != e; ++b) {
    if (b->second.empty()) throw InputError("--robustness: an empty folder name");
    options.robustness.push_back(b->second);
  }
  options.reuse_stale = reuse_stale(a);
  if (auto b = single(a, "--baseline")) {
    if (b->empty()) throw InputError("--baseline: empty variant name");
    if (!options.robustness.empty())
      throw InputError("--baseline: not with --robustness (which judges the thesis's findings)");
    options.baseline = *b;
  }
  const std::string path = write_report(a.positional[0], options);
  std::printf("wmsim report: %s\n", path.c_str());
  return 0;
}

int cmd_plot(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--x", "--variants", "--target", "--quantity", "--where"},
                            {"--over-time", "--reuse-stale"});
  if (a.positional.size() != 1) {
    throw InputError(
        "usage: wmsim plot DIR --x KEY [--variants A,B,...] [--target self|teammate|ball|opponents] "
        "[--quantity pose|twist|position|velocity|gospa|...] [--where KEY=VALUE]..., or "
        "wmsim plot RUN_DIR --over-time [--target self|teammate|ball|opponents]");
  }
  if (a.options.count("--over-time")) {
    for (const char* o : {"--x", "--variants", "--quantity", "--where"}) {
      if (a.options.count(o))
        throw InputError(std::string(o) + ": not an option of plot --over-time, which draws one run");
    }
    const std::string run_dir = a.positional[0];
    std::string target = single(a, "--target").value_or("");
    if (target.empty()) {
      // The opponents when the run has them, else the ball.
      target = "ball";
      const std::filesystem::path summary = std::filesystem::path(run_dir) / run_layout::kSummary;
      if (std::filesystem::is_regular_file(summary)) {
        for (const SummaryRow& r : read_summary_csv(summary.string()))
          if (r.kind == TargetKind::opponents) target = "opponents";
      }
    }
    std::optional<TargetKind> kind;
    for (const Statistic& st : kAllStatistics)
      if (target_kind_name(st.kind) == target) kind = st.kind;
    if (!kind) throw InputError("--target " + target + ": allowed: self, teammate, ball, opponents");
    std::printf("wmsim plot: %s\n", plot_over_time(run_dir, *kind).c_str());
    return 0;
  }
  SensitivityOptions o;
  const auto x = single(a, "--x");
  if (!x || x->empty()) throw InputError("plot needs --x KEY, an axis of the sweep (a --grid key, or scenario)");
  o.x = *x;
  if (auto v = single(a, "--variants")) o.variants = split_list("--variants", *v);
  o.where = parse_where_options(a, "--where");
  o.reuse_stale = reuse_stale(a);
  const std::string target = single(a, "--target").value_or("ball");
  const std::vector<Statistic> of_target = [&] {
    std::vector<Statistic> out;
    for (const Statistic& st : kAllStatistics) {
      if (target_kind_name(st.kind) == target) out.push_back(st);
    }
    return out;
  }();
  if (of_target.empty()) throw InputError("--target " + target + ": allowed: self, teammate, ball, opponents");
  o.statistic = of_target.front();
  if (auto q = single(a, "--quantity")) {
    bool found = false;
    for (const Statistic& st : of_target) {
      if (quantity_name(st.quantity) == *q) {
        o.statistic = st;
        found = true;
      }
    }
    if (!found) {
      std::vector<std::string> names;
      for (const Statistic& st : of_target) names.emplace_back(quantity_name(st.quantity));
      throw InputError("--quantity " + *q + ": " + target + " has " + Choices(std::move(names)).describe());
    }
  }
  const std::string png = plot_sensitivity(a.positional[0], o);
  std::printf("wmsim plot: %s\n", png.c_str());
  return 0;
}

int cmd_render(const std::vector<std::string>& words) {
  const Args a = parse_args(
      words, 1,
      {"--out", "--frames", "--size", "--fps", "--speed", "--from", "--to", "--focus", "--max-frames", "--quality"},
      {});
  if (a.positional.size() != 1)
    throw InputError("usage: wmsim render RUN_DIR (--out FILE.mp4 | --frames DIR) [options]");
  const std::string run_dir = a.positional[0];
  const auto out = single(a, "--out"), frames = single(a, "--frames");
  if (out.has_value() == frames.has_value())
    throw InputError("render needs exactly one of --out FILE.mp4 and --frames DIR");
  if ((out && out->empty()) || (frames && frames->empty())) throw InputError("render: empty output name");
  if (out && std::filesystem::path(*out).extension() != ".mp4")
    throw InputError("--out " + *out + ": the video is an MP4; name it FILE.mp4 (or use --frames DIR for PNG frames)");
  RenderOptions o;
  if (auto v = single(a, "--size")) {
    const auto x = v->find('x');
    if (x == std::string::npos) throw InputError("--size " + *v + ": expected WIDTHxHEIGHT, e.g. 1280x720");
    o.width = static_cast<int>(parse_count("--size " + *v + ": width", v->substr(0, x), 16, 7680));
    o.height = static_cast<int>(parse_count("--size " + *v + ": height", v->substr(x + 1), 16, 4320));
  }
  if (auto v = single(a, "--fps")) o.fps = parse_real("--fps", *v);
  if (auto v = single(a, "--speed")) o.speed = parse_real("--speed", *v);
  if (auto v = single(a, "--from")) o.t_from = parse_real("--from", *v);
  if (auto v = single(a, "--to")) o.t_to = parse_real("--to", *v);
  if (auto v = single(a, "--focus")) o.focus = *v;
  if (auto v = single(a, "--quality")) o.quality = *v;
  if (auto v = single(a, "--max-frames"))
    o.max_frames = static_cast<std::size_t>(parse_count("--max-frames", *v, 1, 100000000));
  validate(o, out.has_value());
  const std::string scenario_path = (std::filesystem::path(run_dir) / run_layout::kScenario).string();
  if (!std::filesystem::is_directory(run_dir)) throw InputError(run_dir + ": no such run folder");
  // The run stays whole while it is replayed: a new run into the folder waits for this.
  const FolderLock hold = hold_for_reading(run_dir, "run");
  // Only a finished run is replayed: its summary.csv is written last.
  if (!std::filesystem::is_regular_file(std::filesystem::path(run_dir) / run_layout::kSummary))
    throw InputError(run_dir + ": not a finished run (no " + std::string(run_layout::kSummary) +
                     "); only a run that ran to its end can be rendered");
  replay::require_whole_run(run_dir);
  // A run of a plugin's variant replays without the plugin: the variant its summary names is
  // taken as recorded.
  for (const SummaryRow& row : read_summary_csv((std::filesystem::path(run_dir) / run_layout::kSummary).string())) {
    if (!find_variant(row.variant)) register_variant({row.variant, "", "", "", true, "the recorded run's variant"});
  }
  const Scenario s = load_scenario_file(scenario_path);
  if (!o.focus.empty()) {
    bool known = false;
    for (const auto& r : s.robots.team) known |= r.name == o.focus;
    if (!known) {
      std::vector<std::string> team;
      for (const auto& r : s.robots.team) team.push_back(r.name);
      bool opponent = false;
      for (const auto& r : s.opponents.team) opponent |= r.name == o.focus;
      throw InputError(
          "--focus " + o.focus + ": " +
          (opponent ? "an opponent, which has no world model to show" : "no robot of that name in " + scenario_path) +
          "; allowed: a robot of the team, " + Choices(std::move(team)).describe());
    }
  }
  // Progress on standard error: one line redrawn in place on a terminal (at most 4 times a second),
  // else a plain line at each tenth of the frames.
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  std::size_t total = 0, next_tenth = 1;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  const auto on_frame = [&](std::size_t done) {
    const auto now = std::chrono::steady_clock::now();
    const bool end = done == total;
    if (tty ? !end && now - last < std::chrono::milliseconds(250) : done * 10 < next_tenth * total && !end) return;
    last = now;
    while (next_tenth * total <= done * 10) ++next_tenth;
    const double s = std::chrono::duration<double>(now - t0).count();
    const double fps = s > 0 ? static_cast<double>(done) / s : 0.0;
    const double left = fps > 0 ? static_cast<double>(total - done) / fps : 0.0;
    std::fprintf(stderr, "%swmsim render: %zu/%zu frames (%.0f %%), %.0f frames/s, %.0f s left%s", tty ? "\r" : "",
                 done, total, 100.0 * static_cast<double>(done) / static_cast<double>(total), fps, left,
                 tty ? (end ? "\n" : "\x1b[K") : "\n");
    std::fflush(stderr);
  };
  render_run(
      s, run_dir, o, out.value_or(""), frames.value_or(""),
      [&](std::size_t n, double seconds) {
        total = n;
        std::printf("wmsim render: %zu frames (%.1f s of video)\n", n, seconds);
        std::fflush(stdout);
      },
      on_frame);
  std::printf("wmsim render: %s\n", out ? out->c_str() : frames->c_str());
  return 0;
}

int cmd_export(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--mcap"}, {});
  if (a.positional.size() != 1) throw InputError("usage: wmsim export RUN_DIR --mcap FILE.mcap");
  const auto out = single(a, "--mcap");
  if (!out) throw InputError("export needs --mcap FILE.mcap (the one format it writes)");
  if (out->empty()) throw InputError("--mcap: empty file name");
  if (std::filesystem::path(*out).extension() != ".mcap")
    throw InputError("--mcap " + *out + ": name the file FILE.mcap");
#if WMSIM_WITH_MCAP
  const McapExportStats st = export_run_mcap(a.positional[0], *out);
  std::printf("wmsim export: %s (%llu messages on %u channels, %u chunks, %llu bytes)\n", out->c_str(),
              static_cast<unsigned long long>(st.messages), st.channels, st.chunks,
              static_cast<unsigned long long>(st.bytes));
  return 0;
#else
  throw std::runtime_error(
      "export: this wmsim was built without the MCAP export (WMSIM_MCAP=OFF); build it with "
      "-DWMSIM_MCAP=ON and libzstd-dev to export");
#endif
}

int cmd_network(const std::vector<std::string>& words) {
  if (words.size() < 2 || words[1] != "fit")
    throw InputError(std::string("network: expected a subcommand; allowed: fit (wmsim network fit TRACE)") +
                     (words.size() >= 2 ? ", got '" + words[1] + "'" : std::string()));
  const Args a = parse_args(words, 2, {"--states", "--unit", "--interval", "--link", "--seed", "--out"}, {});
  if (a.positional.size() != 1) throw InputError("usage: wmsim network fit TRACE [--states K] [--out DIR] ...");
  NetworkFitRequest q;
  q.trace_path = a.positional[0];
  if (auto v = single(a, "--states")) q.states = static_cast<int>(parse_count("--states", *v, 1, 4));
  if (auto v = single(a, "--unit")) {
    const auto unit = enum_from_name<TraceUnit>(*v);
    if (!unit) throw InputError("--unit: '" + *v + "' is not allowed; allowed: s or ms");
    q.unit = *unit;
  }
  if (auto v = single(a, "--interval")) {
    q.interval_s = parse_real("--interval", *v);
    if (!(*q.interval_s > 0.0)) throw InputError("--interval: " + *v + " is out of range; allowed: > 0 s");
  }
  if (auto v = single(a, "--link")) q.link = *v;
  if (auto v = single(a, "--seed"))
    q.seed = static_cast<std::uint64_t>(parse_count("--seed", *v, 0, std::numeric_limits<long long>::max()));
  q.out_dir = single(a, "--out").value_or("out/fit-" + std::filesystem::path(q.trace_path).stem().string());
  if (q.out_dir.empty()) throw InputError("--out: empty folder name");
  // The trace is read once: refused before its hash is taken, then fitted.
  const std::string text = read_file_bounded(q.trace_path, kMaxTraceBytes, "network trace");
  const NetworkTrace trace = parse_network_trace(text, q.trace_path, q.unit);
  q.trace_sha256 = sha256_hex(text);
  std::cout << network_fit_text(fit_network_trace(q, trace));
  return 0;
}

int cmd_variants(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--plugin"}, {});
  if (!a.positional.empty()) throw InputError("usage: wmsim variants [--plugin PATH]...");
  load_plugins(a);
  std::printf("%-8s %-17s %-20s %-10s %-6s %-6s %s\n", "variant", "localization", "ball", "teammates", "comp.", "walls",
              "description");
  for (const VariantPreset& v : variant_presets()) {
    if (v.localization.empty()) {
      std::printf("%-8s %-63s %s\n", v.name.c_str(), ("plugin " + plugin_of(v.name)).c_str(), v.description.c_str());
      continue;
    }
    const std::string plugin = v.builtin ? std::string() : registered_by(v.name);
    std::printf("%-8s %-17s %-20s %-10s %-6s %-6s %s%s\n", v.name.c_str(), v.localization.c_str(), v.ball.c_str(),
                v.teammates.c_str(), v.time_compensation ? "on" : "off", v.ball_walls ? "on" : "off",
                v.description.c_str(), plugin.empty() ? "" : (" (plugin " + plugin + ")").c_str());
  }
  return 0;
}

int cmd_components(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--plugin"}, {});
  if (!a.positional.empty()) throw InputError("usage: wmsim components [--plugin PATH]...");
  load_plugins(a);
  std::printf("%-13s %-20s %s\n", "key", "component", "description");
  const auto list = [](const char* key, const auto& registry) {
    for (const auto& e : registry) {
      const std::string plugin = registered_by(e.name);
      std::printf("%-13s %-20s %s%s\n", key, e.name.c_str(), e.description.c_str(),
                  plugin.empty() ? "" : (" (plugin " + plugin + ")").c_str());
    }
  };
  list("localization", localizers());
  list("ball", ball_trackers());
  list("teammates", teammate_trackers());
  list("opponents", opponent_trackers());
  return 0;
}

int cmd_validate(const std::vector<std::string>& words) {
  const Args a = parse_args(
      words, 1, {"--set", "--variant", "--network", "--seed", "--duration", "--max-memory", "--max-hours", "--plugin"},
      {});
  load_plugins(a);
  const Scenario s = resolve_scenario(a);
  check_run_memory(s, parse_max_memory(a));
  check_run_time(s, parse_max_time(a));
  std::cout << scenario_to_yaml(s);
  return 0;
}

volatile std::sig_atomic_t g_stop_signal = 0;
void on_run_signal(int sig) { g_stop_signal = sig; }
bool stop_requested() { return g_stop_signal != 0; }

int cmd_run(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1,
                            {"--set", "--variant", "--network", "--seed", "--duration", "--record", "--out",
                             "--max-memory", "--max-hours", "--plugin", "--plugin-budget", "--threads"},
                            {});
  load_plugins(a);
  const Scenario s = resolve_scenario(a);
  RunConfig config;
  config.threads = static_cast<int>(available_cpus());
  config.always_share = false;
  if (auto n = single(a, "--threads")) {
    config.threads = static_cast<int>(parse_count("--threads", *n, 1, 256));
    config.always_share = true;
  }
  config.max_memory_bytes = parse_max_memory(a);
  config.max_time_s = parse_max_time(a);
  config.plugin_call_budget_s = parse_plugin_budget(a);
  if (auto r = single(a, "--record")) config.record = parse_record_level(*r);
  if (auto o = single(a, "--out")) {
    if (o->empty()) throw InputError("--out: empty folder name");
    config.out_dir = *o;
  } else {
    config.out_dir = "runs/" + run_name(s.estimators.variant, enum_name(s.network.condition), s.seed);
  }
  std::error_code ec;
  if (std::filesystem::exists(config.out_dir, ec) && !std::filesystem::is_directory(config.out_dir, ec)) {
    throw InputError("--out " + config.out_dir + ": exists and is not a folder");
  }
  // Ctrl-C or a SIGTERM stops the run cleanly between two periods.
  config.should_stop = stop_requested;
  std::signal(SIGINT, on_run_signal);
  std::signal(SIGTERM, on_run_signal);
  // Said before the run, and flushed: an interrupted run's output (a pipe, a file) still says
  // what it was.
  std::cout << "wmsim run: variant " << s.estimators.variant << ", network "
            << (s.network.model == NetworkModel::trace
                    ? "trace " + std::filesystem::path(s.network.trace.file).filename().string()
                    : std::string(enum_name(s.network.condition)))
            << ", seed " << s.seed << ", " << s.duration << " s to simulate into " << config.out_dir
            << "/ (record level " << to_string(config.record) << ")" << std::endl;
  const RunResult r = run_scenario(s, config);
  std::cout << "wmsim run: " << s.duration << " s simulated (" << r.periods << " periods, " << r.physics_steps
            << " physics steps)\n";
  print_summary(r.summary);
  std::cout << "outputs (record level " << to_string(config.record) << ") in " << config.out_dir << "/\n";
  return 0;
}

}  // namespace

int run_cli(const std::vector<std::string>& args) {
  try {
    if (args.empty()) {
      std::cerr << kUsage;
      return 2;
    }
    const std::string& cmd = args[0];
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
      std::cout << version_text() << "\n\n" << kUsage;
      return 0;
    }
    if (cmd == "--version" || cmd == "version") {
      if (args.size() > 1) throw InputError("--version takes no arguments");
      const BuildInfo& b = build_info();
      std::cout << "wmsim " << b.version << "\n"
                << "build id " << b.build_id << " (SHA-256 of the " << b.hashed_files
                << " source files that can change a result)\n"
                << "commit "
                << (b.git_commit.empty() ? std::string_view("unknown (not built from a git checkout)") : b.git_commit)
                << "\n"
                << "build type " << (b.build_type.empty() ? std::string_view("none") : b.build_type) << ", compiler "
                << b.compiler << "\n"
                << "libraries " << b.libraries << "\n"
                << "plugin interface version " << kWorldModelInterfaceVersion << "\n";
      return 0;
    }
    if (cmd == "run") return cmd_run(args);
    if (cmd == "validate") return cmd_validate(args);
    if (cmd == "sweep") return cmd_sweep(args);
    if (cmd == "benchmark") return cmd_benchmark(args);
    if (cmd == "compare") return cmd_compare(args);
    if (cmd == "report") return cmd_report(args);
    if (cmd == "render") return cmd_render(args);
    if (cmd == "export") return cmd_export(args);
    if (cmd == "plot") return cmd_plot(args);
    if (cmd == "variants") return cmd_variants(args);
    if (cmd == "network") return cmd_network(args);
    if (cmd == "components") return cmd_components(args);
    throw InputError(
        "unknown command '" + cmd +
        "'; allowed: run, sweep, benchmark, compare, report, plot, render, export, validate, network, variants, "
        "components, help, --version");
  } catch (const SweepInterrupted& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 128 + e.signal_number();
  } catch (const RunInterrupted& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 128 + static_cast<int>(g_stop_signal);
  } catch (const InputError& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 2;
  } catch (const SweepIncomplete& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 1;
  } catch (const PluginError& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 1;
  } catch (const FolderBusy& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 1;
  } catch (const MixedProvenance& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "wmsim: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace wmsim
