#include "study/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "base/errors.hpp"
#include "eval/provenance.hpp"
#include "base/files.hpp"
#include "model/params.hpp"
#include "base/rng.hpp"
#include "model/run_layout.hpp"
#include "model/variants.hpp"
#include "eval/sketch.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

auto job_key(const SweepJob& j) {
  return std::make_tuple(variant_rank(j.variant()), std::string_view(j.variant()), network_rank(j.network()),
                         std::string_view(j.network()), j.cell, j.seed);
}

bool job_less(const SweepJob& a, const SweepJob& b) { return job_key(a) < job_key(b); }

bool same_group(const SweepJob& a, const SweepJob& b) {
  return a.variant() == b.variant() && a.network() == b.network() && a.cell == b.cell;
}

}  // namespace

std::string file_name_part(std::string_view s) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '+' || c == '-') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::optional<double> axis_number(std::string_view s) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

bool order_axis_values(std::vector<std::string>& values) {
  for (const std::string& v : values) {
    const auto x = axis_number(v);
    if (!x || !std::isfinite(*x)) return false;
  }
  std::stable_sort(values.begin(), values.end(),
                   [](const std::string& x, const std::string& y) { return *axis_number(x) < *axis_number(y); });
  return true;
}

bool same_axis_value(std::string_view a, std::string_view b) {
  if (a == b) return true;
  const auto x = axis_number(a), y = axis_number(b);
  return x && y && *x == *y;
}

namespace {

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

}  // namespace

// ----- the grid ----------------------------------------------------------------------------

std::size_t SweepGrid::cells() const {
  if (design_points()) return axes.empty() ? 1 : axes[0].values.size();
  std::size_t c = 1;
  if (one_at_a_time()) {
    for (const auto& a : axes) c += a.values.size() - 1;  // check_grid: the baseline is one of them
    return c;
  }
  for (const auto& a : axes) c *= a.values.size();
  return c;
}

std::size_t SweepGrid::runs() const { return variants.size() * networks.size() * cells() * seeds.size(); }

std::vector<std::string> SweepGrid::cell_values(std::size_t c) const {
  if (design_points()) {
    std::vector<std::string> out;
    for (const auto& a : axes) out.push_back(a.values.at(c));
    return out;
  }
  if (one_at_a_time()) {
    std::vector<std::string> out = baseline;
    if (c == 0) return out;
    std::size_t k = c - 1;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      for (const auto& v : axes[i].values) {
        if (v == baseline[i]) continue;
        if (k-- == 0) {
          out[i] = v;
          return out;
        }
      }
    }
    throw std::out_of_range("SweepGrid::cell_values: no cell " + std::to_string(c));
  }
  std::vector<std::string> out(axes.size());
  for (std::size_t i = axes.size(); i-- > 0;) {
    const std::size_t k = axes[i].values.size();
    out[i] = axes[i].values[c % k];
    c /= k;
  }
  return out;
}

std::string SweepGrid::cell_name(std::size_t c) const {
  const std::vector<std::string> values = cell_values(c);
  if (!one_at_a_time()) return cell_folder_name(axes, values);
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (values[i] != baseline[i]) return cell_folder_name({axes[i]}, {values[i]});
  }
  return "baseline";
}

std::string run_name(std::string_view variant, std::string_view network, std::uint64_t seed) {
  return std::string(variant) + "-" + std::string(network) + "-" + std::to_string(seed);
}

SweepJob::SweepJob(std::shared_ptr<const SweepJobNames> names, std::uint16_t variant, std::uint16_t network,
                   std::uint32_t cell_index, std::uint64_t seed_value)
    : seed(seed_value), cell(cell_index), names_(std::move(names)), variant_(variant), network_(network) {}

SweepJob SweepJob::alone(const std::string& runs_dir, const std::string& variant, const std::string& network,
                         std::uint64_t seed) {
  auto names = std::make_shared<SweepJobNames>();
  names->runs_dir = runs_dir;
  names->variants = {variant};
  names->networks = {network};
  names->cell_values = {{}};
  names->cell_names = {""};
  return SweepJob(std::move(names), 0, 0, 0, seed);
}

std::string SweepJob::name() const { return run_name(variant(), network(), seed); }

std::string SweepJob::folder() const { return cell_name().empty() ? name() : cell_name() + "/" + name(); }

std::string SweepJob::run_dir() const { return names_->runs_dir + "/" + folder(); }

std::string cell_folder_name(const std::vector<GridAxis>& axes, const std::vector<std::string>& values) {
  Where pairs;
  for (std::size_t i = 0; i < axes.size() && i < values.size(); ++i) pairs.emplace_back(axes[i].key, values[i]);
  return where_label(pairs);
}

int network_rank(std::string_view network) {
  // The three presets in their order (good, medium, bad); any other name, custom included, after.
  constexpr int kOther = static_cast<int>(NetworkCondition::custom);
  const auto c = enum_from_name<NetworkCondition>(network);
  return c ? std::min(static_cast<int>(*c), kOther) : kOther;
}

