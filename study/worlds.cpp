#include "study/worlds.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "study/plot.hpp"
#include "study/text.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

// A value as a table prints it: a YAML list as "a list of N" (a team, say), else the text.
std::string value_label(const std::string& v) {
  if (v.empty() || v.front() != '[') return v;
  try {
    const YAML::Node node = YAML::Load(v);
    if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  } catch (const YAML::Exception&) {
    // not YAML after all: printed as it is
  }
  return v;
}

// "that agrees", "that differs", "inconclusive": what a share is of.
std::string share_of(Verdict v) {
  return v == Verdict::inconclusive ? std::string("inconclusive") : "that " + std::string(verdict_name(v));
}

std::string pct(std::size_t k, std::size_t n) {
  return n ? fmt(100.0 * static_cast<double>(k) / n, "%.0f") + " %" : "–";
}

// Finding f's most common verdict over the points (ties: agrees, differs, inconclusive in turn).
Verdict modal_verdict(const Worlds& w, std::size_t f) {
  Verdict best = Verdict::agrees;
  std::size_t most = 0;
  for (Verdict v : {Verdict::agrees, Verdict::differs, Verdict::inconclusive}) {
    if (w.count(f, v) > most) {
      most = w.count(f, v);
      best = v;
    }
  }
  return best;
}

// How many of `points` judge finding f `v`, and how many were judged at all.
std::pair<std::size_t, std::size_t> judging(const Worlds& w, std::size_t f, const std::vector<std::size_t>& points,
                                            Verdict v) {
  std::size_t hits = 0, judged = 0;
  for (std::size_t p : points) {
    const Verdict here = w.results[p][f].verdict;
    if (here == Verdict::not_run) continue;
    ++judged;
    hits += here == v;
  }
  return {hits, judged};
}

bool varies(const Worlds& w, std::size_t f) {
  std::set<Verdict> seen;
  for (const auto& point : w.results)
    if (point[f].verdict != Verdict::not_run) seen.insert(point[f].verdict);
  return seen.size() > 1;
}

// The spread of the share judging `v` across a key's groups (largest minus smallest), 0..1.
double spread(const Worlds& w, std::size_t f, const KeyGroups& g, Verdict v) {
  double lo = 1, hi = 0;
  for (const auto& points : g.groups) {
    const auto [hits, judged] = judging(w, f, points, v);
    if (!judged) continue;
    const double s = static_cast<double>(hits) / static_cast<double>(judged);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return hi >= lo ? hi - lo : 0.0;
}

// The check of finding f whose verdict varies most over the points (the most points away from its
// own most common verdict; the first of a tie): the one its figure draws.
std::size_t figure_check(const Worlds& w, std::size_t f) {
  std::size_t best = 0, most = 0;
  for (std::size_t c = 0; c < w.findings[f].checks.size(); ++c) {
    std::map<Verdict, std::size_t> counts;
    std::size_t judged = 0;
    for (const auto& point : w.results) {
      if (point[f].checks[c].verdict == Verdict::not_run) continue;
      ++counts[point[f].checks[c].verdict];
      ++judged;
    }
    std::size_t modal = 0;
    for (const auto& kv : counts) modal = std::max(modal, kv.second);
    if (judged - modal > most) {
      most = judged - modal;
      best = c;
    }
  }
  return best;
}

double relative_pct(const CheckResult& c) {
  return !c.paired.empty() && c.a_median != 0 ? 100.0 * c.effect.hodges_lehmann / c.a_median : std::nan("");
}

}  // namespace

std::size_t Worlds::count(std::size_t f, Verdict v) const {
  std::size_t n = 0;
  for (const auto& point : results) n += point[f].verdict == v;
  return n;
}

