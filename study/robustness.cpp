#include "study/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <tuple>

#include "base/errors.hpp"
#include "study/plot.hpp"
#include "study/text.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

bool same_summary(const Summary& a, const Summary& b) {
  const auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.n == b.n && same(a.min, b.min) && same(a.q1, b.q1) && same(a.median, b.median) && same(a.q3, b.q3) &&
         same(a.max, b.max) && same(a.mean, b.mean);
}

// Whether the numbers a finding is judged by are the same in two cells.
bool same_numbers(const FindingResult& x, const FindingResult& y) {
  if (x.checks.size() != y.checks.size()) return false;
  for (std::size_t i = 0; i < x.checks.size(); ++i) {
    const CheckResult &a = x.checks[i], &b = y.checks[i];
    if (a.verdict != b.verdict || !same_summary(a.pooled_a, b.pooled_a) || !same_summary(a.pooled_b, b.pooled_b) ||
        a.paired != b.paired) {
      return false;
    }
  }
  return true;
}

// The verdicts along an axis as runs of equal verdicts: "agrees at 25–200, differs at 400–1000".
std::string verdict_runs(const RobustnessAxis& axis, std::size_t f) {
  std::string out;
  const auto& row = axis.results[f];
  for (std::size_t i = 0; i < row.size();) {
    std::size_t j = i;
    while (j + 1 < row.size() && row[j + 1].verdict == row[i].verdict) ++j;
    out += (out.empty() ? "" : ", ") + std::string(verdict_name(row[i].verdict)) + " at " + value_range(axis, i, j);
    i = j + 1;
  }
  return out;
}

// The figure of finding f's flips along an axis: a panel per check whose verdict changes.
RobustnessFigure flip_figure(const Finding& finding, const RobustnessAxis& axis, std::size_t f) {
  RobustnessFigure fig;
  fig.title = "Finding " + finding_label(finding) + " against " + axis.key +
              "\nmedians (lines) and quartiles (bands) pooled over seeds; under each value the finding's verdict, "
              "dashed where it "
              "flips\nat the top, each check's verdict: ✓ agrees, ✗ differs, ? inconclusive";
  fig.x_label = axis.key;
  fig.xs = axis.values;
  fig.baseline = axis.baseline;
  const auto& row = axis.results[f];
  for (const FindingResult& fr : row) fig.verdicts.emplace_back(verdict_name(fr.verdict));
  for (std::size_t k = 1; k < row.size(); ++k) {
    if (row[k].verdict != row[k - 1].verdict) fig.flips.push_back(k);
  }
  for (std::size_t c = 0; c < finding.checks.size(); ++c) {
    const bool changes = std::any_of(row.begin(), row.end(), [&](const FindingResult& fr) {
      return fr.checks[c].verdict != row.front().checks[c].verdict;
    });
    if (!changes) continue;
    const FindingCheck& check = finding.checks[c];
    RobustnessPanel p;
    p.title = std::string(target_kind_name(check.statistic.kind)) + " " +
              std::string(quantity_name(check.statistic.quantity)) + ", " + check.network + " network";
    p.statistic = check.statistic;
    p.series = {check.a, check.b};
    for (const FindingResult& fr : row) {
      p.values[0].push_back(fr.checks[c].pooled_a);
      p.values[1].push_back(fr.checks[c].pooled_b);
      p.verdicts.emplace_back(verdict_name(fr.checks[c].verdict));
    }
    fig.panels.push_back(std::move(p));
  }
  return fig;
}

}  // namespace

bool RobustnessAxis::holds_everywhere(std::size_t f) const {
  const auto& row = results[f];
  return std::all_of(row.begin(), row.end(),
                     [&](const FindingResult& r) { return r.verdict == row[baseline].verdict; });
}

bool RobustnessAxis::checks_change(std::size_t f) const {
  const auto& row = results[f];
  for (const FindingResult& r : row) {
    for (std::size_t c = 0; c < r.checks.size(); ++c) {
      if (r.checks[c].verdict != row[baseline].checks[c].verdict) return true;
    }
  }
  return false;
}