void check_grid(const SweepGrid& grid, const SweepOptionNames& o) {
  const auto names = [](const std::string& option, const char* what, const std::vector<std::string>& list) {
    if (list.empty()) throw InputError(std::string("sweep: no ") + what + " given");
    std::set<std::string> seen;
    for (const auto& v : list) {
      if (!is_name_part(v)) throw InputError(option + ": " + what + " '" + v + "' must be letters, digits or '_'");
      if (!seen.insert(v).second) throw InputError(option + ": '" + v + "' listed twice");
    }
  };
  names(o.variants, "variants", grid.variants);
  names(o.networks, "networks", grid.networks);
  if (grid.seeds.empty()) throw InputError("sweep: no seeds given");
  std::set<std::uint64_t> seeds(grid.seeds.begin(), grid.seeds.end());
  if (seeds.size() != grid.seeds.size()) throw InputError(o.seeds + ": a seed is listed twice");
  // A grid's runs fit in memory and in a file system: at most kMaxRuns.
  constexpr double kMaxRuns = 1e8;
  double runs = static_cast<double>(grid.variants.size() * grid.networks.size() * grid.seeds.size());
  if (grid.design_points()) {
    runs *= static_cast<double>(grid.cells());  // one cell per point
  } else if (grid.one_at_a_time()) {
    double cells = 1;
    for (const auto& a : grid.axes) cells += static_cast<double>(a.values.size());
    runs *= cells;
  } else {
    for (const auto& a : grid.axes) runs *= static_cast<double>(std::max<std::size_t>(a.values.size(), 1));
  }
  if (runs > kMaxRuns) {
    char n[32];
    std::snprintf(n, sizeof n, "%.4g", runs);
    throw InputError("sweep: the grid has " + std::string(n) +
                     " runs; at most 100 000 000 are allowed (split the study)");
  }
  std::set<std::string> keys;
  for (const auto& a : grid.axes) {
    const std::string axis_option = grid.one_at_a_time() ? o.vary : grid.design_points() ? o.range : o.grid;
    const std::string option = a.key == kScenarioAxis ? o.scenarios : axis_option + " " + a.key;
    if (a.key.empty()) throw InputError(axis_option + ": an axis without a key");
    if (!keys.insert(a.key).second) throw InputError(option + ": the axis " + a.key + " is given twice");
    if (a.values.empty()) throw InputError(option + ": no values");
    std::set<std::string> values;
    std::set<double> numbers;
    for (const auto& v : a.values) {
      if (v.empty()) throw InputError(option + ": an empty value");
      if (grid.design_points()) continue;  // a design's points may share a value of one key
      if (!values.insert(v).second) throw InputError(option + ": the value " + v + " is listed twice");
      // 1 and 1.0 would be two cells that no --where could tell apart.
      if (const auto x = axis_number(v); x && !numbers.insert(*x).second) {
        throw InputError(option + ": the value " + v + " equals another as a number");
      }
    }
  }
  if (grid.design_points()) {
    if (grid.one_at_a_time()) throw InputError(o.design + ": a design of points cannot also be one at a time");
    if (grid.axes.empty()) throw InputError(o.design + ": a design of points needs at least one " + o.range);
    for (const auto& a : grid.axes) {
      if (a.values.size() != grid.axes[0].values.size()) {
        throw InputError(o.design + ": every axis of a design of points has one value per point (" + a.key + " has " +
                         std::to_string(a.values.size()) + ", " + grid.axes[0].key + " " +
                         std::to_string(grid.axes[0].values.size()) + ")");
      }
    }
    std::set<std::vector<std::string>> cells;
    for (std::size_t c = 0; c < grid.axes[0].values.size(); ++c) {
      if (!cells.insert(grid.cell_values(c)).second) {
        throw InputError(o.design + ": two points of the design are the same cell (" + grid.cell_name(c) +
                         "); widen a " + o.range + " or take fewer points");
      }
    }
  }
  if (grid.one_at_a_time()) {
    if (grid.baseline.size() != grid.axes.size()) {
      throw InputError(o.vary + ": " + std::to_string(grid.baseline.size()) + " baseline values for " +
                       std::to_string(grid.axes.size()) + " axes");
    }
    for (std::size_t i = 0; i < grid.axes.size(); ++i) {
      const auto& a = grid.axes[i];
      if (a.key == kScenarioAxis) {
        throw InputError(o.vary + ": the world (" + o.scenarios + ") cannot be varied one at a time");
      }
      if (std::find(a.values.begin(), a.values.end(), grid.baseline[i]) == a.values.end()) {
        throw InputError(o.vary + " " + a.key + ": the baseline value " + grid.baseline[i] +
                         " is not one of its values");
      }
    }
  }
}

void set_one_at_a_time_baselines(SweepGrid& grid, const std::vector<std::string>& scenario_values) {
  if (scenario_values.size() != grid.axes.size()) {
    throw std::invalid_argument("set_one_at_a_time_baselines: one scenario value per axis");
  }
  grid.baseline.clear();
  for (std::size_t i = 0; i < grid.axes.size(); ++i) {
    GridAxis& axis = grid.axes[i];
    const std::string& base = scenario_values[i];
    const auto same = std::find_if(axis.values.begin(), axis.values.end(),
                                   [&](const std::string& v) { return same_axis_value(v, base); });
    if (same != axis.values.end()) {
      grid.baseline.push_back(*same);
      continue;
    }
    auto at = axis.values.end();
    const auto bn = axis_number(base);
    if (bn && std::all_of(axis.values.begin(), axis.values.end(),
                          [](const std::string& v) { return axis_number(v).has_value(); })) {
      at = std::find_if(axis.values.begin(), axis.values.end(),
                        [&](const std::string& v) { return *axis_number(v) > *bn; });
    }
    axis.values.insert(at, base);
    grid.baseline.push_back(base);
  }
}

