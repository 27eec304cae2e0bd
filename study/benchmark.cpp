#include "study/benchmark.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "eval/consistency.hpp"
#include "eval/samples.hpp"
#include "eval/sketch.hpp"
#include "model/run_layout.hpp"
#include "scenarios/shipped.hpp"
#include "study/consistency_over_runs.hpp"
#include "study/inference.hpp"
#include "study/sweep.hpp"
#include "study/text.hpp"

namespace wmsim {
namespace fs = std::filesystem;

// ----- the suite ---------------------------------------------------------------------------

BenchmarkSuite parse_benchmark_suite(std::string_view text, const std::string& source) {
  const auto at = [&](const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return m.is_null() ? source + ": "
                       : source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
  };
  BenchmarkSuite s;
  s.source = source;
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    if (!root.IsMap())
      throw InputError(source + ": a suite is a mapping (name, version, worlds, networks, seeds, ...)");
    static const std::set<std::string> kKeys = {"name",     "version", "worlds", "networks",     "seeds",
                                                "duration", "margin",  "alpha",  "min_coverage", "max_cpu_s"};
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (!kKeys.count(key)) {
        throw InputError(at(kv.first) + "unknown key '" + key +
                         "'; allowed: name, version, worlds, networks, seeds, duration, margin, alpha, min_coverage, "
                         "max_cpu_s");
      }
    }
    const auto need = [&](const char* key) {
      const YAML::Node n = root[key];
      if (!n) throw InputError(source + ": the suite needs '" + key + "'");
      return n;
    };
    // A single value (not a list or mapping), as text.
    const auto text_of = [&](const YAML::Node& n, const std::string& key) {
      if (!n.IsScalar()) throw InputError(at(n) + key + ": must be a single value, not a list or mapping");
      return n.as<std::string>();
    };
    const auto number = [&](const char* key, double lo, double hi, bool lo_open) {
      const YAML::Node n = need(key);
      text_of(n, key);
      double v = 0;
      try {
        v = n.as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(at(n) + key + ": '" + n.as<std::string>() + "' is not a number");
      }
      if (!std::isfinite(v) || v > hi || (lo_open ? v <= lo : v < lo)) {
        throw InputError(at(n) + key + ": " + n.as<std::string>() + " is out of range; allowed: " +
                         (lo_open ? "more than " : "at least ") + fmt(lo, "%g") + " and at most " + fmt(hi, "%g"));
      }
      return v;
    };
    s.name = text_of(need("name"), "name");
    if (s.name.empty()) throw InputError(at(root["name"]) + "name: must not be empty");
    s.version = static_cast<long long>(number("version", 1, 1e9, false));
    if (static_cast<double>(s.version) != root["version"].as<double>())
      throw InputError(at(root["version"]) + "version: must be a whole number");
    const YAML::Node worlds = need("worlds");
    if (!worlds.IsSequence() || worlds.size() == 0) throw InputError(at(worlds) + "worlds: must be a non-empty list");
    std::set<std::string> seen;
    for (const auto& w : worlds) {
      if (!w.IsMap() || !w["name"]) throw InputError(at(w) + "a world needs 'name' (a shipped scenario) and 'why'");
      for (const auto& kv : w) {
        const std::string key = kv.first.as<std::string>();
        if (key != "name" && key != "why")
          throw InputError(at(kv.first) + "worlds: unknown key '" + key + "'; allowed: name, why");
      }
      BenchmarkWorld bw{text_of(w["name"], "worlds: name"), w["why"] ? text_of(w["why"], "worlds: why") : ""};
      if (!shipped_text(shipped_scenarios(), bw.name)) {
        std::string names;
        for (const ShippedFile& f : shipped_scenarios()) names += (names.empty() ? "" : ", ") + std::string(f.name);
        throw InputError(at(w["name"]) + "worlds: '" + bw.name + "' is not a shipped scenario; allowed: " + names);
      }
      if (bw.why.empty()) throw InputError(at(w) + "world " + bw.name + ": say 'why' it is in the suite");
      if (!seen.insert(bw.name).second) throw InputError(at(w["name"]) + "worlds: '" + bw.name + "' is listed twice");
      s.worlds.push_back(std::move(bw));
    }
    const YAML::Node nets = need("networks");
    if (!nets.IsSequence() || nets.size() == 0) throw InputError(at(nets) + "networks: must be a non-empty list");
    for (const auto& n : nets) {
      const std::string v = text_of(n, "networks");
      if (v != "good" && v != "medium" && v != "bad")
        throw InputError(at(n) + "networks: '" + v + "' is not allowed; allowed: good, medium, bad");
      if (std::find(s.networks.begin(), s.networks.end(), v) != s.networks.end())
        throw InputError(at(n) + "networks: '" + v + "' is listed twice");
      s.networks.push_back(v);
    }
    const YAML::Node seeds = need("seeds");
    if (!seeds.IsSequence() || seeds.size() != 2)
      throw InputError(at(seeds) + "seeds: expected [FIRST, LAST], the evaluation seeds FIRST..LAST");
    text_of(seeds[0], "seeds");
    text_of(seeds[1], "seeds");
    try {
      s.first_seed = seeds[0].as<std::uint64_t>();
      s.last_seed = seeds[1].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      throw InputError(at(seeds) + "seeds: FIRST and LAST must be whole numbers of 1 or more");
    }
    if (s.first_seed < 1 || s.last_seed < s.first_seed || s.last_seed - s.first_seed >= 100000)
      throw InputError(at(seeds) + "seeds: need 1 <= FIRST <= LAST and at most 100000 seeds");
    if (s.last_seed - s.first_seed + 1 < 6) {
      throw InputError(
          at(seeds) + "seeds: at least 6 are needed (with fewer the sign-test interval of a median cannot reach 95 %)");
    }
    if (s.first_seed <= kTuningSeeds.last && s.last_seed >= kTuningSeeds.first) {
      throw InputError(at(seeds) + "seeds: " + std::to_string(s.first_seed) + ".." + std::to_string(s.last_seed) +
                       " meet the tuning split " + std::to_string(kTuningSeeds.first) + ".." +
                       std::to_string(kTuningSeeds.last) + " (docs/tuning.md); evaluation seeds must not");
    }
    s.duration = number("duration", 0, 1e6, true);
    s.margin = number("margin", 0, 1, false);
    s.alpha = number("alpha", 0, 0.5, true);
    s.min_coverage = number("min_coverage", 0, 1, false);
    s.max_cpu_s = number("max_cpu_s", 0, 1e7, true);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " +
                     e.msg);
  }
  return s;
}