Worlds judge_worlds(const SweepIndex& pooled, const std::vector<std::string>& folders,
                    const std::vector<Finding>& findings, const ReportOptions& options) {
  if (!pooled.grid || !pooled.grid->design_points())
    throw InputError(pooled.dir + ": not a design of points (sweep it with --design lhs:N)");
  Worlds w;
  w.folders = folders;
  w.design = pooled.grid->points;
  w.findings = findings;
  w.runs = pooled.runs.size();
  w.seeds = pooled.seeds_per_cell().second;
  std::map<std::size_t, std::vector<SweepJob>> by_cell;
  for (const SweepJob& job : pooled.runs) by_cell[job.cell].push_back(job);
  std::vector<SweepIndex> cells;
  for (auto& [cell, jobs] : by_cell) {
    SweepIndex sub;
    sub.dir = pooled.dir;
    sub.grid = pooled.grid;
    sub.axes = pooled.axes;
    sub.made_by = pooled.made_by;
    sub.runs = std::move(jobs);
    cells.push_back(std::move(sub));
    w.cells.push_back(cell);
  }
  for (const GridAxis& axis : pooled.grid->axes) {
    GridAxis key{axis.key, {}};
    for (std::size_t c : w.cells) key.values.push_back(axis.values[c]);
    w.keys.push_back(std::move(key));
  }
  w.results = evaluate_cells(cells, findings, options, Correction::false_discovery_rate);
  return w;
}

KeyGroups key_groups(const GridAxis& key) {
  KeyGroups g;
  std::vector<double> x;
  for (const std::string& v : key.values) {
    const auto n = axis_number(v);
    if (!n) {
      x.clear();
      break;
    }
    x.push_back(*n);
  }
  if (!x.empty() && x.size() == key.values.size()) {
    std::vector<double> sorted = x;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    const double m = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    if (sorted.front() < sorted.back()) {
      g.numeric = true;
      g.median = m;
      g.lo = sorted.front();
      g.hi = sorted.back();
      g.labels = {"below " + fmt(m, "%.3g"), fmt(m, "%.3g") + " or more"};
      g.groups.resize(2);
      for (std::size_t i = 0; i < n; ++i) g.groups[x[i] < m ? 0 : 1].push_back(i);
      return g;
    }
  }
  // Levels (or a key that holds one number): a group per value, in order of first appearance.
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < key.values.size(); ++i) {
    auto [it, fresh] = index.emplace(key.values[i], g.labels.size());
    if (fresh) {
      g.labels.push_back(value_label(key.values[i]));
      g.groups.emplace_back();
    }
    g.groups[it->second].push_back(i);
  }
  // Two values a table would print alike ("a list of 3" twice) get their order of appearance.
  std::map<std::string, int> seen;
  for (const std::string& l : g.labels) ++seen[l];
  std::map<std::string, int> nth;
  for (std::string& l : g.labels)
    if (seen[l] > 1) l += " (" + std::to_string(++nth[l]) + ")";
  return g;
}

void write_worlds_csv(const std::string& path, const Worlds& w) {
  std::ostringstream out;
  out << "point";
  for (const GridAxis& k : w.keys) out << "," << csv_field(k.key);
  out << ",finding,check,network,n,effect,lo,hi,relative,margin,p_direction,p_equivalence,q_direction,"
         "q_equivalence,decision,verdict,finding_verdict\n";
  const auto num = [](double x) { return std::isfinite(x) ? fmt(x, "%.9g") : std::string(); };
  for (std::size_t p = 0; p < w.points(); ++p) {
    for (std::size_t f = 0; f < w.findings.size(); ++f) {
      const FindingResult& fr = w.results[p][f];
      for (const CheckResult& c : fr.checks) {
        out << w.cells[p] + 1;  // the design's point, counted from 1
        for (const GridAxis& k : w.keys) out << "," << csv_field(k.values[p]);
        const bool judged = !c.paired.empty();
        out << "," << csv_field(finding_label(fr.finding)) << "," << csv_field(describe_check(c.check)) << ","
            << c.check.network << "," << c.paired.size() << "," << (judged ? num(c.effect.hodges_lehmann) : "") << ","
            << (judged && c.effect.hl_interval.valid ? num(c.effect.hl_interval.lo) : "") << ","
            << (judged && c.effect.hl_interval.valid ? num(c.effect.hl_interval.hi) : "") << ","
            << (judged ? num(relative_pct(c) / 100.0) : "") << "," << (judged ? num(c.margin) : "") << ","
            << (judged ? num(c.tests.direction()) : "") << "," << (judged ? num(c.tests.equivalence()) : "") << ","
            << (judged ? num(c.adjusted_direction) : "") << "," << (judged ? num(c.adjusted_equivalence) : "") << ","
            << (judged ? std::string(enum_name(c.decision)) : "") << ","
            << csv_field(std::string(verdict_name(c.verdict))) << ","
            << csv_field(std::string(verdict_name(fr.verdict))) << "\n";
      }
    }
  }
  write_file_atomically(path, out.str());
}