std::vector<SweepJob> make_sweep_jobs(const std::string& dir, const SweepGrid& grid) {
  check_grid(grid);
  const std::size_t cells = grid.cells();
  if (grid.variants.size() > std::numeric_limits<std::uint16_t>::max() ||
      grid.networks.size() > std::numeric_limits<std::uint16_t>::max() ||
      cells > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("sweep: " + std::to_string(grid.variants.size()) + " variants, " +
                     std::to_string(grid.networks.size()) + " networks and " + std::to_string(cells) +
                     " cells; at most 65535, 65535 and 4294967295");
  }
  auto names = std::make_shared<SweepJobNames>();
  names->runs_dir = (fs::path(dir) / "runs").string();
  names->variants = grid.variants;
  names->networks = grid.networks;
  names->cell_values.resize(cells);
  names->cell_names.resize(cells);
  std::set<std::string> distinct;
  for (std::size_t c = 0; c < cells; ++c) {
    names->cell_values[c] = grid.cell_values(c);
    names->cell_names[c] = grid.cell_name(c);
    if (!distinct.insert(names->cell_names[c]).second) {
      throw InputError("sweep: two cells of the grid share the folder " + names->cell_names[c]);
    }
  }
  std::vector<SweepJob> jobs;
  jobs.reserve(grid.runs());
  for (std::size_t v = 0; v < grid.variants.size(); ++v) {
    for (std::size_t n = 0; n < grid.networks.size(); ++n) {
      for (std::size_t c = 0; c < cells; ++c) {
        for (auto s : grid.seeds) {
          jobs.emplace_back(names, static_cast<std::uint16_t>(v), static_cast<std::uint16_t>(n),
                            static_cast<std::uint32_t>(c), s);
        }
      }
    }
  }
  std::sort(jobs.begin(), jobs.end(), job_less);
  return jobs;
}

std::vector<SweepJob> make_sweep_jobs(const std::string& dir, const std::vector<std::string>& variants,
                                      const std::vector<std::string>& networks,
                                      const std::vector<std::uint64_t>& seeds) {
  return make_sweep_jobs(dir, SweepGrid{variants, networks, seeds, {}, {}, {}});
}

std::vector<SweepJob> shard_jobs(const std::vector<SweepJob>& jobs, std::size_t k, std::size_t n) {
  if (n == 0 || k == 0 || k > n)
    throw InputError("--shard " + std::to_string(k) + "/" + std::to_string(n) + ": need 1 <= K <= N");
  std::vector<SweepJob> out;
  for (std::size_t i = k - 1; i < jobs.size(); i += n) out.push_back(jobs[i]);
  return out;
}

// ----- sweep.yaml --------------------------------------------------------------------------

std::string sweep_definition_yaml(const SweepGrid& grid) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "variants" << YAML::Value << YAML::Flow << grid.variants;
  e << YAML::Key << "networks" << YAML::Value << YAML::Flow << grid.networks;
  e << YAML::Key << "seeds" << YAML::Value << YAML::Flow << grid.seeds;
  e << YAML::Key << "axes" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < grid.axes.size(); ++i) {
    const GridAxis& a = grid.axes[i];
    e << YAML::BeginMap << YAML::Key << "key" << YAML::Value << a.key << YAML::Key << "values" << YAML::Value
      << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : a.values) e << YAML::DoubleQuoted << v;
    e << YAML::EndSeq;
    if (grid.one_at_a_time()) e << YAML::Key << "baseline" << YAML::Value << YAML::DoubleQuoted << grid.baseline[i];
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (grid.one_at_a_time()) e << YAML::Key << "design" << YAML::Value << "one_at_a_time";
  if (grid.design_points()) {
    e << YAML::Key << "design" << YAML::Value << "points" << YAML::Key << "points" << YAML::Value << YAML::DoubleQuoted
      << grid.points;
  }
  e << YAML::EndMap;
  return "# The grid of a wmsim sweep: what `wmsim sweep DIR --status`, --collect, compare, report and plot read.\n" +
         std::string(e.c_str()) + "\n";
}

void write_sweep_definition(const std::string& dir, const SweepGrid& grid) {
  fs::create_directories(dir);
  write_file_atomically((fs::path(dir) / kSweepFile).string(), sweep_definition_yaml(grid));
}

