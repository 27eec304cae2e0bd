#include "study/report.hpp"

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
#include <set>
#include <tuple>

#include "base/errors.hpp"
#include "model/run_layout.hpp"
#include "base/files.hpp"
#include "eval/consistency.hpp"
#include "study/consistency_over_runs.hpp"
#include "study/robustness.hpp"
#include "study/text.hpp"
#include "study/worlds.hpp"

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
  std::map<Key, NeesTable> nees;                    ///< pooled consistency.csv sums of the runs that have one
  std::map<Key, std::vector<NeesTable>> nees_runs;  ///< each run's own sums (the runs are independent)
  std::map<Key, std::array<double, kNumStatistics>> coverage;  ///< pooled share of report times scored (NaN: unknown)
  // The opponents' statistics (kAllStatistics after the first six), of the cells whose runs had
  // opponents.
  std::map<Key, std::array<Summary, kNumAllStatistics - kNumStatistics>> opponents;
};

SweepStats gather(const SweepIndex& index) {
  SweepStats st;
  for (const auto& r : index.runs) {
    const std::string path = (fs::path(r.run_dir()) / run_layout::kSummary).string();
    auto& med = st.run_medians[{r.variant(), r.network(), r.seed}];
    med.fill(std::nan(""));
    for (const auto& row : read_summary_csv(path)) {
      if (row.variant != r.variant() || row.network != r.network()) {
        throw InputError(path + ": holds variant " + row.variant + " on network " + row.network +
                         ", but the folder is " + r.name());
      }
      const std::size_t i = statistic_index(row.kind, row.quantity);
      if (i < kNumStatistics) med[i] = row.summary.n ? row.summary.median : std::nan("");
    }
  }
  for (const auto& v : index.variants()) {
    for (const auto& n : index.networks()) {
      if (!index.has(v, n)) continue;
      const PooledRuns pooled = pool_runs(index.runs_of(v, n));
      auto& out = st.pooled[{v, n}];
      for (std::size_t i = 0; i < kNumStatistics; ++i) out[i] = pooled.stats[i].summary;
      auto& cov = st.coverage[{v, n}];
      for (std::size_t i = 0; i < kNumStatistics; ++i) cov[i] = pooled.coverage(i);
      if (pooled.has_opponents()) {
        auto& opp = st.opponents[{v, n}];
        for (std::size_t i = kNumStatistics; i < kNumAllStatistics; ++i)
          opp[i - kNumStatistics] = pooled.stats[i].summary;
      }
      NeesTable nees{};
      bool any = false;
      for (const SweepJob* r : index.runs_of(v, n)) {
        const fs::path path = fs::path(r->run_dir()) / run_layout::kConsistency;
        if (!fs::exists(path)) continue;  // a run of an earlier version
        const NeesTable t = read_consistency_csv(path.string());
        for (std::size_t k = 0; k < kNumNeesTargets; ++k) nees[k] += t[k];
        st.nees_runs[{v, n}].push_back(t);
        any = true;
      }
      if (any) st.nees[{v, n}] = nees;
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

}  // namespace

bool CheckResult::coverage_differs() const { return coverages_differ(coverage_a, coverage_b); }

namespace {

CheckResult judge(const FindingCheck& c, const SweepStats& st, const ReportOptions& opt) {
  CheckResult r;
  r.check = c;
  const std::size_t stat = statistic_index(c.statistic.kind, c.statistic.quantity);
  const auto pa = st.pooled.find({c.a, c.network}), pb = st.pooled.find({c.b, c.network});
  if (pa == st.pooled.end() || pb == st.pooled.end()) return r;  // not run
  r.pooled_a = pa->second[stat];
  r.pooled_b = pb->second[stat];
  r.coverage_a = st.coverage.at({c.a, c.network})[stat];
  r.coverage_b = st.coverage.at({c.b, c.network})[stat];
  r.ran = true;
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
      a_meds.push_back(a);
    }
  } else {
    for (const auto& [seed, a] : ma) {
      if (!mb.count(seed)) continue;
      r.paired.push_back(mb.at(seed) - a);
      a_meds.push_back(a);
    }
  }
  // A's median on the judged network (over the paired seeds) is the base of the margin and of the
  // relative effect.
  r.verdict = Verdict::inconclusive;
  if (r.paired.empty()) return r;
  r.a_median = median(a_meds);
  r.margin = opt.margin * std::abs(r.a_median);
  r.effect = paired_effect(r.paired, 1.0 - opt.alpha);
  r.tests = margin_tests(r.paired, r.margin);
  return r;
}

// The verdict of a check's decision on its claim.
Verdict verdict_of(Expectation expect, Decision d) {
  if (d == Decision::inconclusive) return Verdict::inconclusive;
  switch (expect) {
    case Expectation::lower:
    case Expectation::gain_shrinks:
      return d == Decision::lower ? Verdict::agrees : Verdict::differs;
    case Expectation::higher:
      return d == Decision::higher ? Verdict::agrees : Verdict::differs;
    case Expectation::similar:
      return d == Decision::equivalent ? Verdict::agrees : Verdict::differs;
  }
  return Verdict::inconclusive;
}

bool same_check(const CheckResult& x, const CheckResult& y) {
  const FindingCheck &a = x.check, &b = y.check;
  return a.a == b.a && a.b == b.b && a.statistic.kind == b.statistic.kind &&
         a.statistic.quantity == b.statistic.quantity && a.expect == b.expect &&
         a.reference_network == b.reference_network && x.margin == y.margin && x.paired == y.paired;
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

// The family's adjustment and every check's decision: `correction` over the direction and
// equivalence hypotheses of the distinct checks of every group (a check is counted once within its
// group: one report, or one cell of a design), duplicates taking their first's values; then each
// finding's verdict.
void decide_family(const std::vector<std::vector<FindingResult>*>& groups, const ReportOptions& opt,
                   Correction correction) {
  std::vector<CheckResult*> judged, distinct;
  std::vector<CheckResult*> first_of;
  for (std::vector<FindingResult>* results : groups) {
    const std::size_t group_start = distinct.size();
    for (auto& fr : *results) {
      for (auto& c : fr.checks) {
        if (c.verdict != Verdict::inconclusive || c.paired.empty()) continue;
        judged.push_back(&c);
        CheckResult* first = nullptr;
        for (std::size_t d = group_start; d < distinct.size() && !first; ++d)
          if (same_check(*distinct[d], c)) first = distinct[d];
        first_of.push_back(first);
        if (!first) distinct.push_back(&c);
      }
    }
  }
  std::vector<double> p;
  for (const CheckResult* c : distinct) {
    p.push_back(c->tests.direction());
    p.push_back(c->tests.equivalence());
  }
  const std::vector<double> adjusted = correction == Correction::holm ? holm_adjust(p) : benjamini_hochberg_adjust(p);
  for (std::size_t k = 0; k < distinct.size(); ++k) {
    CheckResult& c = *distinct[k];
    c.adjusted_direction = adjusted[2 * k];
    c.adjusted_equivalence = adjusted[2 * k + 1];
    // The direction observed takes the two-sided p (halved, as decide() tests each side at alpha / 2).
    const bool down = c.tests.lower <= c.tests.higher;
    c.decision = decide(down ? 0.5 * c.adjusted_direction : 1.0, down ? 1.0 : 0.5 * c.adjusted_direction,
                        c.adjusted_equivalence, opt.alpha);
    c.verdict = verdict_of(c.check.expect, c.decision);
  }
  for (std::size_t i = 0; i < judged.size(); ++i) {
    if (!first_of[i]) continue;
    CheckResult& c = *judged[i];
    const CheckResult& f = *first_of[i];
    c.adjusted_direction = f.adjusted_direction;
    c.adjusted_equivalence = f.adjusted_equivalence;
    c.decision = f.decision;
    c.verdict = f.verdict;
    c.same_as = f.check.network;
  }
  for (std::vector<FindingResult>* results : groups)
    for (auto& fr : *results) fr.verdict = combine(fr.checks);
}

// Every check of `findings` judged on `st`, before the family's adjustment.
std::vector<FindingResult> judge_checks(const SweepStats& st, const std::vector<Finding>& findings,
                                        const ReportOptions& opt) {
  std::vector<FindingResult> out;
  for (const auto& f : findings) {
    FindingResult fr;
    fr.finding = f;
    for (const auto& c : f.checks) fr.checks.push_back(judge(c, st, opt));
    out.push_back(std::move(fr));
  }
  return out;
}

std::vector<FindingResult> evaluate(const SweepStats& st, const std::vector<Finding>& findings,
                                    const ReportOptions& opt) {
  std::vector<FindingResult> out = judge_checks(st, findings, opt);
  decide_family({&out}, opt, Correction::holm);
  return out;
}

// ----- markdown ----------------------------------------------------------------------------

std::string stat_name(const Statistic& s) {
  return std::string(target_kind_name(s.kind)) + " " + std::string(quantity_name(s.quantity));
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

// The opponents' statistics, for sweeps whose runs had opponents: GOSPA (c = 1 m, p = 2,
// alpha = 2) between each robot's tracks and the true opponents every period, its parts, the
// cardinality error and OSPA.
void write_opponent_tables(std::ostream& md, const SweepIndex& index, const SweepStats& st) {
  if (st.opponents.empty()) return;
  md << "## Opponents\n\n"
     << "Each robot's opponent tracks against the true opponents, every period, pooled over all seeds: GOSPA "
        "(c = 1 m, p = 2, alpha = 2) with its localization, missed and false parts (in m; per sample their squares add "
        "up to GOSPA's square, the means tabulated do not; the localization part is a sum over the assigned pairs, so "
        "it grows with the number tracked), the cardinality error (| tracks - opponents |) and OSPA (c = 1 m, p = 2). "
        "`wmsim compare` "
        "draws them beside each comparison (`compare-A-B-NET-opponents.png`).\n\n"
     << "| variant | network | seeds | n | GOSPA median | GOSPA mean | localization mean | missed mean | false mean | "
        "cardinality error mean | OSPA mean |\n"
     << "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const auto& v : index.variants()) {
    for (const auto& n : index.networks()) {
      const auto it = st.opponents.find({v, n});
      if (it == st.opponents.end()) continue;
      const auto& o = it->second;
      md << "| " << v << " | " << n << " | " << index.seeds(v, n).size() << " | " << o[0].n << " | " << fmt(o[0].median)
         << " | " << fmt(o[0].mean) << " | " << fmt(o[1].mean) << " | " << fmt(o[2].mean) << " | " << fmt(o[3].mean)
         << " | " << fmt(o[4].mean) << " | " << fmt(o[5].mean) << " |\n";
    }
  }
  md << "\n";
}

std::string fmt_p(double p) {
  if (!std::isfinite(p)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.1e" : "%.3f", p);
  return buf;
}

void write_finding(std::ostream& md, const FindingResult& fr, const std::string& figure, const ReportOptions& opt,
                   const std::string& heading, const std::string& claim_source) {
  const Finding& f = fr.finding;
  md << "### " << heading << ": " << f.a << " vs " << f.b << " ("
     << (f.figure_network == "all" ? "every network" : f.figure_network + " network") << ")\n\n";
  md << "**" << claim_source << ":** " << f.claim << "\n\n";
  if (!figure.empty()) md << "![" << f.a << " vs " << f.b << "](figures/" << figure << ")\n\n";
  md << "| check | network | median A | median B | B/A | seeds | effect Δ (HL) | "
     << fmt(100.0 * (1.0 - opt.alpha), "%.3g")
     << " % interval | relative | margin ± | p direction / equivalence | Holm | decision | verdict |\n"
     << "|---|---|--:|--:|--:|--:|--:|---|--:|--:|---|---|---|---|\n";
  for (const auto& r : fr.checks) {
    const auto& c = r.check;
    md << "| " << describe_check(c) << " | " << c.network << " | ";
    if (r.verdict == Verdict::not_run && r.ran) {
      md << fmt(r.pooled_a.median) << " | " << fmt(r.pooled_b.median)
         << " | – | – | – | – | – | – | – | – | – | no estimates to compare (n = " << r.pooled_a.n << " for A, "
         << r.pooled_b.n << " for B) |\n";
      continue;
    }
    if (r.verdict == Verdict::not_run) {
      md << "– | – | – | – | – | – | – | – | – | – | – | not run (" << c.a << " or " << c.b << " on " << c.network
         << (c.expect == Expectation::gain_shrinks ? " or " + c.reference_network : std::string()) << ") |\n";
      continue;
    }
    const double ratio = r.pooled_a.median > 0 ? r.pooled_b.median / r.pooled_a.median : std::nan("");
    md << fmt(r.pooled_a.median) << " | " << fmt(r.pooled_b.median) << " | " << fmt(ratio, "%.2f") << " | "
       << r.paired.size() << " | ";
    if (r.paired.empty()) {
      md << "– | – | – | – | – | – | – | ";
    } else {
      const Interval& iv = r.effect.hl_interval;
      md << fmt(r.effect.hodges_lehmann, "%+.4f") << " | ";
      if (iv.valid) {
        md << "[" << fmt(iv.lo, "%+.4f") << ", " << fmt(iv.hi, "%+.4f") << "]";
      } else {
        md << "too few seeds";
      }
      const double rel = r.a_median != 0 ? 100.0 * r.effect.hodges_lehmann / r.a_median : std::nan("");
      md << " | " << fmt(rel, "%+.1f") << " % | " << fmt(r.margin) << " | " << fmt_p(r.tests.direction()) << " / "
         << fmt_p(r.tests.equivalence()) << " | " << fmt_p(r.adjusted_direction) << " / "
         << fmt_p(r.adjusted_equivalence) << " | " << enum_name(r.decision) << " | ";
    }
    md << verdict_name(r.verdict);
    if (!r.same_as.empty()) md << " (the numbers of " << r.same_as << ": counted once)";
    if (r.coverage_differs()) md << " (" << coverage_note(r.coverage_a, r.coverage_b) << ")";
    md << " |\n";
  }
  md << "\nA = the first variant of each check, B = the second; Δ = B − A per seed";
  bool gain = false;
  for (const auto& r : fr.checks) gain = gain || r.check.expect == Expectation::gain_shrinks;
  if (gain) md << " (gain checks: Δ = gain of B over A on the network minus the gain on the reference network)";
  md << "; relative = HL / the median of A's per-run medians (the margin's base); the margin is "
     << fmt(100.0 * opt.margin, "%.3g") << " % of A's median.";
  md << "\n\n**Verdict: " << verdict_name(fr.verdict) << "**";
  switch (fr.verdict) {
    case Verdict::agrees:
      md << " (every check agrees)";
      break;
    case Verdict::differs:
      md << " (at least one check is decided against the claim)";
      break;
    case Verdict::inconclusive:
      md << " (not every check is decided)";
      break;
    case Verdict::not_run:
      md << " (the sweep lacks these variants or networks)";
      break;
  }
  md << "\n\n";
}

// The comparison figure of a finding (DIR/figures/compare-*.png), if the report draws figures and
// `own`, the slice of the sweep in DIR alone (not the ones pooled with it), holds both variants
// on its network; its file name, or empty.
std::string finding_figure(const std::string& dir, const SweepIndex& own, const Finding& f,
                           const ReportOptions& options) {
  if (!options.figures) return "";
  const SweepIndex& index = own;
  const bool all = f.figure_network == "all";
  bool drawable = false;
  for (const auto& n : index.networks()) {
    if ((all || n == f.figure_network) && index.has(f.a, n) && index.has(f.b, n)) drawable = true;
  }
  if (!drawable) return "";
  CompareOptions co;
  co.network = f.figure_network;
  co.plot = options.plot;
  co.where = options.where;
  co.reuse_stale = options.reuse_stale;
  return fs::path(compare_variants(dir, f.a, f.b, co)).filename().string();
}

// Each statistic's mean and 95th percentile over the runs, from one read of their samples; when
// a run kept only its sketch, the means come from the sketches and the percentiles are NaN.
struct MeansAndTails {
  std::array<double, kNumStatistics> mean{}, p95{};
};
MeansAndTails means_and_tails(const std::vector<const SweepJob*>& runs) {
  MeansAndTails out;
  out.p95.fill(std::nan(""));
  if (!runs_kept_samples(runs)) {
    const PooledRuns pooled = pool_runs(runs);
    for (std::size_t i = 0; i < kNumStatistics; ++i) out.mean[i] = pooled.stats[i].summary.mean;
    return out;
  }
  const ErrorSamples samples = pooled_samples(runs);
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    const std::span<const float> series(samples.series[i]);
    out.mean[i] = summarize(series).mean;
    if (series.empty()) continue;
    std::vector<double> v(series.begin(), series.end());
    std::sort(v.begin(), v.end());
    out.p95[i] = quantile_sorted(v, 0.95);
  }
  return out;
}

// ANEES at each second over the runs (nees.csv of each run; runs without one are left out): per
// variant, network and target, each track (an observer's own pose, one of its teammates, its ball)
// tested over the runs, the pairs of track and time pooled (study/consistency_over_runs.hpp).
void write_anees(std::ostream& md, const SweepIndex& index, const std::vector<Key>& keys,
                 const ReportOptions& options) {
  struct Row {
    Key key;
    std::size_t target;
    AneesOverRuns a;
  };
  std::vector<Row> rows;
  for (const Key& key : keys) {
    for (auto& [k, a] : anees_of_runs(index.runs_of(key.first, key.second), 1.0 - options.alpha))
      rows.push_back({key, k, std::move(a)});
  }
  if (rows.empty()) return;
  const std::string conf = fmt(100.0 * (1.0 - options.alpha), "%.3g");
  md << "### ANEES at each second over the runs\n\n"
     << "Bar-Shalom, Li and Kirubarajan's test (2001, §5.4.2), from each run's `nees.csv` (every track's NEES at "
        "the first report time of each second): at each such time the average NEES of one track (an observer's own "
        "pose, its estimate of one teammate, its ball) over the N independent runs is chi-square(N d) / N for a "
        "consistent filter, and lies in the band of its "
     << conf
     << " % quantiles at that share of the times. Each track is tested over the runs on its own (the tracks of one "
        "run are not independent) and the pairs of track and time are pooled: times counts them, inside the band "
        "is their share (ideal "
     << conf
     << " %), ANEES their average. Beside it the runs' own time-averaged NEES (every track of the run) with its "
        "t interval over runs, the median of every NEES, and the NEES that are not numbers (a covariance not "
        "positive definite), counted apart and never averaged in. A time at which some run has no estimate with "
        "a covariance for the track is left out.\n\n"
     << "| variant | network | target | dof | runs | band | times | inside band | ANEES | per-run mean | interval | "
        "median NEES | degenerate |\n"
     << "|---|---|---|--:|--:|---|--:|--:|--:|--:|---|--:|--:|\n";
  for (std::size_t k = 0; k < kNumNeesTargets; ++k) {
    for (const Row& r : rows) {
      if (r.target != k) continue;
      const NeesTarget t = kNeesTargets[k];
      const AneesOverRuns& a = r.a;
      md << "| " << r.key.first << " | " << r.key.second << " | " << target_kind_name(nees_kind(t)) << " "
         << quantity_name(nees_quantity(t)) << " | " << nees_dof(t) << " | " << a.runs << " | ["
         << fmt(a.band.lo, "%.3g") << ", " << fmt(a.band.hi, "%.3g") << "] | " << a.times << " | "
         << (a.times ? fmt(100.0 * a.share_inside, "%.1f") + " %" : std::string("–")) << " | "
         << (a.times ? fmt(a.mean, "%.3g") : std::string("–")) << " | "
         << (a.mean_over_runs.valid ? fmt(a.mean_over_runs.estimate, "%.3g") : std::string("–")) << " | ";
      if (a.mean_over_runs.valid)
        md << "[" << fmt(a.mean_over_runs.lo, "%.3g") << ", " << fmt(a.mean_over_runs.hi, "%.3g") << "]";
      else
        md << "–";
      md << " | " << fmt(a.median_nees, "%.3g") << " | " << a.degenerate << " |\n";
    }
  }
  md << "\n";
}

void write_consistency(std::ostream& md, const std::string& dir, const SweepIndex& index, const SweepStats& st,
                       const ReportOptions& options) {
  if (st.nees.empty()) return;
  std::vector<Key> canonical_keys;
  for (const auto& v : index.variants())
    for (const auto& n : index.networks())
      if (st.nees.count({v, n})) canonical_keys.emplace_back(v, n);
  md << "## Consistency of the reported covariances\n\n"
     << "For every scored estimate that came with a covariance, the NEES e' P^-1 e (ball position and velocity: 2 "
        "degrees of freedom; own and teammate pose: 3, with the whole covariance, the position-heading cross terms "
        "included, so a consistent filter's pose NEES is chi-square(3)). A consistent filter's NEES averages its "
        "degrees of freedom, and 95 % of its samples lie inside the 95 % ellipse. The samples of one run are "
        "autocorrelated, so the runs are the independent units (Bar-Shalom, Li and Kirubarajan 2001, §5.4): each "
        "run's time-averaged NEES, and over the runs their median with its exact sign-test interval ("
     << fmt(100.0 * (1.0 - options.alpha), "%.3g")
     << " % or more) and their mean. Over: the interval lies above the degrees of freedom (overconfident: the "
        "covariance is too small); under: below (too cautious); else consistent within the interval. The median "
        "over runs is not moved by one run's collapsed cloud, whose near-singular covariance can give averages of "
        "1e16 and more: the mean is shown beside it, never judged. Covariances that are not positive definite are "
        "not scored and are counted apart.\n\n";
  std::vector<ConsistencyBar> bars;
  std::string figure;
  for (std::size_t k = 0; k < kNumNeesTargets; ++k) {
    for (const auto& [key, table] : st.nees) {
      const NeesSums& s = table[k];
      if (s.n) bars.push_back({key.first, key.second, k, static_cast<double>(s.inside) / static_cast<double>(s.n)});
    }
  }
  if (options.figures && !bars.empty())
    figure = fs::path(plot_consistency(dir, bars, options.where, options.plot)).filename().string();
  if (!figure.empty()) md << "![consistency](figures/" << figure << ")\n\n";
  md << "| variant | network | target | dof | runs | samples | per-run NEES: median | interval | mean | verdict | "
        "inside 95 % ellipse | singular |\n"
     << "|---|---|---|--:|--:|--:|--:|---|--:|---|--:|--:|\n";
  for (std::size_t k = 0; k < kNumNeesTargets; ++k) {
    for (const auto& [variant, network] : canonical_keys) {
      const NeesSums& s = st.nees.at({variant, network})[k];
      if (s.n == 0 && s.singular == 0) continue;
      const NeesTarget t = kNeesTargets[k];
      const int dof = nees_dof(t);
      std::vector<double> per_run;
      for (const NeesTable& run : st.nees_runs.at({variant, network}))
        if (run[k].n) per_run.push_back(run[k].sum / static_cast<double>(run[k].n));
      const Interval iv = per_run.empty() ? Interval{} : sign_test_median_interval(per_run, 1.0 - options.alpha);
      const Summary over_runs = summarize(per_run);  // NaN median and mean without runs
      std::string verdict = "–";
      if (iv.valid)
        verdict = iv.lo > dof ? "over" : iv.hi < dof ? "under" : "consistent";
      else if (!per_run.empty())
        verdict = "too few runs";
      md << "| " << variant << " | " << network << " | " << target_kind_name(nees_kind(t)) << " "
         << quantity_name(nees_quantity(t)) << " | " << dof << " | " << per_run.size() << " | " << s.n << " | "
         << fmt(over_runs.median, "%.3g") << " | ";
      if (iv.valid)
        md << "[" << fmt(iv.lo, "%.3g") << ", " << fmt(iv.hi, "%.3g") << "]";
      else
        md << "–";
      md << " | " << fmt(over_runs.mean, "%.3g") << " | " << verdict << " | "
         << fmt(s.n ? static_cast<double>(s.inside) / static_cast<double>(s.n) : std::nan(""), "%.3f") << " | "
         << s.singular << " |\n";
    }
  }
  md << "\n";
  write_anees(md, index, canonical_keys, options);
}

bool has_variant(const SweepIndex& index, const std::string& v) {
  for (const auto& n : index.networks())
    if (index.has(v, n)) return true;
  return false;
}

// What the walls in the ball's predictions do (a sweep with an estimators.ball_walls axis): every
// ball variant's mean and 95th percentile with them off and on, in the report's slice otherwise.
void write_walls(std::ostream& md, const SweepIndex& full, const ReportOptions& options) {
  const std::string key = "estimators.ball_walls";
  auto slice = [&](const std::string& value) {
    Where w;
    for (const auto& kv : options.where)
      if (kv.first != key) w.push_back(kv);
    w.emplace_back(key, value);
    return select_runs(full, w);
  };
  const std::vector<std::string> values = full.values_of(key);
  if (std::find(values.begin(), values.end(), "off") == values.end() ||
      std::find(values.begin(), values.end(), "on") == values.end()) {
    return;
  }
  const SweepIndex off = slice("off"), on = slice("on");
  md << "### The walls in the ball's predictions\n\n"
     << "Every ball variant with estimators.ball_walls off (predictions at constant velocity without limit) and on "
        "(they bounce off the walls), pooled over seeds and robots: the mean and the tail (95th percentile), which "
        "an unseen ball extrapolated out of the field inflates.\n\n"
     << "| variant | network | position mean off | on | position p95 off | on | velocity mean off | on | velocity p95 "
        "off | on |\n"
     << "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  const std::size_t pos = statistic_index(TargetKind::ball, Quantity::position);
  const std::size_t vel = statistic_index(TargetKind::ball, Quantity::velocity);
  for (const auto& v : off.variants()) {
    for (const auto& n : off.networks()) {
      if (!off.has(v, n) || !on.has(v, n)) continue;
      const MeansAndTails a = means_and_tails(off.runs_of(v, n)), b = means_and_tails(on.runs_of(v, n));
      md << "| " << v << " | " << n;
      for (std::size_t stat : {pos, vel}) {
        md << " | " << fmt(a.mean[stat]) << " | " << fmt(b.mean[stat]) << " | " << fmt(a.p95[stat]) << " | "
           << fmt(b.p95[stat]);
      }
      md << " |\n";
    }
  }
  md << "\n";
}

// The statistics of the first n seeds (in increasing order) of `seeds` alone, for the verdicts:
// the per-run medians are cut, the pooled summaries (what the tables show) kept.
SweepStats with_first_seeds(const SweepStats& st, const std::vector<std::uint64_t>& seeds, std::size_t n) {
  SweepStats out = st;
  const std::set<std::uint64_t> kept(seeds.begin(),
                                     seeds.begin() + static_cast<std::ptrdiff_t>(std::min(n, seeds.size())));
  for (auto it = out.run_medians.begin(); it != out.run_medians.end();)
    it = kept.count(std::get<2>(it->first)) ? std::next(it) : out.run_medians.erase(it);
  return out;
}

// How each distinct check's interval narrows as the seeds grow from 5 to 10 to 20 (and to every
// seed, when more): the family judged again on the first n seeds alone, a table and a figure.
void write_narrowing(std::ostream& md, const std::string& dir, const SweepIndex& index, const SweepStats& st,
                     const std::vector<Finding>& findings, const std::vector<FindingResult>& results,
                     const ReportOptions& options) {
  std::set<std::uint64_t> all;
  for (const auto& r : index.runs) all.insert(r.seed);
  const std::vector<std::uint64_t> seeds(all.begin(), all.end());
  std::vector<std::size_t> counts;
  for (std::size_t n : {5, 10, 20})
    if (n <= seeds.size()) counts.push_back(n);
  if (std::find(counts.begin(), counts.end(), seeds.size()) == counts.end()) counts.push_back(seeds.size());
  if (counts.size() < 2) return;
  std::vector<std::vector<FindingResult>> by_count;
  for (std::size_t n : counts) by_count.push_back(evaluate(with_first_seeds(st, seeds, n), findings, options));
  md << "## How the intervals narrow with the seeds\n\n"
     << "Every distinct check of the family above judged again on the first 5, 10, ... seeds alone (Holm within each "
        "count): its relative effect with its interval, and the decision. With n seeds the widest exact signed-rank "
        "interval covers 1 - 2^(1-n) (\"too few seeds\" where that is short of the interval's coverage), and the "
        "Protocol says how many seeds the family needs before any decision survives the correction.\n\n";
  std::string figure;
  NarrowingFigure fig;
  fig.seed_counts = counts;
  fig.margin_pct = 100.0 * options.margin;
  fig.title = "Paired effects and their " + fmt(100.0 * (1.0 - options.alpha), "%.3g") +
              " % intervals by the number of seeds; the margin shaded";
  md << "| check | network |";
  for (std::size_t n : counts) md << " " << n << " seeds |";
  md << "\n|---|---|";
  for (std::size_t k = 0; k < counts.size(); ++k) md << "---|";
  md << "\n";
  for (std::size_t f = 0; f < results.size(); ++f) {
    for (std::size_t c = 0; c < results[f].checks.size(); ++c) {
      const CheckResult& full = results[f].checks[c];
      if (full.paired.empty() || !full.same_as.empty()) continue;
      NarrowingRow row;
      row.label = (results[f].finding.number ? std::to_string(results[f].finding.number) + ": " : std::string()) +
                  describe_check(full.check) + " (" + full.check.network + ")";
      md << "| " << (results[f].finding.number ? std::to_string(results[f].finding.number) + ": " : std::string())
         << describe_check(full.check) << " | " << full.check.network << " |";
      for (std::size_t k = 0; k < counts.size(); ++k) {
        const CheckResult& r = by_count[k][f].checks[c];
        const Interval& iv = r.effect.hl_interval;
        const double base = r.a_median != 0 ? 100.0 / r.a_median : std::nan("");
        const bool any = !r.paired.empty();
        row.estimate.push_back(any ? r.effect.hodges_lehmann * base : std::nan(""));
        row.lo.push_back(any && iv.valid ? iv.lo * base : std::nan(""));
        row.hi.push_back(any && iv.valid ? iv.hi * base : std::nan(""));
        md << " ";
        if (!any) {
          md << "–";
        } else {
          md << fmt(row.estimate.back(), "%+.1f") << " % ";
          if (iv.valid)
            md << "[" << fmt(row.lo.back(), "%+.1f") << ", " << fmt(row.hi.back(), "%+.1f") << "]";
          else
            md << "(too few seeds)";
          md << ", " << enum_name(r.decision);
        }
        md << " |";
      }
      md << "\n";
      fig.rows.push_back(std::move(row));
    }
  }
  md << "\n";
  if (options.figures && !fig.rows.empty()) {
    const std::string png =
        (fs::path(dir) / "figures" /
         (options.where.empty() ? std::string("seeds.png") : "seeds-" + where_label(options.where) + ".png"))
            .string();
    fs::create_directories(fs::path(png).parent_path());
    write_narrowing_figure(fig, png, options.plot);
    figure = fs::path(png).filename().string();
    md << "![seeds](figures/" << figure << ")\n\n";
  }
}

// Whether the sweep ran both variants a finding compares.
bool ran_both(const SweepIndex& index, const Finding& f) { return has_variant(index, f.a) && has_variant(index, f.b); }

void write_beyond(std::ostream& md, const std::string& dir, const SweepIndex& index, const SweepIndex& own,
                  const SweepIndex& full, const SweepStats& st, const ReportOptions& options) {
  std::vector<const Hypothesis*> hypotheses;
  for (const Hypothesis& h : beyond_thesis_hypotheses())
    if (ran_both(index, h.finding)) hypotheses.push_back(&h);
  const Finding best = best_variant_finding(index.networks());
  const bool has_best = has_variant(index, "U") && has_variant(index, "T");
  const bool walls_axis = std::any_of(full.axes.begin(), full.axes.end(),
                                      [](const GridAxis& a) { return a.key == "estimators.ball_walls"; });
  if (hypotheses.empty() && !has_best && !walls_axis) return;
  md << "## Beyond the thesis\n\n"
     << "Each hypothesis puts a new component's variant against the variant it changes one part of, judged by the "
        "rule of the Protocol. The hypotheses are a family of their own, and so is the best variant's check: Holm's "
        "adjustment runs within each.\n\n";
  const auto family_note = [&md](const std::vector<FindingResult>& rs) {
    const FamilySize f = family_size(rs);
    md << "This family: " << f.hypotheses << " hypotheses, two for each of " << f.distinct << " distinct checks ("
       << (f.checks - f.distinct) << " counted once).\n\n";
  };
  if (!hypotheses.empty()) {
    std::vector<Finding> fs_;
    for (const Hypothesis* h : hypotheses) fs_.push_back(h->finding);
    const std::vector<FindingResult> results = evaluate(st, fs_, options);
    family_note(results);
    md << "| hypothesis | comparison | verdict |\n|---|---|---|\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      md << "| " << hypotheses[i]->tag << " | " << results[i].finding.a << " vs " << results[i].finding.b << " | "
         << bold_verdict(results[i].verdict) << " |\n";
    }
    md << "\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      write_finding(md, results[i], finding_figure(dir, own, results[i].finding, options), options,
                    "Hypothesis " + hypotheses[i]->tag, "Hypothesis");
    }
  }
  if (has_best) {
    const std::vector<FindingResult> rs = evaluate(st, {best}, options);
    const FindingResult& r = rs.front();
    write_finding(md, r, finding_figure(dir, own, best, options), options, "The best variant", "Goal");
    family_note(rs);
    md << "Means and 95th percentiles, pooled over seeds (95th percentiles need runs recorded at level samples or "
          "above):\n\n"
       << "| target | network | mean T | mean U | U/T | p95 T | p95 U | U/T |\n|---|---|--:|--:|--:|--:|--:|--:|\n";
    for (const auto& n : index.networks()) {
      if (!index.has("T", n) || !index.has("U", n)) continue;
      const MeansAndTails t = means_and_tails(index.runs_of("T", n)), u = means_and_tails(index.runs_of("U", n));
      for (std::size_t i = 0; i < kNumStatistics; ++i) {
        const double mt = t.mean[i], mu = u.mean[i], pt = t.p95[i], pu = u.p95[i];
        md << "| " << stat_name(kStatistics[i]) << " | " << n << " | " << fmt(mt) << " | " << fmt(mu) << " | "
           << fmt(mu / mt, "%.2f") << " | " << fmt(pt) << " | " << fmt(pu) << " | " << fmt(pu / pt, "%.2f") << " |\n";
      }
    }
    md << "\n";
  }
  if (walls_axis) write_walls(md, full, options);
}

}  // namespace

