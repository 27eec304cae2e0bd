// `import wmsim`: runs and sweeps from Python, with the same scenarios, variants and plugins as
// the command line, returning the summary and the error samples as numpy arrays.
//
//   import wmsim, pandas as pd
//   r = wmsim.run(variant="T", duration=60, overrides={"robots.max_speed": 1.5})
//   pd.DataFrame(r["summary"])            # one row per target kind and quantity
//   r["samples"]["ball.position"]         # every ball position error, float32, m
//   s = wmsim.sweep(variants=["P", "T"], networks=["good"], seeds=3, duration=60)
//   pd.DataFrame(s["summary"])            # pooled over the seeds, as the sweep's summary.csv
//   g = wmsim.sweep(variants=["S", "T"], networks=["bad"], seeds=3, grid={"network.bad.latency_mean": [0.3, 1.0]})
//   g["samples"][("T", "bad", "1.0")]     # every sample of one cell
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "model/run_layout.hpp"
#include "model/variants.hpp"
#include "estimators/world_model.hpp"
#include "eval/samples.hpp"
#include "study/sweep.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/plugins.hpp"
#include "sim/python_plugins.hpp"
#include "sim/run.hpp"
#include "sim/sweep_plan.hpp"
#include "sim/memory.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace wmsim;

namespace {

// A Python value as the YAML text --set takes.
std::string yaml_text(py::handle v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    for (py::handle x : v) s += (s.size() > 1 ? ", " : "") + yaml_text(x);
    return s + "]";
  }
  return py::str(v).cast<std::string>();
}

Scenario make_scenario(const std::optional<std::string>& file, const py::dict& overrides) {
  Scenario s = file ? load_scenario_file(*file) : load_default_scenario();
  for (auto [k, v] : overrides) apply_override(s, py::str(k).cast<std::string>() + "=" + yaml_text(v));
  return s;
}

void set(Scenario& s, const char* key, const std::string& value) { apply_override(s, std::string(key) + "=" + value); }

void finish(Scenario& s, const std::string& source) {
  validate_scenario(s, source);
  validate(s.estimators);
  check_plugin_params(s);
}

// A folder of its own for one run, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "wmsim-python-XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("cannot create a temporary folder");
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

py::dict summary_columns(const std::vector<SummaryRow>& rows, const std::vector<GridAxis>& axes = {}) {
  std::vector<std::string> variant, network, kind, quantity;
  std::vector<std::size_t> n;
  std::vector<double> mn, q1, med, q3, mx, mean, coverage;
  std::vector<std::size_t> report_times;
  for (const SummaryRow& r : rows) {
    report_times.push_back(r.report_times);
    coverage.push_back(r.coverage());
    variant.push_back(r.variant);
    network.push_back(r.network);
    kind.emplace_back(target_kind_name(r.kind));
    quantity.emplace_back(quantity_name(r.quantity));
    n.push_back(r.summary.n);
    mn.push_back(r.summary.min);
    q1.push_back(r.summary.q1);
    med.push_back(r.summary.median);
    q3.push_back(r.summary.q3);
    mx.push_back(r.summary.max);
    mean.push_back(r.summary.mean);
  }
  py::dict d;
  d["variant"] = variant;
  d["network"] = network;
  // A sweep's axes, each a column of its values as YAML text (as summary.csv has them).
  for (std::size_t a = 0; a < axes.size(); ++a) {
    std::vector<std::string> values;
    for (const SummaryRow& r : rows) values.push_back(r.axis_values.at(a));
    d[py::str(axes[a].key)] = values;
  }
  d["target_kind"] = kind;
  d["quantity"] = quantity;
  d["n"] = py::array_t<std::size_t>(static_cast<py::ssize_t>(n.size()), n.data());
  for (auto [name, col] :
       {std::pair{"min", &mn}, {"q1", &q1}, {"median", &med}, {"q3", &q3}, {"max", &mx}, {"mean", &mean}}) {
    d[name] = py::array_t<double>(static_cast<py::ssize_t>(col->size()), col->data());
  }
  d["report_times"] = py::array_t<std::size_t>(static_cast<py::ssize_t>(report_times.size()), report_times.data());
  d["coverage"] = py::array_t<double>(static_cast<py::ssize_t>(coverage.size()), coverage.data());
  return d;
}

py::dict sample_arrays(const ErrorSamples& s) {
  py::dict d;
  // The six of every run, and the opponents' when the run had opponents.
  const std::size_t n = s.has_opponents() ? kNumAllStatistics : kNumStatistics;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string key = std::string(target_kind_name(kAllStatistics[i].kind)) + "." +
                            std::string(quantity_name(kAllStatistics[i].quantity));
    d[py::str(key)] = py::array_t<float>(static_cast<py::ssize_t>(s.series[i].size()), s.series[i].data());
  }
  return d;
}