std::pair<std::size_t, std::size_t> RobustnessAxis::holding_range(std::size_t f) const {
  const auto& row = results[f];
  std::size_t lo = baseline, hi = baseline;
  while (lo > 0 && row[lo - 1].verdict == row[baseline].verdict) --lo;
  while (hi + 1 < row.size() && row[hi + 1].verdict == row[baseline].verdict) ++hi;
  return {lo, hi};
}

SweepIndex pool_design(const std::vector<std::string>& folders, bool allow_mixed_code) {
  if (folders.empty()) throw InputError("--robustness: no sweep folder given");
  SweepIndex pooled;
  std::set<std::tuple<std::string, std::string, std::size_t, std::uint64_t>> seen;
  for (const std::string& dir : folders) {
    SweepIndex index = scan_sweep(dir, allow_mixed_code);
    if (!index.grid || !(index.grid->one_at_a_time() || index.grid->design_points())) {
      throw InputError("--robustness " + dir +
                       ": neither a one-at-a-time sweep nor a design of points (sweep it with --vary KEY=V1,V2,... or "
                       "--design lhs:N)");
    }
    if (pooled.grid) {
      const SweepGrid &a = *pooled.grid, &b = *index.grid;
      if (a.axes != b.axes || a.baseline != b.baseline || a.points != b.points) {
        throw InputError("--robustness " + dir + ": its " + (b.design_points() ? "design's points" : "--vary axes") +
                         ", values or baselines differ from those of " + folders.front() +
                         "; pooled sweeps must share one design");
      }
    } else {
      pooled.dir = dir;
      pooled.grid = index.grid;
      pooled.axes = index.axes;
    }
    for (SweepJob& job : index.runs) {
      if (seen.emplace(job.variant(), job.network(), job.cell, job.seed).second) pooled.runs.push_back(std::move(job));
    }
    for (std::string& u : index.unfinished) pooled.unfinished.push_back(dir + "/runs/" + u);
  }
  pooled.made_by = runs_made_by(pooled.runs, allow_mixed_code);
  return pooled;
}

Robustness judge_robustness(const std::vector<std::string>& folders, const std::vector<Finding>& findings,
                            const ReportOptions& options) {
  return judge_robustness(pool_design(folders, options.reuse_stale), folders, findings, options);
}

Robustness judge_robustness(const SweepIndex& index, const std::vector<std::string>& folders,
                            const std::vector<Finding>& findings, const ReportOptions& options) {
  if (!index.grid || !index.grid->one_at_a_time()) {
    throw InputError("--robustness " + (folders.empty() ? index.dir : folders.front()) +
                     ": a design of points is judged by reporting on it: wmsim report DIR [--robustness DIR2] with "
                     "DIR and DIR2 sweeps of that design");
  }
  Robustness r;
  r.folders = folders;
  r.findings = findings;
  r.runs = index.runs.size();
  r.seeds = index.seeds_per_cell().second;
  std::vector<FindingResult> judged, baseline_results;
  bool baseline_judged = false;
  for (std::size_t a = 0; a < index.axes.size(); ++a) {
    RobustnessAxis axis;
    axis.key = index.axes[a].key;
    axis.values = index.values_of(axis.key);
    const std::string& base = index.grid->baseline[a];
    if (std::find(axis.values.begin(), axis.values.end(), base) == axis.values.end()) continue;  // baseline unfinished
    order_axis_values(axis.values);
    axis.baseline =
        static_cast<std::size_t>(std::find(axis.values.begin(), axis.values.end(), base) - axis.values.begin());
    axis.results.assign(findings.size(), {});
    for (const std::string& value : axis.values) {
      // The baseline cell lies on every axis: judged once.
      const bool at_base = value == base;
      if (!at_base || !baseline_judged) {
        const SweepIndex cell = select_runs(index, at_baseline(index, {{axis.key, value}}), "--robustness");
        judged = evaluate_findings(cell, findings, options);
        if (at_base) {
          baseline_results = judged;
          baseline_judged = true;
        }
      }
      const std::vector<FindingResult>& here = at_base ? baseline_results : judged;
      for (std::size_t f = 0; f < findings.size(); ++f) axis.results[f].push_back(here[f]);
    }
    axis.depends.assign(findings.size(), false);
    for (std::size_t f = 0; f < findings.size(); ++f) {
      for (const FindingResult& fr : axis.results[f]) {
        if (!same_numbers(fr, axis.results[f][axis.baseline])) axis.depends[f] = true;
      }
    }
    r.axes.push_back(std::move(axis));
  }
  return r;
}