BenchmarkSuite shipped_benchmark_suite(std::string_view name) {
  const auto text = shipped_text(shipped_suites(), name);
  if (!text) throw InputError("no shipped benchmark suite is named '" + std::string(name) + "'");
  return parse_benchmark_suite(*text, "scenarios/suites/" + std::string(name) + ".yaml");
}

std::string benchmark_suite_listing(const BenchmarkSuite& s) {
  std::ostringstream o;
  o << s.name << " " << s.version << " (" << s.source << (s.sha256.empty() ? "" : ", sha256 " + s.sha256) << ")\n";
  o << "worlds:\n";
  for (const BenchmarkWorld& w : s.worlds) o << "  " << w.name << ": " << w.why << "\n";
  o << "networks: ";
  for (std::size_t i = 0; i < s.networks.size(); ++i) o << (i ? ", " : "") << s.networks[i];
  o << "\nevaluation seeds: " << s.first_seed << ".." << s.last_seed << " (" << (s.last_seed - s.first_seed + 1)
    << "; the tuning split is " << kTuningSeeds.first << ".." << kTuningSeeds.last << ")\n";
  o << "duration: " << fmt(s.duration, "%g") << " s per run\n";
  o << "verdict rule: paired per-seed medians against the reference, signed-rank tests against a margin of "
    << fmt(100 * s.margin, "%g") << " % of the reference's median, Holm's correction over each entry's cells at alpha "
    << fmt(s.alpha, "%g") << "\n";
  o << "marks: coverage below " << fmt(100 * s.min_coverage, "%g") << " % of a cell's report times; a run past "
    << fmt(s.max_cpu_s, "%g") << " CPU s is stopped and its entry failed\n";
  o << "runs per entry: " << s.worlds.size() * s.networks.size() * (s.last_seed - s.first_seed + 1) << "\n";
  return o.str();
}

// ----- the scorecard -----------------------------------------------------------------------

