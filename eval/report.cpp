#include "eval/report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/errors.hpp"
#include "core/run_layout.hpp"
#include "core/files.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

constexpr Statistic kSelfPose{TargetKind::self, Quantity::pose};
constexpr Statistic kSelfTwist{TargetKind::self, Quantity::twist};
constexpr Statistic kMatePose{TargetKind::teammate, Quantity::pose};
constexpr Statistic kMateTwist{TargetKind::teammate, Quantity::twist};
constexpr Statistic kBallPos{TargetKind::ball, Quantity::position};
constexpr Statistic kBallVel{TargetKind::ball, Quantity::velocity};

using Key = std::pair<std::string, std::string>;  // (variant, network)
using SeedKey = std::tuple<std::string, std::string, std::uint64_t>;

// What the verdicts and tables need from a sweep: pooled summaries and per-run medians.
struct SweepStats {
  std::map<Key, std::array<Summary, kNumStatistics>> pooled;
  std::map<SeedKey, std::array<double, kNumStatistics>> run_medians;
};

SweepStats gather(const SweepIndex& index) {
  SweepStats st;
  for (const auto& r : index.runs) {
    const std::string path = (fs::path(r.run_dir) / run_layout::kSummary).string();
    auto& med = st.run_medians[{r.variant, r.network, r.seed}];
    med.fill(std::nan(""));
    for (const auto& row : read_summary_csv(path)) {
      if (row.variant != r.variant || row.network != r.network) {
        throw InputError(path + ": holds variant " + row.variant + " on network " + row.network +
                         ", but the folder is " + r.name());
      }
      med[statistic_index(row.kind, row.quantity)] = row.summary.n ? row.summary.median : std::nan("");
    }
  }
  for (const auto& v : index.variants()) {
    for (const auto& n : index.networks()) {
      if (!index.has(v, n)) continue;
      const PooledRuns pooled = pool_runs(index.runs_of(v, n));
      auto& out = st.pooled[{v, n}];
      for (std::size_t i = 0; i < kNumStatistics; ++i) out[i] = pooled.stats[i].summary;
    }
  }
  return st;
}

// Per-seed medians of one statistic of (variant, network), by seed.
std::map<std::uint64_t, double> medians_by_seed(const SweepStats& st, const std::string& v, const std::string& n,
                                                std::size_t stat) {
  std::map<std::uint64_t, double> out;
  for (const auto& [key, med] : st.run_medians) {
    if (std::get<0>(key) == v && std::get<1>(key) == n && std::isfinite(med[stat])) out[std::get<2>(key)] = med[stat];
  }
  return out;
}

CheckResult judge(const FindingCheck& c, const SweepStats& st, const ReportOptions& opt) {
  CheckResult r;
  r.check = c;
  const std::size_t stat = statistic_index(c.statistic.kind, c.statistic.quantity);
  const auto pa = st.pooled.find({c.a, c.network}), pb = st.pooled.find({c.b, c.network});
  if (pa == st.pooled.end() || pb == st.pooled.end()) return r;  // not run
  r.pooled_a = pa->second[stat];
  r.pooled_b = pb->second[stat];
  if (r.pooled_a.n == 0 || r.pooled_b.n == 0) return r;

  const auto ma = medians_by_seed(st, c.a, c.network, stat), mb = medians_by_seed(st, c.b, c.network, stat);
  std::vector<double> a_meds;
  if (c.expect == Expectation::gain_shrinks) {
    if (!st.pooled.count({c.a, c.reference_network}) || !st.pooled.count({c.b, c.reference_network})) return r;
    const auto ra = medians_by_seed(st, c.a, c.reference_network, stat);
    const auto rb = medians_by_seed(st, c.b, c.reference_network, stat);
    for (const auto& [seed, a] : ma) {
      if (!mb.count(seed) || !ra.count(seed) || !rb.count(seed)) continue;
      const double gain = a - mb.at(seed), gain_ref = ra.at(seed) - rb.at(seed);
      r.paired.push_back(gain - gain_ref);
    }
  } else {
    for (const auto& [seed, a] : ma) {
      if (!mb.count(seed)) continue;
      r.paired.push_back(mb.at(seed) - a);
      a_meds.push_back(a);
    }
  }
  r.verdict = Verdict::inconclusive;
  if (r.paired.empty()) return r;
  r.interval = sign_test_median_interval(r.paired, opt.confidence);
  if (!r.interval.valid) return r;
  const double lo = r.interval.lo, hi = r.interval.hi;
  switch (c.expect) {
    case Expectation::lower:
    case Expectation::gain_shrinks:
      if (hi < 0) r.verdict = Verdict::agrees;
      if (lo > 0) r.verdict = Verdict::differs;
      break;
    case Expectation::higher:
      if (lo > 0) r.verdict = Verdict::agrees;
      if (hi < 0) r.verdict = Verdict::differs;
      break;
    case Expectation::similar:
      r.tolerance = opt.similar_tolerance * median(a_meds);
      if (lo >= -r.tolerance && hi <= r.tolerance) r.verdict = Verdict::agrees;
      if (lo > r.tolerance || hi < -r.tolerance) r.verdict = Verdict::differs;
      break;
  }
  return r;
}