std::string value_range(const RobustnessAxis& axis, std::size_t first, std::size_t last) {
  if (first == last) return axis.values[first];
  return axis.values[first] + "–" + axis.values[last];
}

std::string holds_over(const Robustness& r, std::size_t f) {
  if (r.axes.front().results[f][r.axes.front().baseline].verdict == Verdict::not_run) return "not run";
  std::string out, checks;
  std::size_t swept = 0;
  for (const RobustnessAxis& axis : r.axes) {
    if (!axis.depends[f]) continue;
    ++swept;
    if (axis.holds_everywhere(f)) {
      if (axis.checks_change(f)) checks += (checks.empty() ? "" : ", ") + short_key(axis.key);
      continue;
    }
    const auto [lo, hi] = axis.holding_range(f);
    out += (out.empty() ? "" : "; ") + short_key(axis.key) + " " + value_range(axis, lo, hi) + " of " +
           value_range(axis, 0, axis.values.size() - 1);
  }
  if (!swept) return "depends on none of the swept parameters";
  if (out.empty()) {
    out = swept == 1 ? std::string("every value of the one parameter it depends on")
                     : "every value of the " + std::to_string(swept) + " parameters it depends on";
  }
  if (!checks.empty()) out += " (a check's verdict changes with " + checks + ")";
  return out;
}