void load_plugins(const std::vector<std::string>& plugins) {
  for (const auto& p : plugins) load_plugin(p);
}

// One run into `dir` at record level samples.
RunResult run_into(const Scenario& s, const std::string& dir, double plugin_budget, int threads = 1) {
  if (!(plugin_budget > 0) || !std::isfinite(plugin_budget)) {
    throw InputError("plugin_budget: " + format_number(plugin_budget) + "; allowed: a number of seconds above 0");
  }
  if (threads < 1 || threads > 256) {
    throw InputError("threads: " + std::to_string(threads) + "; allowed: 1 to 256");
  }
  RunConfig c;
  c.out_dir = dir;
  c.plugin_call_budget_s = plugin_budget;
  c.threads = threads;
  c.record = RecordLevel::samples;  // errors.bin: the samples returned
  py::gil_scoped_release release;   // a Python plugin takes the lock back for its calls
  return run_scenario(s, c);
}

py::dict run(std::optional<std::string> scenario, std::optional<std::string> variant,
             std::optional<std::string> network, std::optional<std::uint64_t> seed, std::optional<double> duration,
             std::vector<std::string> plugins, py::dict overrides, double plugin_budget, int threads) {
  load_plugins(plugins);
  Scenario s = make_scenario(scenario, overrides);
  if (variant) set(s, "estimators.variant", *variant);
  if (network) set(s, "network.condition", *network);
  if (seed) s.seed = *seed;
  if (duration) set(s, "duration", yaml_text(py::float_(*duration)));
  finish(s, scenario.value_or("scenarios/thesis.yaml"));
  TempDir tmp;
  const fs::path dir = tmp.path / "run";
  const RunResult r = run_into(s, dir.string(), plugin_budget, threads);
  py::dict out;
  out["summary"] = summary_columns(r.summary);
  out["samples"] = sample_arrays(read_error_samples((dir / run_layout::kErrorsBin).string()));
  out["scenario"] = scenario_to_yaml(s);
  return out;
}

py::dict sweep(std::optional<std::string> scenario, std::optional<std::vector<std::string>> variants,
               std::vector<std::string> networks, int seeds, std::optional<double> duration,
               std::vector<std::string> plugins, py::dict overrides, py::dict grid, py::dict vary, double plugin_budget,
               std::optional<std::string> design, py::dict ranges, std::uint64_t design_seed) {
  load_plugins(plugins);
  if (seeds < 1) throw InputError("seeds: " + std::to_string(seeds) + "; allowed: 1 or more");
  const std::vector<std::string> vs = variants.value_or(thesis_variant_names());
  Scenario base = make_scenario(scenario, overrides);
  if (duration) set(base, "duration", yaml_text(py::float_(*duration)));
  if (!grid.empty() && !vary.empty()) throw InputError("sweep: give grid or vary, not both");
  // The grid as `wmsim sweep` plans it (sim/sweep_plan.hpp: the same checks, the options named as
  // here), laid out and pooled in a folder of its own, and run here one after the other.
  SweepRequest r;
  r.worlds = {base};
  r.sources = {scenario.value_or("scenarios/thesis.yaml")};
  r.one_at_a_time = !vary.empty();
  for (auto [k, values] : vary.empty() ? grid : vary) {
    SweepAxisRequest axis{py::str(k).cast<std::string>(), {}, {}};
    for (py::handle v : values) axis.values.push_back(yaml_text(v));
    for (std::size_t i = 0; i < axis.values.size(); ++i) axis.text += (i ? "," : "") + axis.values[i];
    axis.text = axis.key + "=" + axis.text;
    r.axes.push_back(std::move(axis));
  }
  for (auto [k, v] : overrides) r.set_texts.push_back(py::str(k).cast<std::string>() + "=" + yaml_text(v));
  if (duration) r.duration = yaml_text(py::float_(*duration));
  r.variants = vs;
  r.networks = networks;
  r.seeds = static_cast<std::uint64_t>(seeds);
  r.max_memory_bytes = default_memory_limit();
  r.concurrent = 1;
  r.max_time_s = kDefaultRunTimeLimitS;
  r.names = {"grid", "vary", "overrides", "duration", "variants", "networks", "seeds", "scenario", "design", "ranges"};
  if (design) {
    // ranges={"KEY": (LO, HI)}, read as the command line reads --range KEY=LO:HI.
    std::vector<std::string> texts;
    for (auto [k, v] : ranges) {
      const py::sequence lohi = py::reinterpret_borrow<py::sequence>(v);
      if (lohi.size() != 2) throw InputError("ranges " + py::str(k).cast<std::string>() + ": expected (LO, HI)");
      texts.push_back(py::str(k).cast<std::string>() + "=" + yaml_text(lohi[0]) + ":" + yaml_text(lohi[1]));
    }
    r.design = design_request(*design, texts, design_seed, r.names);
  } else if (!ranges.empty()) {
    throw InputError("sweep: ranges go with design=\"lhs:N\"");
  }
  TempDir tmp;
  const SweepPlan plan = plan_sweep(r, tmp.path.string());
  const SweepGrid& g = plan.grid;
  const std::vector<SweepJob>& all_jobs = plan.jobs;
  py::dict failures;  // run folder -> the plugin's failure
  for (const SweepJob& job : all_jobs) {
    // A plugin's failure fails its run, not the sweep: the others are run and pooled.
    try {
      run_into(plan.scenario_of(job), job.run_dir(), plugin_budget);
    } catch (const PluginError& e) {
      failures[py::str(job.folder())] = e.what();
    }
  }
  std::vector<SweepJob> jobs;
  for (const SweepJob& job : all_jobs)
    if (is_finished_run(job.run_dir())) jobs.push_back(job);
  // Every sample of each (variant, network[, axis values...]), in seed order.
  py::dict samples;
  for (std::size_t i = 0; i < jobs.size();) {
    std::size_t j = i;
    std::vector<const SweepJob*> cell;
    while (j < jobs.size() && jobs[j].variant() == jobs[i].variant() && jobs[j].network() == jobs[i].network() &&
           jobs[j].cell == jobs[i].cell) {
      cell.push_back(&jobs[j++]);
    }
    py::list key;
    key.append(jobs[i].variant());
    key.append(jobs[i].network());
    for (const auto& v : jobs[i].axis_values()) key.append(v);
    samples[py::tuple(key)] = sample_arrays(pooled_samples(cell));
    i = j;
  }
  py::dict out;
  out["summary"] = summary_columns(sweep_summary_rows(jobs), g.axes);
  out["samples"] = samples;
  out["failures"] = failures;
  return out;
}

}  // namespace