SweepGrid read_sweep_definition(const std::string& dir) {
  const std::string path = (fs::path(dir) / kSweepFile).string();
  const std::string text = read_file_bounded(path, 64u << 20, "sweep definition");
  const auto where = [&](const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return m.is_null() ? path + ": "
                       : path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
  };
  SweepGrid g;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw InputError(path + ": expected a mapping with variants, networks, seeds and axes");
    const auto list = [&](const char* key) {
      const YAML::Node n = root[key];
      if (!n || !n.IsSequence()) throw InputError(where(root) + "'" + key + "' must be a list");
      return n;
    };
    for (const auto& x : list("variants")) g.variants.push_back(x.as<std::string>());
    for (const auto& x : list("networks")) g.networks.push_back(x.as<std::string>());
    for (const auto& x : list("seeds")) {
      try {
        g.seeds.push_back(x.as<std::uint64_t>());
      } catch (const YAML::Exception&) {
        throw InputError(where(x) + "seeds: '" + x.as<std::string>() + "' is not a whole number >= 0");
      }
    }
    bool one_at_a_time = false;
    if (const YAML::Node d = root["design"]) {
      const std::string design = d.as<std::string>();
      if (design != "one_at_a_time" && design != "product" && design != "points") {
        throw InputError(where(d) + "design: '" + design +
                         "' is not allowed; allowed: product, one_at_a_time or points");
      }
      one_at_a_time = design == "one_at_a_time";
      if (design == "points") {
        const YAML::Node p = root["points"];
        if (!p || p.as<std::string>().empty()) throw InputError(where(d) + "a design of points needs 'points'");
        g.points = p.as<std::string>();
      }
    }
    for (const auto& a : list("axes")) {
      if (!a.IsMap() || !a["key"] || !a["values"] || !a["values"].IsSequence()) {
        throw InputError(where(a) + "an axis needs 'key' and a list of 'values'");
      }
      GridAxis axis{a["key"].as<std::string>(), {}};
      for (const auto& v : a["values"]) axis.values.push_back(v.as<std::string>());
      if (one_at_a_time) {
        if (!a["baseline"]) throw InputError(where(a) + "an axis of a one_at_a_time design needs its 'baseline'");
        g.baseline.push_back(a["baseline"].as<std::string>());
      }
      g.axes.push_back(std::move(axis));
    }
    if (one_at_a_time && g.axes.empty()) throw InputError(where(root) + "a one_at_a_time design needs axes");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " +
                     e.msg);
  }
  try {
    check_grid(g);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return g;
}

// ----- finished runs -----------------------------------------------------------------------

namespace {
fs::path cost_path(const SweepJob& job) {
  return fs::path(job.runs_dir()).parent_path() / kCostDir / (job.folder() + ".cost");
}
}  // namespace

void write_run_cost(const SweepJob& job, const RunCost& cost) {
  const fs::path p = cost_path(job);
  fs::create_directories(p.parent_path());
  char text[128];
  std::snprintf(text, sizeof text, "cpu_seconds %.6f\npeak_rss_bytes %.0f\n", cost.cpu_s, cost.peak_rss_bytes);
  write_file_atomically(p.string(), text);
}

std::optional<RunCost> read_run_cost(const SweepJob& job) {
  std::ifstream in(cost_path(job));
  std::string k1, k2;
  RunCost c;
  if (!(in >> k1 >> c.cpu_s >> k2 >> c.peak_rss_bytes) || k1 != "cpu_seconds" || k2 != "peak_rss_bytes")
    return std::nullopt;
  return c;
}

void write_sweep_plan(const std::string& dir, const std::vector<SweepJob>& jobs) {
  std::string text = "wmsim-sweep-plan 1 " + std::to_string(jobs.size()) + "\n";
  text.reserve(text.size() + 17 * jobs.size());
  char line[24];
  for (const SweepJob& j : jobs) {
    std::snprintf(line, sizeof line, "%016llx\n", static_cast<unsigned long long>(j.scenario_hash));
    text += line;
  }
  write_file_atomically((fs::path(dir) / kPlanFile).string(), text);
}

std::vector<std::uint64_t> read_sweep_plan(const std::string& dir, std::size_t expected) {
  std::ifstream in(fs::path(dir) / kPlanFile);
  std::string magic, version;
  std::size_t n = 0;
  if (!(in >> magic >> version >> n) || magic != "wmsim-sweep-plan" || version != "1" || n != expected) return {};
  std::vector<std::uint64_t> out;
  out.reserve(n);
  std::string h;
  while (out.size() < n && in >> h) {
    std::uint64_t v = 0;
    const auto r = std::from_chars(h.data(), h.data() + h.size(), v, 16);
    if (r.ec != std::errc() || r.ptr != h.data() + h.size()) return {};
    out.push_back(v);
  }
  return out.size() == n ? out : std::vector<std::uint64_t>{};
}

bool is_finished_run(const std::string& run_dir) {
  return fs::is_regular_file(fs::path(run_dir) / run_layout::kSummary);
}

namespace {
// The top-level "seed: N" line of a written scenario (at the start of a line, no indentation):
// where it starts and ends (after its newline); npos when there is none.
std::pair<std::size_t, std::size_t> seed_line(std::string_view yaml) {
  std::size_t at = yaml.rfind("seed: ", 0) == 0 ? 0 : yaml.find("\nseed: ");
  if (at == std::string_view::npos) return {at, at};
  if (at > 0 || yaml[0] == '\n') ++at;
  const std::size_t end = yaml.find('\n', at);
  return {at, end == std::string_view::npos ? yaml.size() : end + 1};
}
}  // namespace