// The fewest seeds for which the widest sign-test interval [min, max] reaches the confidence.
int min_seeds(double confidence) {
  int n = 1;
  while (n < 64 && 1.0 - std::ldexp(1.0, 1 - n) < confidence) ++n;
  return n;
}

Verdict combine(const std::vector<CheckResult>& checks) {
  bool any_run = false, all_agree = true, any_differs = false;
  for (const auto& c : checks) {
    if (c.verdict == Verdict::not_run) {
      all_agree = false;
      continue;
    }
    any_run = true;
    if (c.verdict != Verdict::agrees) all_agree = false;
    if (c.verdict == Verdict::differs) any_differs = true;
  }
  if (!any_run) return Verdict::not_run;
  if (any_differs) return Verdict::differs;
  return all_agree ? Verdict::agrees : Verdict::inconclusive;
}

std::vector<FindingResult> evaluate(const SweepStats& st, const ReportOptions& opt) {
  std::vector<FindingResult> out;
  for (const auto& f : thesis_findings()) {
    FindingResult fr;
    fr.finding = f;
    for (const auto& c : f.checks) fr.checks.push_back(judge(c, st, opt));
    fr.verdict = combine(fr.checks);
    out.push_back(std::move(fr));
  }
  return out;
}

// ----- markdown ----------------------------------------------------------------------------

