#include "sim/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/errors.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"

namespace wmsim {

namespace {

constexpr const char* kUsage = R"(usage: wmsim COMMAND [ARGS]

commands:
  run [SCENARIO] [--variant V] [--network good|medium|bad] [--seed N] [--duration S]
      [--set key.path=value]... [--record summary|errors|full|particles] [--out DIR]
      one run (SCENARIO defaults to the shipped scenarios/thesis.yaml); writes its files into DIR
      (default runs/VARIANT-NETWORK-SEED)
  validate [SCENARIO] [--set key.path=value]...
      check a scenario; print it fully resolved, or say what is wrong
  help
      this text

exit status: 0 success, 2 bad input, 1 anything else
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

// Loads the scenario named by the first positional word (or the default) and applies the
// command-line settings, in the order: file, --set, then the dedicated options.
Scenario resolve_scenario(const Args& a) {
  if (a.positional.size() > 1) throw InputError("expected at most one scenario file, got '" + a.positional[1] + "' too");
  Scenario s = a.positional.empty() ? load_default_scenario() : load_scenario_file(a.positional[0]);
  std::vector<std::string> sets;
  for (auto [b, e] = a.options.equal_range("--set"); b != e; ++b) apply_override(s, b->second);
  auto set_from = [&](const char* option, const char* key) {
    if (auto v = single(a, option)) {
      if (v->empty()) throw InputError(std::string(option) + ": empty value");
      try {
        apply_override(s, std::string(key) + "=" + *v);
      } catch (const InputError& e) {
        // Re-word the message so it names the option the user typed.
        std::string msg = e.what();
        const std::string prefix = "--set " + std::string(key) + "=" + *v + ": ";
        if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
        throw InputError(std::string(option) + " " + *v + ": " + msg);
      }
    }
  };
  set_from("--variant", "estimators.variant");
  set_from("--network", "network.condition");
  set_from("--seed", "seed");
  set_from("--duration", "duration");
  validate_scenario(s, a.positional.empty() ? "scenarios/thesis.yaml" : a.positional[0]);
  return s;
}

int cmd_validate(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--set", "--variant", "--network", "--seed", "--duration"}, {});
  const Scenario s = resolve_scenario(a);
  std::cout << scenario_to_yaml(s);
  return 0;
}

int cmd_run(const std::vector<std::string>& words) {
  const Args a = parse_args(words, 1, {"--set", "--variant", "--network", "--seed", "--duration", "--record", "--out"}, {});
  const Scenario s = resolve_scenario(a);
  RunConfig config;
  if (auto r = single(a, "--record")) config.record = parse_record_level(*r);
  if (auto o = single(a, "--out")) {
    if (o->empty()) throw InputError("--out: empty folder name");
    config.out_dir = *o;
  } else {
    config.out_dir = "runs/" + s.estimators.variant + "-" + s.network.condition + "-" + std::to_string(s.seed);
  }
  std::error_code ec;
  if (std::filesystem::exists(config.out_dir, ec) && !std::filesystem::is_directory(config.out_dir, ec)) {
    throw InputError("--out " + config.out_dir + ": exists and is not a folder");
  }
  const RunResult r = run_scenario(s, config);
  std::cout << "wmsim run: variant " << s.estimators.variant << ", network " << s.network.condition << ", seed " << s.seed
            << ", " << s.duration << " s simulated (" << r.periods << " periods, " << r.physics_steps
            << " physics steps)\n";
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
    throw InputError("unknown command '" + cmd + "'; allowed: run, validate, help");
  } catch (const InputError& e) {
    std::cerr << "wmsim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "wmsim: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace wmsim