std::uint64_t scenario_yaml_hash_unseeded(std::string_view yaml) {
  const auto [b, e] = seed_line(yaml);
  if (b == std::string_view::npos) return fnv1a64(yaml);
  return fnv1a64(yaml.substr(e), fnv1a64(yaml.substr(0, b)));  // the text before the line, then after it
}

std::uint64_t seeded_scenario_hash(std::uint64_t unseeded, std::uint64_t seed) {
  char bytes[8];  // the seed's bytes, least significant first
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((seed >> (8 * i)) & 0xff);
  const std::uint64_t h = fnv1a64(std::string_view(bytes, 8), unseeded);
  return h == 0 ? 1 : h;  // 0 means "not known"
}

std::uint64_t scenario_yaml_hash(std::string_view yaml) {
  const auto [b, e] = seed_line(yaml);
  std::uint64_t seed = 0;
  if (b != std::string_view::npos) {
    const std::string_view line = yaml.substr(b + 6, e - b - 6);
    std::from_chars(line.data(), line.data() + line.size(), seed);
  }
  return seeded_scenario_hash(scenario_yaml_hash_unseeded(yaml), seed);
}

bool made_from_scenario(const SweepJob& job) {
  if (job.scenario_hash == 0) return true;
  std::ifstream in(fs::path(job.run_dir()) / run_layout::kScenario, std::ios::binary);
  if (!in) return false;
  const std::string stored((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return scenario_yaml_hash(stored) == job.scenario_hash;
}

// ----- pooling -----------------------------------------------------------------------------

namespace {

// A finished run's summary.csv, checked against its folder; returns the sample counts (and, if
// asked, the report slots).
std::array<std::size_t, kNumAllStatistics> checked_counts(
    const SweepJob& job, std::array<std::size_t, kNumAllStatistics>* report_times = nullptr) {
  const std::string summary_path = (fs::path(job.run_dir()) / run_layout::kSummary).string();
  const std::vector<SummaryRow> rows = read_summary_csv(summary_path);
  if (rows.size() != kNumStatistics && rows.size() != kNumAllStatistics) {
    throw InputError(summary_path + ": " + std::to_string(rows.size()) + " rows, expected " +
                     std::to_string(kNumStatistics) + " (" + std::to_string(kNumAllStatistics) + " with opponents)");
  }
  std::array<std::size_t, kNumAllStatistics> n{};
  for (const auto& r : rows) {
    if (r.variant != job.variant() || r.network != job.network()) {
      throw InputError(summary_path + ": holds variant " + r.variant + " on network " + r.network +
                       ", but the folder is " + job.name());
    }
    n[statistic_index(r.kind, r.quantity)] = r.summary.n;
    if (report_times) (*report_times)[statistic_index(r.kind, r.quantity)] = r.report_times;
  }
  return n;
}

std::string count_mismatch(const SweepJob& job, std::size_t i, std::size_t summary_n, std::size_t file_n,
                           std::string_view file) {
  return (fs::path(job.run_dir()) / run_layout::kSummary).string() + ": " +
         std::string(target_kind_name(kAllStatistics[i].kind)) + " " +
         std::string(quantity_name(kAllStatistics[i].quantity)) + " has n = " + std::to_string(summary_n) + " but " +
         std::string(file) + " holds " + std::to_string(file_n) + " samples";
}

using ReportTimes = std::array<std::size_t, kNumAllStatistics>;

// Reads one finished run's samples, checked against its summary.csv (whose report times go to
// `report_times` when given).
ErrorSamples read_run_samples(const SweepJob& job, ReportTimes* report_times = nullptr) {
  const auto n = checked_counts(job, report_times);
  ErrorSamples s = read_error_samples((fs::path(job.run_dir()) / run_layout::kErrorsBin).string());
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) {
    if (n[i] != s.series[i].size())
      throw InputError(count_mismatch(job, i, n[i], s.series[i].size(), run_layout::kErrorsBin));
  }
  return s;
}

ErrorSketches read_run_sketches(const SweepJob& job, ReportTimes* report_times) {
  const auto n = checked_counts(job, report_times);
  ErrorSketches s = read_error_sketches((fs::path(job.run_dir()) / run_layout::kErrorsSketch).string());
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) {
    if (n[i] != s.series[i].count()) {
      throw InputError(
          count_mismatch(job, i, n[i], static_cast<std::size_t>(s.series[i].count()), run_layout::kErrorsSketch));
    }
  }
  return s;
}

}  // namespace

bool runs_kept_samples(const std::vector<const SweepJob*>& runs) {
  return std::all_of(runs.begin(), runs.end(), [](const SweepJob* r) {
    return fs::is_regular_file(fs::path(r->run_dir()) / run_layout::kErrorsBin);
  });
}

double PooledRuns::coverage(std::size_t statistic) const {
  const std::size_t m = report_times[statistic];
  return m > 0 ? static_cast<double>(stats[statistic].summary.n) / static_cast<double>(m)
               : std::numeric_limits<double>::quiet_NaN();
}