PYBIND11_MODULE(wmsim, m) {
  m.doc() = "wmsim: multi-robot world-state estimation under communication latency (runs and sweeps)";
  set_python_plugin_loader(load_python_plugin);
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<PluginError>(m, "PluginError", PyExc_RuntimeError);
  // The version of the Python plugin protocol a plugin module declares (INTERFACE_VERSION).
  m.attr("PLUGIN_INTERFACE_VERSION") = kPythonPluginInterfaceVersion;
  m.def(
      "run", &run, py::arg("scenario") = py::none(), py::arg("variant") = py::none(), py::arg("network") = py::none(),
      py::arg("seed") = py::none(), py::arg("duration") = py::none(), py::arg("plugins") = std::vector<std::string>{},
      py::arg("overrides") = py::dict(), py::arg("plugin_budget") = 10.0, py::arg("threads") = 1,
      "One run of the scenario (a YAML file; None: the shipped thesis scenario) with the given variant, network, seed, "
      "duration and key.path overrides; a plugin's call that takes more than plugin_budget seconds ends the run (a "
      "plugin runs in a supervised child process: its crash or hang raises PluginError); the robots' world models "
      "share `threads` threads (as --threads: the same numbers for every count). Returns {'summary': columns, "
      "'samples': {'ball.position': float32 array, ...}, "
      "'scenario': the resolved YAML}.");
  m.def(
      "sweep", &sweep, py::arg("scenario") = py::none(), py::arg("variants") = py::none(),
      py::arg("networks") = std::vector<std::string>{"good", "medium", "bad"}, py::arg("seeds") = 20,
      py::arg("duration") = py::none(), py::arg("plugins") = std::vector<std::string>{},
      py::arg("overrides") = py::dict(), py::arg("grid") = py::dict(), py::arg("vary") = py::dict(),
      py::arg("plugin_budget") = 10.0, py::arg("design") = py::none(), py::arg("ranges") = py::dict(),
      py::arg("design_seed") = 1,
      "The grid variants x networks x grid values x seeds 1..K (grid: {key.path: [values]}, as --grid; or vary: the "
      "same, one key at a time from the scenario's values, as --vary; or design='lhs:N' with ranges={key.path: (lo, "
      "hi)} and design_seed, N points of a Latin hypercube, as --design), run one after the other. Returns {'summary': "
      "columns pooled over the seeds, as the sweep's summary.csv (a column per key), 'samples': {(variant, network, "
      "*key values): {...}}, 'failures': {run: the plugin's failure}}: a run whose plugin fails is listed there and "
      "the others are pooled (over the runs that finished).");
  m.def(
      "variants", [] { return variant_names(); }, "Every variant name, built-in and from the plugins loaded.");
}