std::string fmt(double x, const char* f = "%.4f") {
  if (!std::isfinite(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string stat_name(const Statistic& s) {
  return std::string(target_kind_name(s.kind)) + " " + std::string(quantity_name(s.quantity));
}

std::string describe_check(const FindingCheck& c) {
  const std::string s = stat_name(c.statistic);
  switch (c.expect) {
    case Expectation::lower: return s + ": " + c.b + " lower than " + c.a;
    case Expectation::higher: return s + ": " + c.b + " higher than " + c.a;
    case Expectation::similar: return s + ": " + c.b + " close to " + c.a;
    case Expectation::gain_shrinks:
      return s + ": gain of " + c.b + " over " + c.a + " smaller than on " + c.reference_network;
  }
  return s;
}

std::string bold_verdict(Verdict v) { return "**" + std::string(verdict_name(v)) + "**"; }

void write_summary_tables(std::ostream& md, const SweepIndex& index, const SweepStats& st) {
  md << "## Summary tables\n\n"
     << "Pooled over all seeds of each variant and network (the rows of the sweep's summary.csv). Errors in m "
        "(position), m/s (velocity), m-equiv. (pose: RMS distance over the body) and m/s-equiv. (twist).\n\n";
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    md << "### " << stat_name(kStatistics[i]) << " (" << quantity_unit(kStatistics[i].quantity) << ")\n\n"
       << "| variant | network | seeds | n | min | q1 | median | q3 | max | mean |\n"
       << "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|\n";
    for (const auto& v : index.variants()) {
      for (const auto& n : index.networks()) {
        const auto it = st.pooled.find({v, n});
        if (it == st.pooled.end()) continue;
        const Summary& s = it->second[i];
        md << "| " << v << " | " << n << " | " << index.seeds(v, n).size() << " | " << s.n << " | " << fmt(s.min)
           << " | " << fmt(s.q1) << " | " << fmt(s.median) << " | " << fmt(s.q3) << " | " << fmt(s.max) << " | "
           << fmt(s.mean) << " |\n";
      }
    }
    md << "\n";
  }
}

void write_finding(std::ostream& md, const FindingResult& fr, const std::string& figure, double similar_tolerance) {
  const Finding& f = fr.finding;
  md << "### Finding " << f.number << ": " << f.a << " vs " << f.b << " ("
     << (f.figure_network == "all" ? "every network" : f.figure_network + " network") << ")\n\n";
  md << "**Claim (SPEC §7):** " << f.claim << "\n\n";
  if (!figure.empty()) md << "![" << f.a << " vs " << f.b << "](figures/" << figure << ")\n\n";
  md << "| check | network | median A | median B | B/A | mean A | mean B | seeds | median of paired Δ | interval | "
        "verdict |\n"
     << "|---|---|--:|--:|--:|--:|--:|--:|--:|---|---|\n";
  for (const auto& r : fr.checks) {
    const auto& c = r.check;
    md << "| " << describe_check(c) << " | " << c.network << " | ";
    if (r.verdict == Verdict::not_run) {
      md << "– | – | – | – | – | – | – | – | not run (" << c.a << " or " << c.b << " on " << c.network
         << (c.expect == Expectation::gain_shrinks ? " or " + c.reference_network : std::string()) << ") |\n";
      continue;
    }
    const double ratio = r.pooled_a.median > 0 ? r.pooled_b.median / r.pooled_a.median : std::nan("");
    md << fmt(r.pooled_a.median) << " | " << fmt(r.pooled_b.median) << " | " << fmt(ratio, "%.2f") << " | "
       << fmt(r.pooled_a.mean) << " | " << fmt(r.pooled_b.mean) << " | " << r.paired.size() << " | ";
    if (r.paired.empty()) {
      md << "– | – | ";
    } else {
      md << fmt(r.interval.valid ? r.interval.estimate : median(r.paired), "%+.4f") << " | ";
      if (r.interval.valid) {
        md << "[" << fmt(r.interval.lo, "%+.4f") << ", " << fmt(r.interval.hi, "%+.4f") << "] ("
           << fmt(100.0 * r.interval.confidence, "%.1f") << " %)";
        if (c.expect == Expectation::similar) md << ", band ±" << fmt(r.tolerance);
        md << " | ";
      } else {
        md << "too few seeds | ";
      }
    }
    md << verdict_name(r.verdict) << " |\n";
  }
  md << "\nA = the first variant of each check, B = the second; Δ = B − A per seed";
  bool gain = false, similar = false;
  for (const auto& r : fr.checks) {
    gain = gain || r.check.expect == Expectation::gain_shrinks;
    similar = similar || r.check.expect == Expectation::similar;
  }
  if (gain) md << " (gain checks: Δ = gain of B over A on the network minus the gain on the reference network)";
  if (similar) md << "; \"close to\" means within ±" << fmt(100.0 * similar_tolerance, "%.0f") << " % of A's median";
  md << ".\n\n**Verdict: " << verdict_name(fr.verdict) << "**";
  switch (fr.verdict) {
    case Verdict::agrees: md << " (every check agrees)"; break;
    case Verdict::differs: md << " (at least one check points the other way)"; break;
    case Verdict::inconclusive: md << " (not every check is decided)"; break;
    case Verdict::not_run: md << " (the sweep lacks these variants or networks)"; break;
  }
  md << "\n\n";
}

}  // namespace

std::string_view verdict_name(Verdict v) {
  switch (v) {
    case Verdict::agrees: return "agrees";
    case Verdict::differs: return "differs";
    case Verdict::inconclusive: return "inconclusive";
    case Verdict::not_run: return "not run";
  }
  return "?";
}

const std::vector<Finding>& thesis_findings() {
  using E = Expectation;
  static const std::vector<Finding> findings = {
      {1, "O", "P", "good",
       "O vs P (good network): filtering improves localization enormously; O's error spreads over the whole "
       "10.82 m field diagonal. P's twist is barely better than raw odometry. Better positions give better ball "
       "velocity.",
       {{"O", "P", "good", kSelfPose, E::lower, ""},
        {"O", "P", "good", kSelfTwist, E::similar, ""},
        {"O", "P", "good", kBallVel, E::lower, ""}}},
      {2, "P", "Q", "good",
       "P vs Q: the pose + twist filter is better, especially for twist (median twist error about 3x smaller); "
       "better localization slightly improves the ball too.",
       {{"P", "Q", "good", kSelfPose, E::lower, ""},
        {"P", "Q", "good", kSelfTwist, E::lower, ""},
        {"P", "Q", "good", kBallPos, E::lower, ""}}},
      {3, "Q", "R", "good", "Q vs R: ball PF slightly better than ball KF.",
       {{"Q", "R", "good", kBallPos, E::lower, ""}, {"Q", "R", "good", kBallVel, E::lower, ""}}},
      {4, "R", "RB", "good", "R vs RB: without time compensation the position errors are noticeably worse.",
       {{"R", "RB", "good", kMatePose, E::higher, ""}, {"R", "RB", "good", kBallPos, E::higher, ""}}},
      {5, "R", "S", "all",
       "R vs S: OOSM-PF improves ball position in the good network; the gain shrinks in medium and bad.",
       {{"R", "S", "good", kBallPos, E::lower, ""},
        {"R", "S", "medium", kBallPos, E::gain_shrinks, "good"},
        {"R", "S", "bad", kBallPos, E::gain_shrinks, "good"}}},
      {6, "S", "SB", "good",
       "S vs SB: optional data changes position error little and makes velocity worse (the thesis blames ignoring "
       "occlusion: unseen-ball evidence pushes particles outward and speeds them up).",
       {{"S", "SB", "good", kBallPos, E::similar, ""}, {"S", "SB", "good", kBallVel, E::higher, ""}}},
      {7, "S", "SC", "good", "S vs SC: OOSM-KF worse in position and velocity (uniform noise model again).",
       {{"S", "SC", "good", kBallPos, E::higher, ""}, {"S", "SC", "good", kBallVel, E::higher, ""}}},
      {8, "S", "SD", "good", "S vs SD: worse, close to SC.",
       {{"S", "SD", "good", kBallPos, E::higher, ""},
        {"S", "SD", "good", kBallVel, E::higher, ""},
        {"SC", "SD", "good", kBallPos, E::similar, ""},
        {"SC", "SD", "good", kBallVel, E::similar, ""}}},
      {9, "S", "T", "all",
       "S vs T: vision correction makes teammate estimates slightly worse in the good network and better in medium "
       "and bad networks.",
       {{"S", "T", "good", kMatePose, E::higher, ""},
        {"S", "T", "good", kMateTwist, E::higher, ""},
        {"S", "T", "medium", kMatePose, E::lower, ""},
        {"S", "T", "medium", kMateTwist, E::lower, ""},
        {"S", "T", "bad", kMatePose, E::lower, ""},
        {"S", "T", "bad", kMateTwist, E::lower, ""}}},
  };
  return findings;
}

std::vector<FindingResult> evaluate_findings(const SweepIndex& index, const ReportOptions& options) {
  return evaluate(gather(index), options);
}

std::string write_report(const std::string& dir, const ReportOptions& options) {
  const SweepIndex index = select_runs(scan_sweep(dir), options.where);
  require_one_cell(index, "report");
  if (index.runs.empty()) throw InputError((fs::path(dir) / "runs").string() + ": no finished runs");
  const SweepStats st = gather(index);
  const std::vector<FindingResult> results = evaluate(st, options);

  // The figures of the nine comparisons, where the sweep holds both variants.
  std::vector<std::string> figures(results.size());
  if (options.figures) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Finding& f = results[i].finding;
      const bool all = f.figure_network == "all";
      bool drawable = false;
      for (const auto& n : index.networks()) {
        if ((all || n == f.figure_network) && index.has(f.a, n) && index.has(f.b, n)) drawable = true;
      }
      if (!drawable) continue;
      CompareOptions co;
      co.network = f.figure_network;
      co.plot = options.plot;
      co.where = options.where;
      figures[i] = fs::path(compare_variants(dir, f.a, f.b, co)).filename().string();
    }
  }

  std::ostringstream md;
  md << "# Sweep report\n\n";
  md << "Sweep folder `" << dir << "`: " << index.runs.size() << " finished runs of variants ";
  const auto variants = index.variants(), networks = index.networks();
  for (std::size_t i = 0; i < variants.size(); ++i) md << (i ? ", " : "") << variants[i];
  md << " on networks ";
  for (std::size_t i = 0; i < networks.size(); ++i) md << (i ? ", " : "") << networks[i];
  md << ".";
  if (!options.where.empty()) {
    md << " The slice";
    for (const auto& [k, v] : options.where) md << " " << k << " = " << v;
    md << ".";
  }
  if (!index.unfinished.empty()) {
    md << " " << index.unfinished.size() << " unfinished run folder(s) are left out (";
    for (std::size_t i = 0; i < index.unfinished.size() && i < 10; ++i) md << (i ? ", " : "") << index.unfinished[i];
    md << (index.unfinished.size() > 10 ? ", ..." : "") << "); rerun the sweep to finish them.";
  }
  md << "\n\n";
  md << "## Method\n\n"
     << "- Errors (SPEC §6), sampled every reporting period from every robot's world model: position and velocity "
        "are Euclidean distances; a pose error is sqrt(|dp|^2 + |e^{i dtheta} - 1|^2 I/M) and a twist error "
        "sqrt(|dv|^2 + domega^2 I/M), with I/M = inertia_ratio r^2 (r the robot radius), i.e. RMS distances over "
        "the robot's body.\n"
     << "- Quartiles and medians: linear interpolation between order statistics (R's type 7).\n"
     << "- Verdicts: runs are the independent units, since samples within a run are autocorrelated. Each check "
        "pairs the per-run medians of the two variants by seed (a seed fixes the truth and the sensor noise), "
        "takes the differences Δ = B − A, and the distribution-free sign-test interval of their median with "
        "coverage at least "
     << fmt(100.0 * options.confidence, "%.0f")
     << " % (exact binomial: the interval from the smallest to the largest Δ covers 1 - 2^(1-n), so it needs "
     << min_seeds(options.confidence) << " seeds or more). A \"lower\" claim agrees when the interval lies "
        "below zero and differs when it lies above; \"higher\" is the mirror image; \"close to\" agrees when the "
        "interval lies within ±"
     << fmt(100.0 * options.similar_tolerance, "%.0f")
     << " % of A's median and differs when it lies wholly outside; a \"gain shrinks\" check takes Δ = (gain of "
        "B over A on the network) − (that gain on the reference network) and agrees when its interval lies below "
        "zero. Anything else is inconclusive. A finding agrees when all its checks agree and differs when any "
        "differs. Words like \"enormously\" or \"3x\" are not judged: compare the B/A column.\n\n";

  md << "## Findings of the thesis (SPEC §7)\n\n";
  md << "| finding | comparison | verdict |\n|--:|---|---|\n";
  for (const auto& fr : results) {
    md << "| " << fr.finding.number << " | " << fr.finding.a << " vs " << fr.finding.b << " | "
       << bold_verdict(fr.verdict) << " |\n";
  }
  md << "\n";
  for (std::size_t i = 0; i < results.size(); ++i) write_finding(md, results[i], figures[i], options.similar_tolerance);
  write_summary_tables(md, index, st);

  const std::string path =
      (fs::path(dir) / (options.where.empty() ? std::string("report.md") : "report-" + where_label(options.where) + ".md")).string();
  write_file_atomically(path, md.str());
  return path;
}

}  // namespace wmsim