PooledRuns pool_runs(const std::vector<const SweepJob*>& runs) {
  PooledRuns out;
  // The report slots, from each summary.csv as it is read for its counts: summed only when every
  // run says (one summary.csv without them: unknown).
  bool all_known = true;
  const auto add = [&](const ReportTimes& m) {
    for (std::size_t i = 0; i < kNumAllStatistics; ++i) out.report_times[i] += m[i];
    all_known &= m[0] > 0;
  };
  out.exact = runs_kept_samples(runs);
  if (out.exact) {
    ErrorSamples pooled;
    for (const SweepJob* r : runs) {
      ReportTimes m{};
      pooled.append(read_run_samples(*r, &m));
      add(m);
    }
    for (std::size_t i = 0; i < kNumAllStatistics; ++i)
      out.stats[i] = box_stats(std::span<const float>(pooled.series[i]));
  } else {
    ErrorSketches pooled;
    for (const SweepJob* r : runs) {
      ReportTimes m{};
      pooled.merge(read_run_sketches(*r, &m));
      add(m);
    }
    for (std::size_t i = 0; i < kNumAllStatistics; ++i) out.stats[i] = pooled.series[i].box_stats();
  }
  if (!all_known) out.report_times.fill(0);
  return out;
}

std::vector<SummaryRow> sweep_summary_rows(const std::vector<SweepJob>& jobs) {
  std::vector<SweepJob> sorted = jobs;
  std::sort(sorted.begin(), sorted.end(), job_less);
  std::vector<SummaryRow> rows;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    std::vector<const SweepJob*> group;
    while (j < sorted.size() && same_group(sorted[j], sorted[i])) group.push_back(&sorted[j++]);
    const PooledRuns pooled = pool_runs(group);
    // The opponents' rows when the cell's runs had opponents.
    const std::size_t n_rows = pooled.has_opponents() ? kNumAllStatistics : kNumStatistics;
    for (std::size_t k = 0; k < n_rows; ++k) {
      SummaryRow row{
          sorted[i].variant(),     sorted[i].network(),    kAllStatistics[k].kind,  kAllStatistics[k].quantity,
          pooled.stats[k].summary, pooled.report_times[k], sorted[i].axis_values(), {}};
      rows.push_back(std::move(row));
    }
    i = j;
  }
  return rows;
}

std::map<std::string, std::string> runs_made_by(const std::vector<SweepJob>& runs, bool allow_mixed) {
  // The distinct identities (scenario aside), and a run of each, for the message.
  struct Seen {
    RunIdentity code;
    const SweepJob* run;
  };
  std::vector<Seen> seen;
  std::map<std::string, std::vector<std::size_t>> of_variant;  // variant -> indices into seen
  const auto folder = [](const SweepJob& j) { return j.run_dir(); };
  for (const SweepJob& r : runs) {
    const std::optional<RunIdentity> stored = read_provenance(r.run_dir());
    RunIdentity code = stored ? *stored : RunIdentity{};
    code.scenario_sha256.clear();
    std::size_t k = 0;
    while (k < seen.size() && !(seen[k].code == code)) ++k;
    if (k == seen.size()) seen.push_back({code, &r});
    auto& list = of_variant[r.variant()];
    if (std::find(list.begin(), list.end(), k) == list.end()) list.push_back(k);
    if (allow_mixed) continue;
    const Seen& first = seen.front();
    const auto unknown = [](const RunIdentity& c) { return c.build_id.empty(); };
    std::string why;
    if (first.code.version != code.version || first.code.build_id != code.build_id) {
      why = unknown(first.code) || unknown(code) ? "one of them has no provenance.yaml"
                                                 : "they were made by different builds";
      why += " (" + first.code.code_label() + " against " + code.code_label() + ")";
      throw MixedProvenance(
          "runs made by different code cannot be pooled: " + folder(*first.run) + " and " + folder(r) + ": " + why +
          "; run the sweep again to remake the stale runs, or give --reuse-stale to pool them anyway");
    }
    if (list.size() > 1) {
      const Seen& other = seen[list.front()];
      throw MixedProvenance("runs of variant " + r.variant() +
                            " made by different plugin files cannot be pooled: " + folder(*other.run) + " (" +
                            other.code.code_label() + ") and " + folder(r) + " (" + code.code_label() +
                            "); run the sweep again to remake the stale runs, or give --reuse-stale "
                            "to pool them anyway");
    }
  }
  std::map<std::string, std::string> out;
  for (const auto& [variant, list] : of_variant) {
    std::string label;
    for (std::size_t k : list) {
      const std::string one =
          seen[k].code.build_id.empty() ? std::string("unknown (no provenance.yaml)") : seen[k].code.code_label();
      label += (label.empty() ? "" : " | ") + one;
    }
    out[variant] = list.size() > 1 ? "mixed: " + label : label;
  }
  return out;
}

void write_sweep_summary(const std::string& path, const std::vector<SweepJob>& jobs, const std::vector<GridAxis>& axes,
                         bool allow_mixed) {
  std::vector<std::string> keys;
  for (const auto& a : axes) keys.push_back(a.key);
  const std::map<std::string, std::string> made_by = runs_made_by(jobs, allow_mixed);
  std::vector<SummaryRow> rows = sweep_summary_rows(jobs);
  for (SummaryRow& r : rows) r.made_by = made_by.at(r.variant);
  write_summary_csv(path, rows, keys, true);
}