namespace {

struct Target {
  TargetKind kind;
  Quantity quantity;
  const char* label;
};
constexpr Target kTargets[] = {
    {TargetKind::self, Quantity::pose, "self pose"},
    {TargetKind::self, Quantity::twist, "self twist"},
    {TargetKind::teammate, Quantity::pose, "teammate pose"},
    {TargetKind::ball, Quantity::position, "ball position"},
    {TargetKind::ball, Quantity::velocity, "ball velocity"},
    {TargetKind::opponents, Quantity::gospa, "opponents gospa"},
};
constexpr std::size_t kNumTargets = std::size(kTargets);

// One run's numbers per target (NaN: not scored).
struct RunStats {
  std::uint64_t seed = 0;
  std::array<double, kNumTargets> median{}, mean{}, p95{}, coverage{};
};

RunStats read_run(const SweepJob& job) {
  RunStats r;
  r.seed = job.seed;
  const double nan = std::nan("");
  r.median.fill(nan);
  r.mean.fill(nan);
  r.p95.fill(nan);
  r.coverage.fill(nan);
  const fs::path dir = job.run_dir();
  const std::vector<SummaryRow> rows = read_summary_csv((dir / run_layout::kSummary).string());
  ErrorSketches sketches;
  const bool has_sketch = fs::exists(dir / run_layout::kErrorsSketch);
  if (has_sketch) sketches = read_error_sketches((dir / run_layout::kErrorsSketch).string());
  for (std::size_t t = 0; t < kNumTargets; ++t) {
    for (const SummaryRow& row : rows) {
      if (row.kind != kTargets[t].kind || row.quantity != kTargets[t].quantity) continue;
      r.coverage[t] = row.coverage();  // 0 for a target with report slots and no estimate in any
      if (row.summary.n == 0) continue;
      r.median[t] = row.summary.median;
      r.mean[t] = row.summary.mean;
      if (has_sketch)
        r.p95[t] = sketches.series[statistic_index(kTargets[t].kind, kTargets[t].quantity)].quantile(0.95);
    }
  }
  return r;
}

// The finite values of a per-run array, in seed order.
std::vector<double> finite(const std::vector<RunStats>& runs, std::array<double, kNumTargets> RunStats::*field,
                           std::size_t t) {
  std::vector<double> v;
  for (const RunStats& r : runs)
    if (std::isfinite((r.*field)[t])) v.push_back((r.*field)[t]);
  return v;
}

struct CellResult {
  std::string world, network;
  std::size_t target = 0;
  std::size_t seeds = 0;
  Interval median, mean, p95;
  double coverage = std::nan("");
  bool low_coverage = false;
  // Against the reference (for the reference itself: nothing).
  bool paired = false;
  double reference_median = std::nan("");
  PairedEffect effect;
  MarginTests tests;
  double margin = 0;
  double p_direction = 1, p_equivalence = 1;  ///< Holm-adjusted
  Decision decision = Decision::inconclusive;
};

struct ConsistencyResult {
  std::string world, network;
  std::size_t target = 0;  ///< kNeesTargets index
  AneesOverRuns a;
};

struct EntryResult {
  std::string variant;
  std::string made_by;
  std::string failure;  ///< empty: scored
  std::vector<CellResult> cells;
  std::vector<ConsistencyResult> consistency;
  // The score: exp of the Hodges-Lehmann estimate (with its interval) over seeds of the per-seed
  // mean over the cells of log(entry's median / reference's median).
  bool has_score = false;
  Interval score;
  std::size_t score_cells = 0;
  std::size_t no_estimate = 0;  ///< cells with report slots and never an estimate
};

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
std::string json_string(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}
std::string interval_json(const Interval& i) {
  return "{\"estimate\": " + num(i.estimate) + ", \"lo\": " + num(i.valid ? i.lo : std::nan("")) +
         ", \"hi\": " + num(i.valid ? i.hi : std::nan("")) + "}";
}
std::string interval_md(const Interval& i, const char* f = "%.4f") {
  if (!std::isfinite(i.estimate)) return "-";
  return fmt(i.estimate, f) + (i.valid ? " [" + fmt(i.lo, f) + ", " + fmt(i.hi, f) + "]" : "");
}
std::string percent(double x) { return std::isfinite(x) ? fmt(100 * x, "%+.1f") + " %" : "-"; }

}  // namespace

namespace {
// The runs of each of the suite's worlds (the scenario axis' slices), in the suite's order.
std::vector<SweepIndex> runs_by_world(const SweepIndex& all, const BenchmarkSuite& suite) {
  std::vector<SweepIndex> out;
  for (const BenchmarkWorld& w : suite.worlds) out.push_back(select_runs(all, {{std::string(kScenarioAxis), w.name}}));
  return out;
}
}  // namespace