void write_robustness(std::ostream& md, const std::string& dir, const Robustness& r,
                      const std::vector<FindingResult>& verdicts_here, const ReportOptions& options) {
  if (r.axes.empty()) return;
  md << "## Robustness of the verdicts\n\n"
     << "Every verdict above is a verdict at the scenario's values of parameters the thesis does not state (particle "
        "counts, filter noise, weights, rates, history lengths). Here each parameter below is varied one at a time "
        "over its range, every other at the scenario's value (the baseline, in bold), and every finding is judged "
        "at every value by the same rule and on the same seeds ("
     << r.runs << " finished runs of the one-at-a-time sweep";
  if (r.folders.size() > 1) md << "s";
  md << " in ";
  for (std::size_t i = 0; i < r.folders.size(); ++i) md << (i ? " and " : "") << "`" << r.folders[i] << "`";
  md << ", " << r.seeds << " seeds). A finding depends on a parameter when a number it is judged by changes along "
     << "it (a pooled summary of either variant, a per-seed difference); runs are pure functions of their scenario, "
        "so one whose variants do not read the parameter is independent of it exactly. Where it depends, the range "
        "quoted is the values around the baseline whose verdict is the baseline's.\n\n";

  // The verdicts at the baseline, and whether the report's own sweep agrees with them.
  md << "| finding | verdict at the baseline | holds over |\n|---|---|---|\n";
  for (std::size_t f = 0; f < r.findings.size(); ++f) {
    const Verdict base = r.axes.front().results[f][r.axes.front().baseline].verdict;
    md << "| " << finding_label(r.findings[f]) << " | " << verdict_name(base);
    if (f < verdicts_here.size() && verdicts_here[f].verdict != base) {
      md << " (this report's sweep: " << verdict_name(verdicts_here[f].verdict) << ")";
    }
    md << " | " << holds_over(r, f) << " |\n";
  }
  md << "\n";

  // Finding x parameter.
  md << "### Where each verdict holds, parameter by parameter\n\n"
     << "Each cell: \"–\" where the finding does not depend on the parameter, \"all\" where its verdict and every "
        "check's are the baseline's at every value swept, \"all, checks change\" where the finding's verdict is but a "
        "check's is not, else the finding's verdict value by value.\n\n| parameter | values |";
  for (const Finding& f : r.findings) md << " " << finding_label(f) << " |";
  md << "\n|---|---|";
  for (std::size_t f = 0; f < r.findings.size(); ++f) md << "---|";
  md << "\n";
  for (const RobustnessAxis& axis : r.axes) {
    md << "| " << short_key(axis.key) << " | ";
    for (std::size_t k = 0; k < axis.values.size(); ++k) {
      md << (k ? ", " : "") << (k == axis.baseline ? "**" + axis.values[k] + "**" : axis.values[k]);
    }
    md << " |";
    for (std::size_t f = 0; f < r.findings.size(); ++f) {
      if (axis.results[f][axis.baseline].verdict == Verdict::not_run) {
        md << " not run |";
      } else if (!axis.depends[f]) {
        md << " – |";
      } else if (axis.holds_everywhere(f)) {
        md << (axis.checks_change(f) ? " all, checks change |" : " all |");
      } else {
        md << " " << verdict_runs(axis, f) << " |";
      }
    }
    md << "\n";
  }
  md << "\n";

  // Each change: the figure of a flip and, check by check, the pooled medians of A and B and the
  // verdict.
  bool any = false;
  for (std::size_t f = 0; f < r.findings.size(); ++f) {
    const Finding& finding = r.findings[f];
    for (const RobustnessAxis& axis : r.axes) {
      const bool flips = axis.depends[f] && !axis.holds_everywhere(f);
      if (!flips && !axis.checks_change(f)) continue;
      if (!any) {
        md << "### Where verdicts change\n\n"
           << "Each finding and parameter along which the finding's verdict flips (with its figure) or only a "
              "check's verdict changes: every check's pooled medians of A and B and its verdict at each value.\n\n";
      }
      any = true;
      md << "#### Finding " << finding_label(finding) << " against " << short_key(axis.key)
         << (flips ? "" : " (the finding's verdict holds; a check's changes)") << "\n\n";
      if (options.figures && flips) {
        const std::string name = "robustness-" +
                                 (finding.number ? std::to_string(finding.number) : finding.a + "-" + finding.b) + "-" +
                                 file_name_part(axis.key) + ".png";
        write_robustness_figure(flip_figure(finding, axis, f), (fs::path(dir) / "figures" / name).string(),
                                options.plot);
        md << "![finding " << finding_label(finding) << " against " << axis.key << "](figures/" << name << ")\n\n";
      }
      md << "| check (A → B) |";
      for (std::size_t k = 0; k < axis.values.size(); ++k) {
        md << " " << (k == axis.baseline ? "**" + axis.values[k] + "**" : axis.values[k]) << " |";
      }
      md << "\n|---|";
      for (std::size_t k = 0; k < axis.values.size(); ++k) md << "---|";
      md << "\n";
      for (std::size_t c = 0; c < finding.checks.size(); ++c) {
        const FindingCheck& check = finding.checks[c];
        md << "| " << target_kind_name(check.statistic.kind) << " " << quantity_name(check.statistic.quantity) << ", "
           << check.a << " → " << check.b << ", " << check.network << " |";
        for (const FindingResult& fr : axis.results[f]) {
          const CheckResult& cr = fr.checks[c];
          md << " " << fmt(cr.pooled_a.median, "%.4f") << " → " << fmt(cr.pooled_b.median, "%.4f") << " "
             << verdict_name(cr.verdict) << " |";
        }
        md << "\n";
      }
      md << "| **finding** |";
      for (const FindingResult& fr : axis.results[f]) md << " **" << verdict_name(fr.verdict) << "** |";
      md << "\n\nMedians pooled over seeds and robots (from the runs' quantile sketches, within 0.5 %, where the runs "
            "kept no samples); the verdicts by the paired rule on each run's exact median.\n\n";
    }
  }
  if (!any) md << "No finding's or check's verdict changes along any parameter swept.\n\n";
}

}  // namespace wmsim