// ----- the index ---------------------------------------------------------------------------

std::vector<std::string> SweepIndex::variants() const {
  std::vector<std::string> out;
  for (const auto& r : runs) {
    if (std::find(out.begin(), out.end(), r.variant()) == out.end()) out.push_back(r.variant());
  }
  return out;  // runs are sorted, so these are in canonical order
}

std::vector<std::string> SweepIndex::networks() const {
  std::vector<std::string> out;
  for (const auto& r : runs) {
    if (std::find(out.begin(), out.end(), r.network()) == out.end()) out.push_back(r.network());
  }
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    return std::make_tuple(network_rank(a), a) < std::make_tuple(network_rank(b), b);
  });
  return out;
}

std::vector<std::uint64_t> SweepIndex::seeds(std::string_view variant, std::string_view network) const {
  std::vector<std::uint64_t> out;
  for (const auto& r : runs) {
    if (r.variant() == variant && r.network() == network) out.push_back(r.seed);
  }
  return out;
}

bool SweepIndex::has_variant(std::string_view variant) const {
  return std::any_of(runs.begin(), runs.end(), [&](const SweepJob& r) { return r.variant() == variant; });
}

bool SweepIndex::has(std::string_view variant, std::string_view network) const {
  return std::any_of(runs.begin(), runs.end(),
                     [&](const SweepJob& r) { return r.variant() == variant && r.network() == network; });
}

std::vector<const SweepJob*> SweepIndex::runs_of(std::string_view variant, std::string_view network) const {
  std::vector<const SweepJob*> out;
  for (const auto& r : runs) {
    if (r.variant() == variant && r.network() == network) out.push_back(&r);
  }
  std::stable_sort(out.begin(), out.end(), [](const SweepJob* a, const SweepJob* b) { return a->seed < b->seed; });
  return out;
}

std::pair<std::size_t, std::size_t> SweepIndex::seeds_per_cell() const {
  std::map<std::tuple<std::string, std::string, std::uint32_t>, std::set<std::uint64_t>> seeds;
  for (const SweepJob& r : runs) seeds[{r.variant(), r.network(), r.cell}].insert(r.seed);
  std::size_t fewest = SIZE_MAX, most = 0;
  for (const auto& kv : seeds) {
    fewest = std::min(fewest, kv.second.size());
    most = std::max(most, kv.second.size());
  }
  return seeds.empty() ? std::pair<std::size_t, std::size_t>{0, 0} : std::pair{fewest, most};
}

std::vector<std::string> SweepIndex::values_of(std::string_view key) const {
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (axes[i].key != key) continue;
    std::vector<std::string> out;
    for (const auto& v : axes[i].values) {
      // A design's points may share a value of one key: each value once.
      if (std::find(out.begin(), out.end(), v) != out.end()) continue;
      if (std::any_of(runs.begin(), runs.end(), [&](const SweepJob& r) { return r.axis_values()[i] == v; }))
        out.push_back(v);
    }
    return out;
  }
  return {};
}

namespace {
SweepIndex scan_sweep_folders(const std::string& dir);
}  // namespace

SweepIndex scan_sweep(const std::string& dir, bool allow_mixed_code) {
  SweepIndex index = scan_sweep_folders(dir);
  index.made_by = runs_made_by(index.runs, allow_mixed_code);
  return index;
}

namespace {

SweepIndex scan_sweep_folders(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such sweep folder");
  const fs::path runs_dir = fs::path(dir) / "runs";
  const bool defined = fs::is_regular_file(fs::path(dir) / kSweepFile);
  // A defined sweep whose runs have not started yet (a Slurm array still queued) has none.
  if (!defined && !fs::is_directory(runs_dir)) throw InputError(runs_dir.string() + ": missing; not a sweep folder");
  SweepIndex index;
  index.dir = dir;
  if (defined) {
    index.grid = read_sweep_definition(dir);
    index.axes = index.grid->axes;
    for (SweepJob& job : make_sweep_jobs(dir, *index.grid)) {
      if (is_finished_run(job.run_dir())) {
        index.runs.push_back(std::move(job));
      } else if (fs::exists(job.run_dir()) || fs::exists(job.run_dir() + ".partial")) {
        index.unfinished.push_back(job.folder());
      }
    }
    return index;
  }
  // A sweep folder without sweep.yaml: every VARIANT-NETWORK-SEED folder.
  const auto index_of = [](std::vector<std::string>& list, const std::string& v) {
    const auto it = std::find(list.begin(), list.end(), v);
    if (it != list.end()) return static_cast<std::size_t>(it - list.begin());
    list.push_back(v);
    return list.size() - 1;
  };
  const auto flat = std::make_shared<SweepJobNames>();
  flat->runs_dir = runs_dir.string();
  flat->cell_values = {{}};
  flat->cell_names = {""};
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    const auto d1 = name.find('-');
    const auto d2 = d1 == std::string::npos ? d1 : name.find('-', d1 + 1);
    if (d2 == std::string::npos || name.find('-', d2 + 1) != std::string::npos) continue;
    const std::string variant = name.substr(0, d1);
    const std::string network = name.substr(d1 + 1, d2 - d1 - 1);
    std::uint64_t seed = 0;
    const std::string_view seed_text = std::string_view(name).substr(d2 + 1);
    const auto r = std::from_chars(seed_text.data(), seed_text.data() + seed_text.size(), seed);
    if (r.ec != std::errc() || r.ptr != seed_text.data() + seed_text.size() || !is_name_part(variant) ||
        !is_name_part(network) || seed_text.empty()) {
      continue;
    }
    // One shared table of the folder's names (variants and networks in order of first sight).
    const std::size_t vi = index_of(flat->variants, variant);
    const std::size_t ni = index_of(flat->networks, network);
    if (vi > std::numeric_limits<std::uint16_t>::max() || ni > std::numeric_limits<std::uint16_t>::max()) {
      throw InputError(runs_dir.string() + ": more than 65536 variants or networks");
    }
    SweepJob job(flat, static_cast<std::uint16_t>(vi), static_cast<std::uint16_t>(ni), 0, seed);
    if (is_finished_run(job.run_dir())) {
      index.runs.push_back(std::move(job));
    } else {
      index.unfinished.push_back(name);
    }
  }
  std::sort(index.runs.begin(), index.runs.end(), job_less);
  std::sort(index.unfinished.begin(), index.unfinished.end());
  return index;
}

}  // namespace