Scorecard make_scorecard(const std::string& dir, const BenchmarkSuite& suite, const ScorecardRequest& request) {
  const SweepIndex all = scan_sweep(dir, false);
  if (!all.grid || all.axes.empty() || all.axes[0].key != kScenarioAxis)
    throw InputError(dir + ": not a benchmark's folder (its sweep.yaml has no scenario axis)");
  std::vector<std::string> variants = request.entries;
  variants.push_back(request.reference);
  const std::size_t expected = suite.last_seed - suite.first_seed + 1;
  const double confidence = 1.0 - suite.alpha;

  std::vector<EntryResult> entries;
  // Per world, network, variant: the runs' numbers.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<RunStats>> stats;
  std::map<std::string, std::size_t> unfinished;
  for (const std::string& f : all.unfinished) {
    const auto slash = f.find('/');
    const std::string name = f.substr(slash == std::string::npos ? 0 : slash + 1);
    for (const std::string& v : variants)
      if (name.rfind(v + "-", 0) == 0) ++unfinished[v];
  }
  const std::vector<SweepIndex> by_world = runs_by_world(all, suite);
  for (std::size_t wi = 0; wi < suite.worlds.size(); ++wi) {
    const BenchmarkWorld& w = suite.worlds[wi];
    const SweepIndex& world = by_world[wi];
    for (const std::string& net : suite.networks)
      for (const std::string& v : variants) {
        auto& runs = stats[{w.name, net, v}];
        for (const SweepJob* j : world.runs_of(v, net)) runs.push_back(read_run(*j));
      }
  }

  for (std::size_t e = 0; e <= request.entries.size(); ++e) {
    const bool is_reference = e == request.entries.size();
    EntryResult er;
    er.variant = variants[e];
    if (auto it = all.made_by.find(er.variant); it != all.made_by.end()) er.made_by = it->second;
    if (auto it = request.failures.find(er.variant); it != request.failures.end()) {
      er.failure = it->second;
    } else if (unfinished[er.variant]) {
      er.failure = std::to_string(unfinished[er.variant]) + " of " +
                   std::to_string(expected * suite.worlds.size() * suite.networks.size()) + " runs not finished";
    }
    std::vector<double> family;  // adjusted together: a direction and an equivalence p per paired cell
    std::map<std::uint64_t, std::pair<double, std::size_t>> log_ratio_by_seed;
    // A cell whose paired differences are those of an earlier cell of its world and target (own
    // localization does not depend on the network) is counted once in the family.
    std::vector<std::vector<double>> differences;
    std::vector<std::size_t> same_as, paired_cells;  // per paired cell: the earlier cell it repeats, or itself
    for (std::size_t wi = 0; wi < suite.worlds.size(); ++wi) {
      const BenchmarkWorld& w = suite.worlds[wi];
      const SweepIndex& world = by_world[wi];
      for (const std::string& net : suite.networks) {
        const auto& mine = stats[{w.name, net, er.variant}];
        const auto& ref = stats[{w.name, net, request.reference}];
        for (std::size_t t = 0; t < kNumTargets; ++t) {
          CellResult c;
          c.world = w.name;
          c.network = net;
          c.target = t;
          const std::vector<double> med = finite(mine, &RunStats::median, t);
          const std::vector<double> cov = finite(mine, &RunStats::coverage, t);
          if (med.empty() && cov.empty()) continue;  // a target the world has not (opponents, say)
          if (!cov.empty()) {
            double sum = 0;
            for (double x : cov) sum += x;
            c.coverage = sum / static_cast<double>(cov.size());
            c.low_coverage = c.coverage < suite.min_coverage;
          }
          if (med.empty()) {
            // Report slots and never an estimate: a cell of no error, marked, out of the score.
            c.median.estimate = c.mean.estimate = c.p95.estimate = std::nan("");
            c.low_coverage = true;
            ++er.no_estimate;
            er.cells.push_back(std::move(c));
            continue;
          }
          c.seeds = med.size();
          c.median = sign_test_median_interval(med, confidence);
          c.median.estimate = median(med);
          const std::vector<double> means = finite(mine, &RunStats::mean, t);
          c.mean = mean_interval(means, confidence);
          if (!c.mean.valid) c.mean.estimate = means.size() == 1 ? means[0] : std::nan("");
          const std::vector<double> p95 = finite(mine, &RunStats::p95, t);
          if (!p95.empty()) {
            c.p95 = sign_test_median_interval(p95, confidence);
            c.p95.estimate = median(p95);
          } else {
            c.p95.estimate = std::nan("");
          }
          if (!is_reference) {
            // Pair by seed.
            std::map<std::uint64_t, double> by_seed;
            for (const RunStats& r : ref)
              if (std::isfinite(r.median[t])) by_seed[r.seed] = r.median[t];
            std::vector<double> d, a;
            for (const RunStats& r : mine) {
              auto it = by_seed.find(r.seed);
              if (it == by_seed.end() || !std::isfinite(r.median[t])) continue;
              d.push_back(r.median[t] - it->second);
              a.push_back(it->second);
              if (r.median[t] > 0 && it->second > 0) {
                auto& [sum, n] = log_ratio_by_seed[r.seed];
                sum += std::log(r.median[t] / it->second);
                ++n;
              }
            }
            if (d.size() >= 2) {
              c.paired = true;
              c.reference_median = median(a);
              c.margin = suite.margin * c.reference_median;
              c.effect = paired_effect(d, confidence);
              c.tests = margin_tests(d, c.margin);
              std::size_t first = differences.size();
              for (std::size_t k = 0; k < differences.size(); ++k) {
                const CellResult& o = er.cells[paired_cells[k]];
                if (same_as[k] == k && o.world == c.world && o.target == c.target && o.margin == c.margin &&
                    differences[k] == d)
                  first = k;
              }
              if (first == differences.size()) {
                family.push_back(c.tests.direction());
                family.push_back(c.tests.equivalence());
              }
              same_as.push_back(first);
              differences.push_back(std::move(d));
              paired_cells.push_back(er.cells.size());
            }
          }
          er.cells.push_back(std::move(c));
        }
        for (auto& [k, a] : anees_of_runs(world.runs_of(er.variant, net), confidence))
          er.consistency.push_back({w.name, net, k, std::move(a)});
      }
    }
    const std::vector<double> adjusted = holm_adjust(family);
    std::size_t h = 0;
    for (std::size_t k = 0; k < paired_cells.size(); ++k) {
      CellResult& c = er.cells[paired_cells[k]];
      if (same_as[k] != k) {
        const CellResult& f = er.cells[paired_cells[same_as[k]]];
        c.p_direction = f.p_direction;
        c.p_equivalence = f.p_equivalence;
        c.decision = f.decision;
        continue;
      }
      c.p_direction = adjusted[h++];
      c.p_equivalence = adjusted[h++];
      // The direction observed takes the two-sided p, halved (decide() tests each side at alpha / 2).
      const bool down = c.tests.lower <= c.tests.higher;
      c.decision =
          decide(down ? 0.5 * c.p_direction : 1.0, down ? 1.0 : 0.5 * c.p_direction, c.p_equivalence, suite.alpha);
    }
    if (!is_reference) {
      std::vector<double> per_seed;
      std::size_t cells = 0;
      for (const auto& [seed, sn] : log_ratio_by_seed) {
        per_seed.push_back(sn.first / static_cast<double>(sn.second));
        cells = std::max(cells, sn.second);
      }
      if (per_seed.size() >= 2 && er.failure.empty()) {
        const PairedEffect pe = paired_effect(per_seed, confidence);
        er.has_score = true;
        er.score = {std::exp(pe.hodges_lehmann), std::exp(pe.hl_interval.lo), std::exp(pe.hl_interval.hi),
                    pe.hl_interval.confidence, pe.hl_interval.valid};
        er.score_cells = cells;
      }
    }
    entries.push_back(std::move(er));
  }

  // ----- markdown --------------------------------------------------------------------------
  std::ostringstream md;
  md << "# Scorecard: " << suite.name << " " << suite.version << "\n\n";
  md << "Made by `wmsim benchmark` (docs/benchmark.md) from the runs in this folder. Suite " << suite.name
     << " version " << suite.version << (suite.sha256.empty() ? "" : " (sha256 " + suite.sha256 + ")") << ": "
     << suite.worlds.size() << " worlds x " << suite.networks.size() << " networks x evaluation seeds "
     << suite.first_seed << ".." << suite.last_seed << " (disjoint from the tuning split " << kTuningSeeds.first << ".."
     << kTuningSeeds.last << "), " << fmt(suite.duration, "%g") << " s per run.\n\n";
  md << "**The rule.** Runs are the independent units. A cell (world, network, target) pairs the entry's per-run "
        "medians with the reference's ("
     << request.reference << ") by seed; the Wilcoxon signed-rank test judges the differences against a margin of "
     << fmt(100 * suite.margin, "%g")
     << " % of the reference's median: \"lower\" or \"higher\" where the direction is decided, \"equivalent\" where "
        "two one-sided tests put it inside the margin, else \"inconclusive\"; Holm's correction runs over all of an "
        "entry's cells at alpha "
     << fmt(suite.alpha, "%g")
     << ". Medians and 95th percentiles carry sign-test intervals over the seeds, means Student t intervals; the "
        "effect is the Hodges-Lehmann estimate of the paired difference with its signed-rank interval, relative to "
        "the reference's median.\n\n";
  md << "**The score** of an entry is one number for the whole suite, never without the cells below: per seed, the "
        "mean over the cells of log(entry's median / reference's median); the score is exp of the Hodges-Lehmann "
        "estimate of those per-seed values, with its signed-rank interval. Below 1: lower errors than the reference "
        "on the geometric average of the cells.\n\n";
  md << "What each entry cost (CPU time and peak memory per run) is measured, so it stands apart in "
        "[cost.md](cost.md); this page depends on nothing but the runs.\n\n";
  bool any_paired = false;
  for (const EntryResult& er : entries)
    for (const CellResult& c : er.cells) any_paired = any_paired || (c.paired && c.reference_median > 0);
  if (any_paired)
    md << "![Each cell's median over the reference's, per world and entry](figures/benchmark-ratios.png)\n\n";
  md << "| entry | score [" << fmt(100 * confidence, "%g")
     << " % interval] | cells | lower | equivalent | higher | "
        "inconclusive | marks | made by |\n|---|--:|--:|--:|--:|--:|--:|---|---|\n";
  for (const EntryResult& er : entries) {
    std::size_t count[4] = {0, 0, 0, 0}, low = 0;
    for (const CellResult& c : er.cells) {
      if (c.paired) ++count[static_cast<int>(c.decision)];
      low += c.low_coverage ? 1 : 0;
    }
    std::string marks = er.failure.empty() ? "" : "FAILED: " + er.failure;
    if (low) marks += std::string(marks.empty() ? "" : "; ") + std::to_string(low) + " cells with low coverage";
    if (er.no_estimate)
      marks += std::string(marks.empty() ? "" : "; ") + std::to_string(er.no_estimate) +
               " cells never estimated (left out of the score)";
    const bool ref = er.variant == request.reference && &er == &entries.back();
    md << "| " << er.variant << (ref ? " (reference)" : "") << " | "
       << (ref            ? "1"
           : er.has_score ? interval_md(er.score, "%.3f")
                          : "-")
       << " | " << (ref ? "" : std::to_string(er.score_cells)) << " | " << (ref ? "" : std::to_string(count[0]))
       << " | " << (ref ? "" : std::to_string(count[2])) << " | " << (ref ? "" : std::to_string(count[1])) << " | "
       << (ref ? "" : std::to_string(count[3])) << " | " << marks << " | " << er.made_by << " |\n";
  }
  md << "\n";
  for (const EntryResult& er : entries) {
    const bool ref = &er == &entries.back();
    md << "## " << er.variant << (ref ? " (the reference)" : "") << "\n\n";
    if (!er.failure.empty()) md << "**Failed**: " << er.failure << "\n\n";
    for (const BenchmarkWorld& w : suite.worlds) {
      md << "### " << w.name << "\n\n"
         << "| network | target (unit) | seeds | median [interval] | mean | 95th percentile | coverage |"
         << (ref ? "" : " effect vs " + request.reference + " [interval] | verdict (Holm p) |") << "\n"
         << "|---|---|--:|--:|--:|--:|--:|" << (ref ? "" : "--:|---|") << "\n";
      for (const CellResult& c : er.cells) {
        if (c.world != w.name) continue;
        md << "| " << c.network << " | " << kTargets[c.target].label << " ("
           << quantity_unit(kTargets[c.target].quantity) << ") | " << c.seeds << " | " << interval_md(c.median) << " | "
           << interval_md(c.mean) << " | " << interval_md(c.p95) << " | "
           << (std::isfinite(c.coverage) ? fmt(100 * c.coverage, "%.1f") + " %" : "-")
           << (c.low_coverage ? " (low)" : "") << " |";
        if (!ref) {
          if (c.paired) {
            const double a = c.reference_median;
            md << " " << percent(c.effect.hodges_lehmann / a) << " [" << percent(c.effect.hl_interval.lo / a) << ", "
               << percent(c.effect.hl_interval.hi / a) << "] | " << enum_name(c.decision) << " ("
               << fmt(c.decision == Decision::equivalent ? c.p_equivalence : c.p_direction, "%.2g") << ") |";
          } else {
            md << " - | " << (c.seeds == 0 ? "never estimated" : "not paired") << " |";
          }
        }
        md << "\n";
      }
      md << "\n";
    }
    if (!er.consistency.empty()) {
      md << "Consistency over runs: the share of report times (each second, each track) whose ANEES over the seeds "
            "lies in its "
         << fmt(100 * confidence, "%g") << " % band, and the time average of ANEES (ideal: the state's dimension).\n\n"
         << "| world | network | target | runs | inside the band | mean ANEES | degenerate |\n"
         << "|---|---|---|--:|--:|--:|--:|\n";
      for (const ConsistencyResult& c : er.consistency) {
        md << "| " << c.world << " | " << c.network << " | " << enum_name(kNeesTargets[c.target]) << " | " << c.a.runs
           << " | " << fmt(100 * c.a.share_inside, "%.1f") << " % | " << fmt(c.a.mean, "%.3g") << " | "
           << c.a.degenerate << " |\n";
      }
      md << "\n";
    }
  }

  // ----- JSON ------------------------------------------------------------------------------
  std::ostringstream js;
  js << "{\n  \"schema\": " << json_string(kScorecardSchema) << ",\n";
  js << "  \"suite\": {\"name\": " << json_string(suite.name) << ", \"version\": " << suite.version
     << ", \"sha256\": " << json_string(suite.sha256) << ", \"worlds\": [";
  for (std::size_t i = 0; i < suite.worlds.size(); ++i) js << (i ? ", " : "") << json_string(suite.worlds[i].name);
  js << "], \"networks\": [";
  for (std::size_t i = 0; i < suite.networks.size(); ++i) js << (i ? ", " : "") << json_string(suite.networks[i]);
  js << "], \"seeds\": [" << suite.first_seed << ", " << suite.last_seed << "], \"duration\": " << num(suite.duration)
     << ", \"margin\": " << num(suite.margin) << ", \"alpha\": " << num(suite.alpha)
     << ", \"min_coverage\": " << num(suite.min_coverage) << ", \"max_cpu_s\": " << num(suite.max_cpu_s) << "},\n";
  js << "  \"reference\": " << json_string(request.reference) << ",\n  \"entries\": [\n";
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const EntryResult& er = entries[e];
    js << "    {\"variant\": " << json_string(er.variant) << ", \"made_by\": " << json_string(er.made_by)
       << ", \"failed\": " << (er.failure.empty() ? "null" : json_string(er.failure))
       << ", \"score\": " << (er.has_score ? interval_json(er.score) : "null") << ",\n      \"cells\": [\n";
    for (std::size_t i = 0; i < er.cells.size(); ++i) {
      const CellResult& c = er.cells[i];
      js << "        {\"world\": " << json_string(c.world) << ", \"network\": " << json_string(c.network)
         << ", \"target\": " << json_string(kTargets[c.target].label) << ", \"seeds\": " << c.seeds
         << ", \"median\": " << interval_json(c.median) << ", \"mean\": " << interval_json(c.mean)
         << ", \"p95\": " << interval_json(c.p95) << ", \"coverage\": " << num(c.coverage)
         << ", \"low_coverage\": " << (c.low_coverage ? "true" : "false");
      if (c.paired) {
        js << ", \"versus_reference\": {\"reference_median\": " << num(c.reference_median)
           << ", \"effect\": {\"estimate\": " << num(c.effect.hodges_lehmann)
           << ", \"lo\": " << num(c.effect.hl_interval.valid ? c.effect.hl_interval.lo : std::nan(""))
           << ", \"hi\": " << num(c.effect.hl_interval.valid ? c.effect.hl_interval.hi : std::nan(""))
           << "}, \"margin\": " << num(c.margin) << ", \"p_direction_holm\": " << num(c.p_direction)
           << ", \"p_equivalence_holm\": " << num(c.p_equivalence)
           << ", \"verdict\": " << json_string(enum_name(c.decision)) << "}";
      }
      js << "}" << (i + 1 < er.cells.size() ? "," : "") << "\n";
    }
    js << "      ],\n      \"consistency\": [\n";
    for (std::size_t i = 0; i < er.consistency.size(); ++i) {
      const ConsistencyResult& c = er.consistency[i];
      js << "        {\"world\": " << json_string(c.world) << ", \"network\": " << json_string(c.network)
         << ", \"target\": " << json_string(enum_name(kNeesTargets[c.target])) << ", \"runs\": " << c.a.runs
         << ", \"share_inside\": " << num(c.a.share_inside) << ", \"mean_anees\": " << num(c.a.mean)
         << ", \"degenerate\": " << c.a.degenerate << "}" << (i + 1 < er.consistency.size() ? "," : "") << "\n";
    }
    js << "      ]}" << (e + 1 < entries.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
  Scorecard card{md.str(), js.str(), {}, {}};
  card.ratios.title = suite.name + " " + std::to_string(suite.version) + ": each cell's median over " +
                      request.reference + "'s (one point per network and target)";
  for (const BenchmarkWorld& w : suite.worlds) card.ratios.worlds.push_back(w.name);
  for (const Target& t : kTargets) card.ratios.targets.push_back(t.label);
  for (std::size_t e = 0; e + 1 < entries.size(); ++e) {
    card.ratios.entries.push_back(entries[e].variant);
    if (entries[e].has_score) card.scores.emplace_back(entries[e].variant, entries[e].score);
    for (const CellResult& c : entries[e].cells) {
      if (!c.paired || !(c.reference_median > 0)) continue;
      const std::size_t w = static_cast<std::size_t>(
          std::find(card.ratios.worlds.begin(), card.ratios.worlds.end(), c.world) - card.ratios.worlds.begin());
      card.ratios.points.push_back({w, e, c.target, c.median.estimate / c.reference_median});
    }
  }
  return card;
}

Scorecard write_scorecard(const std::string& dir, const BenchmarkSuite& suite, const ScorecardRequest& request) {
  const Scorecard s = make_scorecard(dir, suite, request);
  const fs::path figures = fs::path(dir) / "figures";
  if (!s.ratios.points.empty()) {
    fs::create_directories(figures);
    write_benchmark_ratio_figure(s.ratios, (figures / "benchmark-ratios.png").string());
  }
  write_file_atomically((fs::path(dir) / "scorecard.json").string(), s.json);
  write_file_atomically((fs::path(dir) / "scorecard.md").string(), s.markdown);
  return s;
}

std::string write_cost(const std::string& dir, const BenchmarkSuite& suite, const ScorecardRequest& request,
                       const Scorecard& card) {
  BenchmarkCostFigure fig;
  fig.title =
      suite.name + " " + std::to_string(suite.version) + ": error against cost (reference " + request.reference + ")";
  const SweepIndex all = scan_sweep(dir, false);
  std::vector<std::string> variants = request.entries;
  variants.push_back(request.reference);
  std::ostringstream md, js;
  md << "# Cost: " << suite.name << " " << suite.version << "\n\n"
     << "Measured by the sweep that ran each run (the worker's CPU time, user + system, and its peak resident "
        "memory; DIR/.costs/): it differs from machine to machine and from run to run, so it stands apart from "
        "scorecard.md, which does not. CPU seconds per simulated second: below 1 is faster than real time.\n\n"
     << "| entry | world | runs | CPU s per simulated s, median | largest | peak memory, MB, largest | runs "
        "without a cost |\n|---|---|--:|--:|--:|--:|--:|\n";
  js << "{\n  \"schema\": \"wmsim-cost 1\",\n  \"suite\": " << json_string(suite.name)
     << ", \"version\": " << suite.version << ",\n  \"rows\": [\n";
  bool first = true;
  const std::vector<SweepIndex> by_world = runs_by_world(all, suite);
  for (const std::string& v : variants) {
    std::vector<double> all_runs;
    for (std::size_t wi = 0; wi < suite.worlds.size(); ++wi) {
      const BenchmarkWorld& w = suite.worlds[wi];
      const SweepIndex& world = by_world[wi];
      std::vector<double> per_s;
      double rss = 0;
      std::size_t missing = 0;
      for (const std::string& net : suite.networks) {
        for (const SweepJob* j : world.runs_of(v, net)) {
          const auto c = read_run_cost(*j);
          if (!c) {
            ++missing;
            continue;
          }
          per_s.push_back(c->cpu_s / suite.duration);
          all_runs.push_back(per_s.back());
          rss = std::max(rss, c->peak_rss_bytes);
        }
      }
      if (per_s.empty() && missing == 0) continue;
      const double med = per_s.empty() ? std::nan("") : median(per_s);
      const double top = per_s.empty() ? std::nan("") : *std::max_element(per_s.begin(), per_s.end());
      md << "| " << v << (v == request.reference ? " (reference)" : "") << " | " << w.name << " | " << per_s.size()
         << " | " << (per_s.empty() ? "-" : fmt(med, "%.4f")) << " | " << (per_s.empty() ? "-" : fmt(top, "%.4f"))
         << " | " << (per_s.empty() ? "-" : fmt(rss / 1e6, "%.1f")) << " | " << missing << " |\n";
      js << (first ? "" : ",\n") << "    {\"variant\": " << json_string(v) << ", \"world\": " << json_string(w.name)
         << ", \"runs\": " << per_s.size() << ", \"cpu_s_per_s_median\": " << num(med)
         << ", \"cpu_s_per_s_max\": " << num(top)
         << ", \"peak_rss_bytes_max\": " << num(per_s.empty() ? std::nan("") : rss)
         << ", \"runs_without_cost\": " << missing << "}";
      first = false;
    }
    if (v == request.reference && !all_runs.empty()) {
      fig.entries.push_back(v + " (reference)");
      fig.cost.push_back(median(all_runs));
      fig.score.push_back(1.0);
      fig.lo.push_back(1.0);
      fig.hi.push_back(1.0);
    }
    for (const auto& [name, score] : card.scores) {
      if (name != v || all_runs.empty()) continue;
      fig.entries.push_back(v);
      fig.cost.push_back(median(all_runs));
      fig.score.push_back(score.estimate);
      fig.lo.push_back(score.valid ? score.lo : score.estimate);
      fig.hi.push_back(score.valid ? score.hi : score.estimate);
    }
  }
  js << "\n  ]\n}\n";
  if (!fig.entries.empty()) {
    fs::create_directories(fs::path(dir) / "figures");
    write_benchmark_cost_figure(fig, (fs::path(dir) / "figures" / "benchmark-cost.png").string());
    md << "\n![Each entry's score against its median cost](figures/benchmark-cost.png)\n";
  }
  const std::string path = (fs::path(dir) / "cost.md").string();
  write_file_atomically((fs::path(dir) / "cost.json").string(), js.str());
  write_file_atomically(path, md.str());
  return path;
}

}  // namespace wmsim