void write_worlds(std::ostream& md, const std::string& dir, const Worlds& w, const ReportOptions& options) {
  md << "## The findings across worlds\n\n"
     << "Every finding judged at each of the " << w.points() << " points of the design (" << w.design << "; " << w.runs
     << " finished runs, " << w.seeds << " seeds per variant, network and point";
  if (w.folders.size() > 1) {
    md << ", pooled from ";
    for (std::size_t i = 0; i < w.folders.size(); ++i) md << (i ? " and " : "") << "`" << w.folders[i] << "`";
  }
  md << ") by the rule of the Protocol, each point's runs apart, the false discovery rate held over all points "
        "together. The design's keys and the range of their values:\n\n| key | values |\n|---|---|\n";
  std::vector<KeyGroups> groups;
  for (const GridAxis& k : w.keys) {
    groups.push_back(key_groups(k));
    const KeyGroups& g = groups.back();
    md << "| " << short_key(k.key) << " | ";
    if (g.numeric) {
      md << fmt(g.lo, "%.4g") << " to " << fmt(g.hi, "%.4g") << " (median " << fmt(g.median, "%.3g") << ")";
    } else {
      for (std::size_t l = 0; l < g.labels.size(); ++l)
        md << (l ? ", " : "") << g.labels[l] << " (" << g.groups[l].size() << " points)";
    }
    md << " |\n";
  }
  md << "\n";

  md << "### The share of worlds where each verdict holds\n\n"
     << "| finding | agrees | differs | inconclusive | not run | moves most with |\n|---|--:|--:|--:|--:|---|\n";
  for (std::size_t f = 0; f < w.findings.size(); ++f) {
    const std::size_t run = w.points() - w.count(f, Verdict::not_run);
    md << "| " << finding_label(w.findings[f]);
    for (Verdict v : {Verdict::agrees, Verdict::differs, Verdict::inconclusive}) {
      const std::size_t k = w.count(f, v);
      md << " | " << k << " (" << pct(k, run) << ")";
    }
    md << " | " << w.count(f, Verdict::not_run) << " | ";
    if (!varies(w, f)) {
      md << "– (the same verdict at every point) |\n";
      continue;
    }
    const Verdict modal = modal_verdict(w, f);
    std::size_t best = 0;
    double best_spread = -1;
    for (std::size_t k = 0; k < w.keys.size(); ++k) {
      const double s = spread(w, f, groups[k], modal);
      if (s > best_spread) {
        best_spread = s;
        best = k;
      }
    }
    if (best_spread <= 0) {
      md << "none (the same share " << share_of(modal) << " on both sides of every key) |\n";
      continue;
    }
    md << short_key(w.keys[best].key) << " (share " << share_of(modal) << ": ";
    for (std::size_t l = 0; l < groups[best].groups.size(); ++l) {
      const auto [hits, judged] = judging(w, f, groups[best].groups[l], modal);
      md << (l ? ", " : "") << pct(hits, judged) << " " << groups[best].labels[l];
    }
    md << ") |\n";
  }
  md << "\n";

  md << "### Where each finding flips\n\n"
     << "For each finding whose verdict is not the same at every point, and each key: the share of the points "
        "with the finding's most common verdict (named under the finding), among the points below the key's median "
        "value and among the others (for a key of levels, at each level). A share that differs much between the "
        "halves marks a key the verdict depends on; with "
     << w.points() << " points a share is known to about ±"
     << fmt(100.0 * 1.96 * std::sqrt(0.25 / std::max<double>(1.0, 0.5 * static_cast<double>(w.points()))), "%.0f")
     << " points at worst (a binomial share of half the points). Every point's checks: `worlds.csv`.\n\n";
  bool any = false;
  for (std::size_t f = 0; f < w.findings.size(); ++f) {
    if (!varies(w, f)) continue;
    if (!any) {
      md << "| key |";
      for (std::size_t g = 0; g < w.findings.size(); ++g)
        if (varies(w, g))
          md << " " << finding_label(w.findings[g]) << ": " << verdict_name(modal_verdict(w, g)) << " |";
      md << "\n|---|";
      for (std::size_t g = 0; g < w.findings.size(); ++g)
        if (varies(w, g)) md << "---|";
      md << "\n";
      any = true;
    }
  }
  if (any) {
    for (std::size_t k = 0; k < w.keys.size(); ++k) {
      md << "| " << short_key(w.keys[k].key) << " |";
      for (std::size_t f = 0; f < w.findings.size(); ++f) {
        if (!varies(w, f)) continue;
        md << " ";
        const Verdict modal = modal_verdict(w, f);
        for (std::size_t l = 0; l < groups[k].groups.size(); ++l) {
          const auto [hits, judged] = judging(w, f, groups[k].groups[l], modal);
          md << (l ? " / " : "") << pct(hits, judged);
        }
        md << " |";
      }
      md << "\n";
    }
    md << "\nEach cell: ";
    md << "lower half / upper half for a key of numbers; the levels in the order of the keys' table above.\n\n";
  } else {
    md << "Every finding has the same verdict at every point.\n\n";
  }

  if (!options.figures) return;
  for (std::size_t f = 0; f < w.findings.size(); ++f) {
    if (!varies(w, f)) continue;
    const Finding& finding = w.findings[f];
    const std::size_t c = figure_check(w, f);
    WorldsFigure fig;
    fig.title = "Finding " + finding_label(finding) + " at the " + std::to_string(w.points()) +
                " points of the design: " + describe_check(finding.checks[c]) + " (" + finding.checks[c].network +
                "), each point marked by the finding's verdict";
    fig.y_label = "effect B - A, % of A's median";
    fig.margin_pct = 100.0 * options.margin;
    for (std::size_t k = 0; k < w.keys.size(); ++k) {
      WorldsPanel panel;
      panel.key = short_key(w.keys[k].key);
      const KeyGroups& g = groups[k];
      panel.x.assign(w.points(), 0.0);
      if (g.numeric) {
        for (std::size_t p = 0; p < w.points(); ++p) panel.x[p] = *axis_number(w.keys[k].values[p]);
      } else {
        panel.levels = g.labels;
        for (std::size_t l = 0; l < g.groups.size(); ++l)
          for (std::size_t p : g.groups[l]) panel.x[p] = static_cast<double>(l);
      }
      fig.panels.push_back(std::move(panel));
    }
    for (std::size_t p = 0; p < w.points(); ++p) {
      fig.effect_pct.push_back(relative_pct(w.results[p][f].checks[c]));
      fig.verdicts.emplace_back(verdict_name(w.results[p][f].verdict));
    }
    const std::string name =
        "worlds-" + (finding.number ? std::to_string(finding.number) : finding.a + "-" + finding.b) + ".png";
    const fs::path png = fs::path(dir) / "figures" / name;
    fs::create_directories(png.parent_path());
    write_worlds_figure(fig, png.string(), options.plot);
    md << "![finding " << finding_label(finding) << " across worlds](figures/" << name << ")\n\n";
  }
}

}  // namespace wmsim