std::string_view verdict_name(Verdict v) {
  switch (v) {
    case Verdict::agrees:
      return "agrees";
    case Verdict::differs:
      return "differs";
    case Verdict::inconclusive:
      return "inconclusive";
    case Verdict::not_run:
      return "not run";
  }
  return "?";
}

const std::vector<Finding>& thesis_findings() {
  using E = Expectation;
  static const std::vector<Finding> findings = {
      {1,
       "O",
       "P",
       "good",
       "O vs P (good network): filtering improves localization enormously; O's error spreads over the whole "
       "10.82 m field diagonal. P's twist is barely better than raw odometry. Better positions give better ball "
       "velocity.",
       {{"O", "P", "good", kSelfPose, E::lower, ""},
        {"O", "P", "good", kSelfTwist, E::similar, ""},
        {"O", "P", "good", kBallVel, E::lower, ""}}},
      {2,
       "P",
       "Q",
       "good",
       "P vs Q: the pose + twist filter is better, especially for twist (median twist error about 3x smaller); "
       "better localization slightly improves the ball too.",
       {{"P", "Q", "good", kSelfPose, E::lower, ""},
        {"P", "Q", "good", kSelfTwist, E::lower, ""},
        {"P", "Q", "good", kBallPos, E::lower, ""}}},
      {3,
       "Q",
       "R",
       "good",
       "Q vs R: ball PF slightly better than ball KF.",
       {{"Q", "R", "good", kBallPos, E::lower, ""}, {"Q", "R", "good", kBallVel, E::lower, ""}}},
      {4,
       "R",
       "RB",
       "good",
       "R vs RB: without time compensation the position errors are noticeably worse.",
       {{"R", "RB", "good", kMatePose, E::higher, ""}, {"R", "RB", "good", kBallPos, E::higher, ""}}},
      {5,
       "R",
       "S",
       "all",
       "R vs S: OOSM-PF improves ball position in the good network; the gain shrinks in medium and bad.",
       {{"R", "S", "good", kBallPos, E::lower, ""},
        {"R", "S", "medium", kBallPos, E::gain_shrinks, "good"},
        {"R", "S", "bad", kBallPos, E::gain_shrinks, "good"}}},
      {6,
       "S",
       "SB",
       "good",
       "S vs SB: optional data changes position error little and makes velocity worse (the thesis blames ignoring "
       "occlusion: unseen-ball evidence pushes particles outward and speeds them up).",
       {{"S", "SB", "good", kBallPos, E::similar, ""}, {"S", "SB", "good", kBallVel, E::higher, ""}}},
      {7,
       "S",
       "SC",
       "good",
       "S vs SC: OOSM-KF worse in position and velocity (uniform noise model again).",
       {{"S", "SC", "good", kBallPos, E::higher, ""}, {"S", "SC", "good", kBallVel, E::higher, ""}}},
      {8,
       "S",
       "SD",
       "good",
       "S vs SD: worse, close to SC.",
       {{"S", "SD", "good", kBallPos, E::higher, ""},
        {"S", "SD", "good", kBallVel, E::higher, ""},
        {"SC", "SD", "good", kBallPos, E::similar, ""},
        {"SC", "SD", "good", kBallVel, E::similar, ""}}},
      {9,
       "S",
       "T",
       "all",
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

std::vector<std::vector<FindingResult>> evaluate_cells(const std::vector<SweepIndex>& cells,
                                                       const std::vector<Finding>& findings,
                                                       const ReportOptions& options, Correction correction) {
  std::vector<std::vector<FindingResult>> out;
  out.reserve(cells.size());
  for (const SweepIndex& cell : cells) out.push_back(judge_checks(gather(cell), findings, options));
  std::vector<std::vector<FindingResult>*> groups;
  for (auto& results : out) groups.push_back(&results);
  decide_family(groups, options, correction);
  return out;
}

std::vector<FindingResult> evaluate_findings(const SweepIndex& index, const ReportOptions& options) {
  return evaluate(gather(index), thesis_findings(), options);
}

std::vector<FindingResult> evaluate_findings(const SweepIndex& index, const std::vector<Finding>& findings,
                                             const ReportOptions& options) {
  return evaluate(gather(index), findings, options);
}

const std::vector<Hypothesis>& beyond_thesis_hypotheses() {
  using E = Expectation;
  static const std::vector<Hypothesis> h = {
      {"a",
       {0,
        "SC",
        "SV",
        "good",
        "the Kalman filter lost to the particle filter (findings 3 and 7) because it assumed a uniform vision noise: "
        "with the true anisotropic, distance-dependent noise rotated into the field (SV), the OOSM Kalman filter's "
        "ball errors are lower than SC's.",
        {{"SC", "SV", "good", kBallPos, E::lower, ""},
         {"SC", "SV", "good", kBallVel, E::lower, ""},
         {"SC", "SV", "bad", kBallPos, E::lower, ""},
         {"SC", "SV", "bad", kBallVel, E::lower, ""}}}},
      {"b",
       {0,
        "SB",
        "SBO",
        "good",
        "SB's worse velocity (finding 6) comes from negative information that ignores occlusion: an observer that "
        "does not see the ball lowering only the particles it could have seen (SBO) gives a lower velocity error "
        "and no worse position.",
        {{"SB", "SBO", "good", kBallVel, E::lower, ""}, {"SB", "SBO", "good", kBallPos, E::lower, ""}}}},
      {"c",
       {0,
        "SV",
        "SI",
        "good",
        "a physical ball rolls and is kicked or bounced (docs/realism.md): an interacting-multiple-model filter with "
        "a rolling and a kicked mode (SI) tracks it better than the single-model filter with the same noise (SV). "
        "Judged in the world the sweep ran: realism-all is where it is meant.",
        {{"SV", "SI", "good", kBallPos, E::lower, ""},
         {"SV", "SI", "good", kBallVel, E::lower, ""},
         {"SV", "SI", "bad", kBallPos, E::lower, ""},
         {"SV", "SI", "bad", kBallVel, E::lower, ""}}}},
      {"d",
       {0,
        "SV",
        "SX",
        "all",
        "teammates' sightings replayed into one's own filter count the information they share twice; "
        "broadcasting estimates with their covariance and fusing them by covariance intersection (SX) loses "
        "nothing in accuracy (close to SV) while staying consistent (see Consistency).",
        {{"SV", "SX", "good", kBallPos, E::similar, ""},
         {"SV", "SX", "medium", kBallPos, E::similar, ""},
         {"SV", "SX", "bad", kBallPos, E::similar, ""}}}},
      {"e",
       {0,
        "SV",
        "SR",
        "all",
        "one-step out-of-sequence updates by retrodiction (Bar-Shalom's A1, SR) are as accurate as replaying the "
        "history (SV) at a fraction of the cost (the cost is measured apart: docs/results.md).",
        {{"SV", "SR", "good", kBallPos, E::similar, ""},
         {"SV", "SR", "medium", kBallPos, E::similar, ""},
         {"SV", "SR", "bad", kBallPos, E::similar, ""},
         {"SV", "SR", "bad", kBallVel, E::similar, ""}}}},
      {"f",
       {0,
        "T",
        "TK",
        "all",
        "KLD-sampling (TK: the particle count follows the spread, as nav2's AMCL does) localizes as well as T's "
        "fixed count at less cost.",
        {{"T", "TK", "good", kSelfPose, E::similar, ""},
         {"T", "TK", "bad", kSelfPose, E::similar, ""},
         {"T", "TK", "good", kSelfTwist, E::similar, ""}}}},
      {"g",
       {0,
        "T",
        "TE",
        "all",
        "with a known start, a map and a compass, localization is close to linear-Gaussian: an extended Kalman "
        "filter on the same pose + twist state (TE: landmarks associated by Mahalanobis distance, gated) is more "
        "accurate than T's 200 particles, own and teammates' estimates alike, at a fraction of the cost.",
        {{"T", "TE", "good", kSelfPose, E::lower, ""},
         {"T", "TE", "good", kSelfTwist, E::lower, ""},
         {"T", "TE", "good", kMatePose, E::lower, ""},
         {"T", "TE", "bad", kMatePose, E::lower, ""},
         {"T", "TE", "bad", kMateTwist, E::lower, ""}}}},
  };
  return h;
}

std::vector<Finding> baseline_findings(const std::string& baseline, const std::vector<std::string>& variants,
                                       const std::vector<std::string>& networks) {
  std::vector<Finding> out;
  for (const std::string& v : variants) {
    if (v == baseline) continue;
    Finding f{0,
              baseline,
              v,
              "all",
              v + " has a lower median than " + baseline + " for every target kind, quantity and network.",
              {}};
    for (const auto& n : networks)
      for (const Statistic& s : kStatistics) f.checks.push_back({baseline, v, n, s, Expectation::lower, ""});
    out.push_back(std::move(f));
  }
  return out;
}

Finding best_variant_finding(const std::vector<std::string>& networks) {
  Finding f{0,
            "T",
            "U",
            "all",
            "U, made of what measurably helps, has a lower median than T for every target kind, quantity and network.",
            {}};
  for (const auto& n : networks)
    for (const Statistic& s : kStatistics) f.checks.push_back({"T", "U", n, s, Expectation::lower, ""});
  return f;
}

FamilySize family_size(const std::vector<FindingResult>& results) {
  FamilySize f;
  for (const auto& fr : results) {
    for (const auto& c : fr.checks) {
      if (c.paired.empty()) continue;
      ++f.checks;
      if (c.same_as.empty()) ++f.distinct;
    }
  }
  f.hypotheses = 2 * f.distinct;
  return f;
}

namespace {

// "1–20" or "1–5, 7, 1001–1003".
std::string seed_ranges(const std::vector<std::uint64_t>& sorted) {
  std::string out;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(sorted[i]);
    if (j > i) out += "–" + std::to_string(sorted[j]);
    i = j + 1;
  }
  return out;
}

// The fewest seeds whose smallest two-sided signed-rank p, 2^(1 - n), survives Holm's first step
// over h hypotheses at alpha; `one_sided`: the equivalence p, whose smallest is 2^-n.
int fewest_seeds(std::size_t h, double alpha, bool one_sided = false) {
  int n = 1;
  while (n < 64 && std::ldexp(1.0, (one_sided ? 0 : 1) - n) * static_cast<double>(std::max<std::size_t>(h, 1)) >= alpha)
    ++n;
  return n;
}

}  // namespace

void write_protocol(std::ostream& md, const SweepIndex& index, const std::vector<FindingResult>& results,
                    const ReportOptions& options, Correction correction, std::size_t points) {
  std::set<std::uint64_t> seeds;
  for (const auto& r : index.runs) seeds.insert(r.seed);
  // Seeds per variant and network, within one cell (one point of a design).
  const auto [fewest, most] = index.seeds_per_cell();
  const std::vector<std::uint64_t> sorted(seeds.begin(), seeds.end());
  std::vector<std::uint64_t> tuning;
  for (std::uint64_t s : sorted)
    if (s >= kTuningSeeds.first && s <= kTuningSeeds.last) tuning.push_back(s);
  const FamilySize fam = family_size(results);
  const std::string alpha = fmt(options.alpha, "%.2g");
  md << "## Protocol\n\n"
     << "- **Seeds:** " << seed_ranges(sorted) << " ("
     << (fewest == most ? std::to_string(most) : std::to_string(fewest) + " to " + std::to_string(most))
     << " per variant and network" << (points > 1 ? " at each point" : "") << "). The tuning split, seeds "
     << kTuningSeeds.first << "–" << kTuningSeeds.last << " (docs/tuning.md), is disjoint from the evaluation: ";
  if (tuning.empty()) {
    md << "none of these seeds is in it.\n";
  } else {
    md << "**seeds " << seed_ranges(tuning) << " of this sweep are tuning seeds**: its verdicts judge on data that "
       << "chose the defaults.\n";
  }
  md << "- **Unit:** a run. Samples within a run are autocorrelated, so each check pairs the two variants' per-run "
        "medians by seed (a seed fixes the truth and the sensor noise): Δ_k = B_k − A_k; a \"gain shrinks\" check "
        "takes Δ_k = (gain of B over A on the network) − (that gain on the reference network).\n"
     << "- **Test:** the Wilcoxon signed-rank test, exact (tied |Δ ∓ m| over their midranks; a Δ equal to ±m carries "
        "no sign), against the practical margin m = "
     << fmt(100.0 * options.margin, "%.3g")
     << " % of A's median on the judged network (`--margin`): a direction (B lower or higher than A by more than "
        "m, two-sided) and equivalence (|δ| < m, two one-sided tests).\n"
     << "- **Correction:** ";
  if (correction == Correction::holm) {
    md << "Holm's step-down over the family's " << fam.hypotheses << " hypotheses (two for each of " << fam.distinct
       << " distinct checks; " << (fam.checks - fam.distinct)
       << " checks with the numbers of an earlier one, as own localization on every network, are counted once), "
          "family-wise error rate "
       << alpha
       << " (`--alpha`). With n seeds the smallest two-sided p is 2^(1-n) and the smallest equivalence p 2^-n: a "
          "family this size decides no direction with fewer than "
       << fewest_seeds(fam.hypotheses, options.alpha) << " seeds and no equivalence with fewer than "
       << fewest_seeds(fam.hypotheses, options.alpha, true) << ".\n";
  } else {
    md << "Benjamini and Hochberg's step-up over the " << fam.hypotheses << " hypotheses of all " << points
       << " points of the design (two for each of " << fam.distinct << " distinct checks";
    if (fam.checks > fam.distinct)
      md << "; " << (fam.checks - fam.distinct)
         << " checks with the numbers of an earlier one of their point are counted once";
    md << "): false discovery rate " << alpha
       << " (`--alpha`), the expected share of wrong decisions among those made, for independent or positively "
          "dependent p-values (a check's direction and equivalence hypotheses are dependent the other way: at most "
          "one of the two is small). The k-th smallest p decides where it is at most k "
       << alpha << " / " << fam.hypotheses
       << ": with n seeds the smallest two-sided p is 2^(1-n), and at most half the hypotheses can be small, so "
          "no direction is decided with fewer than "
       << fewest_seeds(2, options.alpha) << " seeds, and a lone strong effect among many nulls needs "
       << fewest_seeds(fam.hypotheses, options.alpha) << ".\n";
  }
  md << "- **Rule:** \"lower\" or \"higher\" where the adjusted direction p is below " << alpha
     << ", else \"equivalent\" where the adjusted equivalence p is, else \"inconclusive\". A claim \"B lower than "
        "A\" agrees when the decision is lower and differs when it is higher or equivalent (no practical gain); "
        "\"higher\" is the mirror image; \"close to\" agrees when equivalent and differs when lower or higher; "
        "\"gain shrinks\" agrees when lower and differs when higher or equivalent. A finding agrees when all its "
        "checks agree and differs when any "
        "differs. The rule is the project's (docs/thesis.md states none).\n\n";
}

namespace {

// The report's title, its runs and the code that made them.
void write_header(std::ostream& md, const std::string& dir, const SweepIndex& index, const ReportOptions& options) {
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
  // The code behind every number below (eval/provenance.hpp).
  {
    std::map<std::string, std::vector<std::string>> by_code;  // code -> variants
    for (const auto& v : variants) {
      const auto it = index.made_by.find(v);
      by_code[it == index.made_by.end() ? std::string("unknown code") : it->second].push_back(v);
    }
    md << "Made by ";
    if (by_code.size() == 1) {
      md << by_code.begin()->first << ".";
    } else {
      bool first = true;
      for (const auto& [code, vs] : by_code) {
        md << (first ? "" : "; ") << code << " (";
        for (std::size_t i = 0; i < vs.size(); ++i) md << (i ? ", " : "") << vs[i];
        md << ")";
        first = false;
      }
      md << ".";
    }
    md << "\n\n";
  }
}

// The findings a report judges: the thesis's, or with --baseline V every other variant of `index`
// against V (an InputError naming DIR when V is not one of its variants).
std::vector<Finding> report_findings(const std::string& dir, const SweepIndex& index, const ReportOptions& options) {
  if (options.baseline.empty()) return thesis_findings();
  if (!index.has_variant(options.baseline)) {
    std::string list;
    for (const auto& v : index.variants()) list += (list.empty() ? "" : ", ") + v;
    throw InputError("--baseline " + options.baseline + ": not a variant of the sweep in " + dir + "; it has " + list);
  }
  return baseline_findings(options.baseline, index.variants(), index.networks());
}

// The report of a design of points: the findings (or every variant against --baseline) at every
// point, with the sweeps of the same design in options.robustness pooled (study/worlds.hpp).
std::string write_worlds_report(const std::string& dir, const ReportOptions& options) {
  std::vector<std::string> folders{dir};
  folders.insert(folders.end(), options.robustness.begin(), options.robustness.end());
  const SweepIndex pooled = pool_design(folders, options.reuse_stale);
  if (pooled.runs.empty()) throw InputError((fs::path(dir) / "runs").string() + ": no finished runs");
  const Worlds worlds = judge_worlds(pooled, folders, report_findings(dir, pooled, options), options);
  std::vector<FindingResult> all;
  for (const auto& point : worlds.results) all.insert(all.end(), point.begin(), point.end());
  std::ostringstream md;
  write_header(md, dir, pooled, options);
  write_protocol(md, pooled, all, options, Correction::false_discovery_rate, worlds.points());
  write_worlds(md, dir, worlds, options);
  write_worlds_csv((fs::path(dir) / "worlds.csv").string(), worlds);
  const std::string path = (fs::path(dir) / "report.md").string();
  write_file_atomically(path, md.str());
  return path;
}

}  // namespace

std::string write_report(const std::string& dir, const ReportOptions& options) {
  // A design of points is judged at every point (a slice of one point, as any cell).
  if (options.where.empty() && fs::exists(fs::path(dir) / kSweepFile) && read_sweep_definition(dir).design_points())
    return write_worlds_report(dir, options);
  const SweepIndex scanned = scan_sweep(dir, options.reuse_stale);
  // A one-at-a-time sweep is judged at its baseline, with the runs of the sweeps it is given.
  // A point of a design is judged with the runs of the sweeps of its design, as the design is.
  const bool one_at_a_time = scanned.grid && scanned.grid->one_at_a_time();
  const bool design_points = scanned.grid && scanned.grid->design_points();
  std::vector<std::string> study;
  if (one_at_a_time || design_points) study.push_back(dir);
  study.insert(study.end(), options.robustness.begin(), options.robustness.end());
  const SweepIndex full = one_at_a_time || design_points ? pool_design(study, options.reuse_stale) : scanned;
  const SweepIndex index = select_runs(full, at_baseline(full, options.where));
  // The comparison figures draw from DIR's own runs only.
  const SweepIndex own =
      one_at_a_time || design_points ? select_runs(scanned, at_baseline(scanned, options.where)) : index;
  require_one_cell(index, "report");
  if (index.runs.empty()) throw InputError((fs::path(dir) / "runs").string() + ": no finished runs");
  const SweepStats st = gather(index);
  // --baseline: the sweep's variants against one of them, instead of the thesis's findings.
  const bool against_baseline = !options.baseline.empty();
  const std::vector<Finding> findings = report_findings(dir, index, options);
  const std::vector<FindingResult> results = evaluate(st, findings, options);
  // The robustness of the verdicts, for the whole design (not for one of its cells).
  Robustness robustness;
  if (!study.empty() && options.where.empty() && !against_baseline) {
    robustness = judge_robustness(one_at_a_time ? full : pool_design(study, options.reuse_stale), study,
                                  thesis_findings(), options);
  }
  const bool robust = !robustness.axes.empty();

  // The figures of the nine comparisons, where the sweep holds both variants.
  std::vector<std::string> figures(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) figures[i] = finding_figure(dir, own, results[i].finding, options);

  std::ostringstream md;
  write_header(md, dir, index, options);
  write_protocol(md, index, results, options);
  md << "## Method\n\n"
     << "- Errors (docs/thesis.md §6), sampled every reporting period from every robot's world model: position and "
        "velocity "
        "are Euclidean distances; a pose error is sqrt(|dp|^2 + |e^{i dtheta} - 1|^2 I/M) and a twist error "
        "sqrt(|dv|^2 + domega^2 I/M), with I/M = inertia_ratio r^2 (r the robot radius), i.e. RMS distances over "
        "the robot's body.\n"
     << "- Quartiles and medians: linear interpolation between order statistics (R's type 7).\n"
     << "- Each check's row: the pooled medians of A and B and their ratio; the paired effect Δ = B − A over seeds "
        "as the Hodges-Lehmann estimate (the median of the Walsh averages) with its exact signed-rank interval, "
        "absolute and relative to A's median; the margin; the two p-values before and after Holm's adjustment; the "
        "decision and the verdict. Words like \"enormously\" or \"3x\" are not judged: compare the B/A column.\n\n";

  if (against_baseline) {
    md << "## Against the baseline " << options.baseline << "\n\n"
       << "Each variant (B) against " << options.baseline << " (A), paired by seed, on every network both ran: "
       << "\"agrees\" where B is lower by more than the margin, by the rule above; the checks are counted by decision, "
          "a "
          "check with the numbers of an earlier one (own localization on another network) once.\n\n";
    md << "| variant | verdict | checks lower | checks higher | equivalent | inconclusive | counted once |\n"
       << "|---|---|--:|--:|--:|--:|--:|\n";
    for (const FindingResult& fr : results) {
      std::size_t lower = 0, higher = 0, same = 0, open = 0, repeated = 0;
      for (const CheckResult& c : fr.checks) {
        if (!c.same_as.empty()) {
          ++repeated;
          continue;
        }
        if (c.verdict == Verdict::not_run) continue;
        lower += c.decision == Decision::lower;
        higher += c.decision == Decision::higher;
        same += c.decision == Decision::equivalent;
        open += c.decision == Decision::inconclusive;
      }
      md << "| " << fr.finding.b << " | " << bold_verdict(fr.verdict) << " | " << lower << " | " << higher << " | "
         << same << " | " << open << " | " << repeated << " |\n";
    }
    md << "\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      write_finding(md, results[i], figures[i], options, results[i].finding.b, "Claim");
    }
  } else {
    md << "## Findings of the thesis (docs/thesis.md §7)\n\n";
    md << "| finding | comparison | verdict |"
       << (robust ? " holds over the unstated parameters (Robustness of the verdicts) |" : "") << "\n|--:|---|---|"
       << (robust ? "---|" : "") << "\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const FindingResult& fr = results[i];
      md << "| " << fr.finding.number << " | " << fr.finding.a << " vs " << fr.finding.b << " | "
         << bold_verdict(fr.verdict) << " |";
      if (robust) md << " " << holds_over(robustness, i) << " |";
      md << "\n";
    }
    md << "\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      write_finding(md, results[i], figures[i], options, "Finding " + std::to_string(results[i].finding.number),
                    "Claim (docs/thesis.md §7)");
    }
  }
  write_narrowing(md, dir, index, st, findings, results, options);
  if (robust) write_robustness(md, dir, robustness, results, options);
  write_consistency(md, dir, index, st, options);
  if (!against_baseline) write_beyond(md, dir, index, own, full, st, options);
  write_summary_tables(md, index, st);
  write_opponent_tables(md, index, st);

  const std::string path = (fs::path(dir) / (options.where.empty() ? std::string("report.md")
                                                                   : "report-" + where_label(options.where) + ".md"))
                               .string();
  write_file_atomically(path, md.str());
  return path;
}

}  // namespace wmsim
