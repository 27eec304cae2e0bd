#include "sim/cli.hpp"

#include <charconv>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "core/errors.hpp"
#include "core/run_layout.hpp"
#include "core/variants.hpp"
#include "estimators/world_model.hpp"
#include "eval/plot.hpp"
#include "eval/report.hpp"
#include "sim/sweep_runner.hpp"
#include "render/render_run.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/memory.hpp"
#include "sim/plugins.hpp"
#include "sim/run.hpp"

namespace wmsim {

namespace {

constexpr const char* kUsage = R"(usage: wmsim COMMAND [ARGS]

commands:
  run [SCENARIO] [--variant V] [--network good|medium|bad] [--seed N] [--duration S]
      [--set key.path=value]... [--record summary|errors|full|particles] [--out DIR]
      [--max-memory SIZE] [--plugin PATH.so]... [--plugin-budget S]
      one run (SCENARIO defaults to the shipped scenarios/thesis.yaml, - reads standard input);
      writes its files into DIR (default runs/VARIANT-NETWORK-SEED), built in DIR.partial and
      renamed when complete; an earlier run in DIR is replaced; a run estimated to need more than
      SIZE (default half the physical memory) is refused
  sweep [SCENARIO] [--variants O,P,...] [--networks good,medium,bad] [--seeds K] [--duration S]
      [--set key.path=value]... [--jobs N] [--record LEVEL] [--max-memory SIZE]
      [--plugin PATH.so]... [--plugin-budget S] --out DIR
      the grid variants x networks x seeds 1..K (default: every built-in variant, the three networks,
      5 seeds, the scenario's 180 s) in N worker processes (default: all cores); resumable;
      DIR/runs/VARIANT-NETWORK-SEED/ per run (record level summary by default), DIR/summary.csv
  compare DIR A B [--network NET] [--against DIR2]
      box plots of variant A against B from the sweep in DIR: DIR/figures/compare-A-B-NET.png;
      with --against, B comes from the sweep in DIR2 (one variant in two worlds, say) and the
      figure is compare-A-B-NET-vs-NAME.png, NAME being DIR2's folder name
  report DIR
      DIR/report.md: the sweep's tables, the nine comparisons' figures, the thesis's findings checked
  render RUN_DIR (--out FILE.mp4 | --frames DIR) [--size WxH] [--fps N] [--speed X] [--from S]
      [--to S] [--focus ROBOT] [--max-frames N]
      replay a finished run (record level errors or more) as an H.264 MP4 or as PNG frames; at
      most N frames (default 100000), said before the first is drawn
  validate [SCENARIO] [--variant V] [--network NET] [--seed N] [--duration S] [--set key.path=value]...
      [--max-memory SIZE] [--plugin PATH.so]...
      check a scenario with run's options applied; print it fully resolved, or say what is wrong
  variants [--plugin PATH.so]...
      every variant name with its components and a one-line description
  help
      this text

exit status: 0 success, 2 bad input, 1 anything else; a run or sweep stopped by SIGINT or
SIGTERM: 128 + the signal (130 for Ctrl-C)
)";

// Parsed command-line words: positionals and --options (each option may repeat).
struct Args {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> options;
};

Args parse_args(const std::vector<std::string>& words, std::size_t first,
                const std::vector<std::string>& value_options, const std::vector<std::string>& flag_options) {
  Args a;
  auto known = [](const std::vector<std::string>& list, const std::string& w) {
    for (const auto& x : list) if (x == w) return true;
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

// Applies key=value as --set does, the message naming the option the user typed instead.
void apply_option(Scenario& s, const std::string& option, const std::string& key, const std::string& value) {
  try {
    apply_override(s, key + "=" + value);
  } catch (const InputError& e) {
    std::string msg = e.what();
    const std::string prefix = "--set " + key + "=" + value + ": ";
    if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
    throw InputError(option + " " + value + ": " + msg);
  }
}

// Loads the scenario named by the first positional word (or the default) and applies the
// command-line settings, in the order: file, --set, then the dedicated options.
Scenario resolve_scenario(const Args& a) {
  if (a.positional.size() > 1) throw InputError("expected at most one scenario file, got '" + a.positional[1] + "' too");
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
  return s;
}

void print_summary(const std::vector<SummaryRow>& rows) {
  std::printf("%-9s %-9s %8s %9s %9s %9s %9s  %s\n", "target", "quantity", "n", "q1", "median", "q3", "mean", "unit");
  for (const SummaryRow& r : rows) {
    const Summary& m = r.summary;
    std::printf("%-9s %-9s %8zu %9.4f %9.4f %9.4f %9.4f  %s\n", std::string(target_kind_name(r.kind)).c_str(),
                std::string(quantity_name(r.quantity)).c_str(), m.n, m.q1, m.median, m.q3, m.mean,
                std::string(quantity_unit(r.quantity)).c_str());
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
    throw InputError(option + " " + text + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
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

// --max-memory SIZE, or the default limit.
double parse_max_memory(const Args& a) {
  if (auto v = single(a, "--max-memory")) return parse_memory_size("--max-memory", *v);
  return default_memory_limit();
}

int cmd_sweep(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--set", "--variants", "--networks", "--seeds", "--duration", "--jobs", "--record", "--out", "--max-memory", "--plugin", "--plugin-budget"}, {});
  load_plugins(a);
  const auto out = single(a, "--out");
  if (!out || out->empty()) throw InputError("sweep needs --out DIR");
  {
    std::error_code ec;
    if (std::filesystem::exists(*out, ec) && !std::filesystem::is_directory(*out, ec))
      throw InputError("--out " + *out + ": exists and is not a folder");
  }
  const Scenario base = resolve_scenario(a);
  const std::vector<std::string> variants =
      single(a, "--variants") ? split_list("--variants", *single(a, "--variants")) : builtin_variant_names();
  const std::vector<std::string> networks = split_list("--networks", single(a, "--networks").value_or("good,medium,bad"));
  const long long k = parse_count("--seeds", single(a, "--seeds").value_or("5"), 1, 100000);
  std::vector<std::uint64_t> seeds;
  for (long long i = 1; i <= k; ++i) seeds.push_back(static_cast<std::uint64_t>(i));
  RunConfig config;
  config.record = parse_record_level(single(a, "--record").value_or("summary"));
  config.plugin_call_budget_s = parse_plugin_budget(a);
  SweepOptions options;
  options.dir = *out;
  // A failed run (a plugin's, say) does not stop the others; the sweep lists the failures at the end.
  options.keep_going = true;
  if (auto j = single(a, "--jobs")) options.jobs = static_cast<unsigned>(parse_count("--jobs", *j, 1, 1024));
  config.max_memory_bytes = parse_max_memory(a);

  // One run's scenario: the base with the run's variant and network.
  auto scenario_for = [&](const std::string& variant, const std::string& network) {
    Scenario s = base;
    apply_option(s, "--variants", "estimators.variant", variant);
    apply_option(s, "--networks", "network.condition", network);
    return s;
  };
  // Every variant and network name is checked before the first run starts, so a bad grid fails
  // at once, naming the option the user typed; so is the memory the runs need together.
  const unsigned concurrent = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  for (const auto& v : variants) {
    for (const auto& n : networks) {
      const Scenario s = scenario_for(v, n);
      validate(s.estimators);  // the components of each variant (a plugin's has none to override)
      check_run_memory(s, config.max_memory_bytes,
                       static_cast<unsigned>(std::min<std::size_t>(concurrent, variants.size() * networks.size() * seeds.size())));
    }
  }
  std::vector<SweepJob> jobs = make_sweep_jobs(*out, variants, networks, seeds);
  // What each run will write as its scenario.yaml: a finished run made from anything else is stale.
  for (SweepJob& job : jobs) {
    Scenario s = scenario_for(job.variant, job.network);
    s.seed = job.seed;
    job.scenario = scenario_to_yaml(s);
  }
  const SweepResult r = run_sweep(jobs, options, [&](const SweepJob& job) {
    Scenario s = scenario_for(job.variant, job.network);
    s.seed = job.seed;
    RunConfig c = config;
    c.out_dir = job.run_dir;
    run_scenario(s, c);
    return 0;
  });
  std::printf("wmsim sweep: %zu runs (%zu done before, %zu run now", r.total, r.skipped, r.ran);
  if (r.stale) std::printf(", %zu of them stale", r.stale);
  std::printf("); summary in %s\n", r.summary_path.c_str());
  return 0;
}

int cmd_compare(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--network", "--against"}, {});
  if (a.positional.size() != 3) throw InputError("usage: wmsim compare DIR A B [--network NET] [--against DIR2]");
  CompareOptions options;
  options.network = single(a, "--network").value_or("");
  options.against = single(a, "--against").value_or("");
  const std::string png = compare_variants(a.positional[0], a.positional[1], a.positional[2], options);
  std::printf("wmsim compare: %s\n", png.c_str());
  return 0;
}

int cmd_report(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {}, {});
  if (a.positional.size() != 1) throw InputError("usage: wmsim report DIR");
  const std::string path = write_report(a.positional[0]);
  std::printf("wmsim report: %s\n", path.c_str());
  return 0;
}

int cmd_render(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--out", "--frames", "--size", "--fps", "--speed", "--from", "--to", "--focus", "--max-frames"}, {});
  if (a.positional.size() != 1) throw InputError("usage: wmsim render RUN_DIR (--out FILE.mp4 | --frames DIR) [options]");
  const std::string run_dir = a.positional[0];
  const auto out = single(a, "--out"), frames = single(a, "--frames");
  if (out.has_value() == frames.has_value()) throw InputError("render needs exactly one of --out FILE.mp4 and --frames DIR");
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
  if (auto v = single(a, "--max-frames")) o.max_frames = static_cast<std::size_t>(parse_count("--max-frames", *v, 1, 100000000));
  validate(o, out.has_value());
  const std::string scenario_path = (std::filesystem::path(run_dir) / run_layout::kScenario).string();
  if (!std::filesystem::is_directory(run_dir)) throw InputError(run_dir + ": no such run folder");
  // Only a finished run is replayed: its summary.csv is written last.
  if (!std::filesystem::is_regular_file(std::filesystem::path(run_dir) / run_layout::kSummary))
    throw InputError(run_dir + ": not a finished run (no " + std::string(run_layout::kSummary) +
                     "); only a run that ran to its end can be rendered");
  // A run of a plugin's variant replays without the plugin: the variant its summary names is
  // taken as recorded.
  for (const SummaryRow& row : read_summary_csv((std::filesystem::path(run_dir) / run_layout::kSummary).string())) {
    if (!find_variant(row.variant)) register_variant({row.variant, "", "", "", true, "the recorded run's variant"});
  }
  const Scenario s = load_scenario_file(scenario_path);
  if (!o.focus.empty()) {
    bool known = false;
    for (const auto& r : s.robots.team) known |= r.name == o.focus;
    if (!known) throw InputError("--focus " + o.focus + ": no robot of that name in " + scenario_path);
  }
  render_run(s, run_dir, o, out.value_or(""), frames.value_or(""), [](std::size_t n, double seconds) {
    std::printf("wmsim render: %zu frames (%.1f s of video)\n", n, seconds);
    std::fflush(stdout);
  });
  std::printf("wmsim render: %s\n", out ? out->c_str() : frames->c_str());
  return 0;
}

int cmd_variants(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--plugin"}, {});
  if (!a.positional.empty()) throw InputError("usage: wmsim variants [--plugin PATH]...");
  load_plugins(a);
  std::printf("%-8s %-14s %-17s %-10s %-6s %s\n", "variant", "localization", "ball", "teammates", "comp.", "description");
  for (const VariantPreset& v : variant_presets()) {
    if (v.localization.empty()) {
      std::printf("%-8s %-49s %s\n", v.name.c_str(), ("plugin " + plugin_of(v.name)).c_str(), v.description.c_str());
      continue;
    }
    std::printf("%-8s %-14s %-17s %-10s %-6s %s\n", v.name.c_str(), v.localization.c_str(), v.ball.c_str(),
                v.teammates.c_str(), v.time_compensation ? "on" : "off", v.description.c_str());
  }
  return 0;
}

int cmd_validate(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--set", "--variant", "--network", "--seed", "--duration", "--max-memory", "--plugin"}, {});
  load_plugins(a);
  const Scenario s = resolve_scenario(a);
  check_run_memory(s, parse_max_memory(a));
  std::cout << scenario_to_yaml(s);
  return 0;
}

volatile std::sig_atomic_t g_stop_signal = 0;
void on_run_signal(int sig) { g_stop_signal = sig; }
bool stop_requested() { return g_stop_signal != 0; }

int cmd_run(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--set", "--variant", "--network", "--seed", "--duration", "--record", "--out", "--max-memory", "--plugin", "--plugin-budget"}, {});
  load_plugins(a);
  const Scenario s = resolve_scenario(a);
  RunConfig config;
  config.max_memory_bytes = parse_max_memory(a);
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
  const RunResult r = run_scenario(s, config);
  std::cout << "wmsim run: variant " << s.estimators.variant << ", network " << enum_name(s.network.condition) << ", seed " << s.seed
            << ", " << s.duration << " s simulated (" << r.periods << " periods, " << r.physics_steps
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
      std::cout << kUsage;
      return 0;
    }
    if (cmd == "run") return cmd_run(args);
    if (cmd == "validate") return cmd_validate(args);
    if (cmd == "sweep") return cmd_sweep(args);
    if (cmd == "compare") return cmd_compare(args);
    if (cmd == "report") return cmd_report(args);
    if (cmd == "render") return cmd_render(args);
    if (cmd == "variants") return cmd_variants(args);
    throw InputError("unknown command '" + cmd + "'; allowed: run, sweep, compare, report, render, validate, variants, help");
  } catch (const SweepInterrupted& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 128 + e.signal_number();
  } catch (const RunInterrupted& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 128 + static_cast<int>(g_stop_signal);
  } catch (const InputError& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 2;
  } catch (const PluginError& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "wmsim: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace wmsim