// ----- slices ------------------------------------------------------------------------------

std::pair<std::string, std::string> parse_where(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError(option + " " + text + ": expected KEY=VALUE, KEY an axis of the sweep");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

SweepIndex select_runs(const SweepIndex& index, const Where& where, const std::string& option) {
  SweepIndex out = index;
  for (const auto& pinned : where) {
    // Named copies: lambdas below use them (clang 14 cannot capture structured bindings).
    const std::string& key = pinned.first;
    const std::string& value = pinned.second;
    std::size_t a = index.axes.size();
    for (std::size_t i = 0; i < index.axes.size(); ++i) {
      if (index.axes[i].key == key) a = i;
    }
    if (a == index.axes.size()) {
      std::vector<std::string> keys;
      for (const auto& ax : index.axes) keys.push_back(ax.key);
      throw InputError(option + " " + key + "=" + value + ": " + key + " is not an axis of the sweep in " + index.dir +
                       (keys.empty() ? std::string("; it has none") : "; its axes: " + join(keys)));
    }
    // The value as written, else the value equal as a number (0.60 for 0.6).
    const bool exact =
        std::any_of(out.runs.begin(), out.runs.end(), [&](const SweepJob& r) { return r.axis_values()[a] == value; });
    const auto matches = [&](const std::string& v) { return exact ? v == value : same_axis_value(v, value); };
    std::vector<SweepJob> kept;
    for (auto& r : out.runs) {
      if (matches(r.axis_values()[a])) kept.push_back(std::move(r));
    }
    if (kept.empty()) {
      throw InputError(option + " " + key + "=" + value + ": no finished runs with that value; the sweep holds " + key +
                       " = " + join(index.values_of(key)));
    }
    out.runs = std::move(kept);
  }
  return out;
}

Where at_baseline(const SweepIndex& index, const Where& where, std::string_view except) {
  if (!index.grid || !index.grid->one_at_a_time()) return where;
  Where out = where;
  for (std::size_t i = 0; i < index.axes.size(); ++i) {
    const std::string& key = index.axes[i].key;
    if (key == except) continue;
    if (std::none_of(where.begin(), where.end(), [&](const auto& kv) { return kv.first == key; })) {
      out.emplace_back(key, index.grid->baseline[i]);
    }
  }
  return out;
}

void require_one_cell(const SweepIndex& index, const std::string& command, std::string_view except) {
  std::vector<std::string> open;
  for (const auto& a : index.axes) {
    if (a.key == except) continue;
    const auto values = index.values_of(a.key);
    if (values.size() > 1) open.push_back(a.key + " (" + join(values) + ")");
  }
  if (!open.empty()) {
    throw InputError(command + ": the sweep in " + index.dir + " has more than one value of " + join(open, "; ") +
                     "; pick one with --where KEY=VALUE");
  }
}

std::string where_label(const Where& where) {
  // KEY=VALUE joined by ",", cut with a hash when too long for a file name.
  std::string out;
  for (const auto& [k, v] : where) out += (out.empty() ? "" : ",") + file_name_part(k) + "=" + file_name_part(v);
  constexpr std::size_t kMax = 200;
  if (out.size() > kMax) {
    char hash[24];
    std::snprintf(hash, sizeof hash, "~%016llx", static_cast<unsigned long long>(fnv1a64(out)));
    out = out.substr(0, kMax - 17) + hash;
  }
  return out;
}

ErrorSamples pooled_samples(const std::vector<const SweepJob*>& runs) {
  ErrorSamples pooled;
  for (const SweepJob* r : runs) pooled.append(read_run_samples(*r));
  return pooled;
}

ErrorSamples pooled_samples(const SweepIndex& index, std::string_view variant, std::string_view network) {
  return pooled_samples(index.runs_of(variant, network));
}

}  // namespace wmsim
