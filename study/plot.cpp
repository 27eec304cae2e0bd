#include "study/plot.hpp"

#include "eval/consistency.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "base/process.hpp"
#include "model/run_layout.hpp"
#include "eval/consistency.hpp"
#include "study/sweep.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSeriesColour[2] = {"#4C72B0", "#DD8452"};
// The colours of many series (variants, networks), in turn.
constexpr const char* kPalette[] = {"#4C72B0", "#DD8452", "#55A868", "#C44E52", "#8172B3",
                                    "#937860", "#DA8BC3", "#8C8C8C", "#CCB974", "#64B5CD"};
constexpr double kBoxOffset = 0.18, kBoxWidth = 0.3;

// A private temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "wmsim-plot-XXXXXX").string();
    if (!::mkdtemp(tmpl.data()))
      throw std::runtime_error(std::string("cannot create a temporary folder: ") + std::strerror(errno));
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// gnuplot string literals.
std::string single_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}
std::string double_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string outlier_label(const BoxStats& b) {
  const std::size_t out = b.outliers_above + b.outliers_below;
  if (out == 0 || b.summary.n == 0) return "";
  const double pct = 100.0 * static_cast<double>(out) / static_cast<double>(b.summary.n);
  char buf[32];
  if (pct < 0.1) {
    std::snprintf(buf, sizeof buf, "<0.1%%");
  } else {
    std::snprintf(buf, sizeof buf, "%.1f%%", pct);
  }
  return buf;
}

std::string panel_title(const Statistic& s) {
  return std::string(target_kind_name(s.kind)) + " " + std::string(quantity_name(s.quantity));
}

std::string panel_ylabel(const Statistic& s) {
  switch (s.quantity) {
    case Quantity::pose:
      return "pose error (m-equiv.)";
    case Quantity::twist:
      return "twist error (m/s-equiv.)";
    case Quantity::position:
      return "position error (m)";
    case Quantity::velocity:
      return "velocity error (m/s)";
    case Quantity::gospa:
      return "GOSPA (m)";
    case Quantity::gospa_localization:
      return "GOSPA localization part (m)";
    case Quantity::gospa_missed:
      return "GOSPA missed part (m)";
    case Quantity::gospa_false:
      return "GOSPA false part (m)";
    case Quantity::cardinality_error:
      return "cardinality error (targets)";
    case Quantity::ospa:
      return "OSPA (m)";
    case Quantity::assigned_error:
      return "error per assigned opponent (m)";
  }
  return "error";
}

// The last `max` characters of a program's output, for a message.
std::string tail_of(std::string s, std::size_t max) {
  if (s.size() > max) s = "..." + s.substr(s.size() - max);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// A panel's plot command over its clauses (an empty panel when there are none).
void write_plot(std::ostream& gp, const std::vector<std::string>& clauses) {
  if (clauses.empty()) {
    gp << "plot 1/0 notitle\n";
    return;
  }
  gp << "plot ";
  for (std::size_t c = 0; c < clauses.size(); ++c) gp << (c ? ", \\\n     " : "") << clauses[c];
  gp << "\n";
}

// Runs gnuplot on script (which writes png_path.partial), checks it and renames the PNG into place.
void draw_with_gnuplot(const TempDir& tmp, const std::string& script, const std::string& png_path,
                       const PlotOptions& options);

}  // namespace

std::string compare_figure_name(const std::string& a, const std::string& b, const std::string& network) {
  return "compare-" + a + "-" + b + "-" + (network.empty() ? std::string("all") : network) + ".png";
}

void write_compare_figure(const CompareFigure& fig, const std::string& png_path, const PlotOptions& options) {
  const std::size_t ngroups = fig.groups.size();
  if (ngroups == 0) throw std::invalid_argument("write_compare_figure: no groups");
  if (fig.first != 0 && fig.first != kNumStatistics)
    throw std::invalid_argument("write_compare_figure: first must be 0 or 6");
  for (std::size_t p = 0; p < kNumStatistics; ++p) {
    if (fig.boxes[fig.first + p].size() != ngroups)
      throw std::invalid_argument("write_compare_figure: boxes do not match the groups");
  }
  TempDir tmp;
  const std::string partial = png_path + ".partial";

  // Data: one file per (panel, series), one row per group with data. Columns: x q1 whisker_lo
  // whisker_hi q3 median mean label_y label.
  std::array<std::array<bool, 2>, kNumStatistics> has_rows{};
  std::array<double, kNumStatistics> ymax{};
  const auto data_file = [&](std::size_t p, std::size_t s) {
    return tmp.path() / ("boxes-" + std::to_string(p) + "-" + std::to_string(s) + ".dat");
  };
  for (std::size_t p = 0; p < kNumStatistics; ++p) {
    for (std::size_t s = 0; s < 2; ++s) {
      std::ostringstream data;
      data << "# " << panel_title(kAllStatistics[fig.first + p]) << " " << fig.series[s] << "\n";
      for (std::size_t g = 0; g < ngroups; ++g) {
        const BoxStats& b = fig.boxes[fig.first + p][g][s];
        if (b.summary.n == 0) continue;
        has_rows[p][s] = true;
        ymax[p] = std::max(ymax[p], b.whisker_hi);
        const double x = static_cast<double>(g + 1) + (s == 0 ? -kBoxOffset : kBoxOffset);
        data << num(x) << ' ' << num(b.summary.q1) << ' ' << num(b.whisker_lo) << ' ' << num(b.whisker_hi) << ' '
             << num(b.summary.q3) << ' ' << num(b.summary.median) << ' ' << num(b.summary.mean) << ' '
             << num(b.whisker_hi) << " \"" << outlier_label(b) << "\"\n";
      }
      std::ofstream out(data_file(p, s));
      out << data.str();
      if (!out) throw std::runtime_error("cannot write " + data_file(p, s).string());
    }
  }

  std::ostringstream gp;
  gp << "set terminal pngcairo size " << options.width_px << "," << options.height_px
     << " font \"DejaVu Sans,11\" noenhanced\n";
  gp << "set output " << single_quoted(partial) << "\n";
  gp << "set encoding utf8\n";
  gp << "set style fill solid 0.65 border rgb \"#333333\"\n";
  gp << "set boxwidth " << num(kBoxWidth) << " absolute\n";
  gp << "set grid ytics lc rgb \"#dddddd\" lw 1\n";
  gp << "set border 3 lc rgb \"#555555\"\n";
  gp << "set tics nomirror\n";
  gp << "set xrange [0.45:" << num(static_cast<double>(ngroups) + 0.55) << "]\n";
  gp << "set xtics scale 0 (";
  for (std::size_t g = 0; g < ngroups; ++g) gp << (g ? ", " : "") << double_quoted(fig.groups[g]) << " " << g + 1;
  gp << ")\n";
  // The reading guide goes at the bottom, in small print, drawn with the first panel.
  gp << "set label 100 "
     << double_quoted(
            "boxes: quartiles (type 7); bar: median; cross: mean; whiskers: the most extreme samples within "
            "1.5 IQR of the box; samples beyond are not drawn, their share is printed above the whisker")
     << " at screen 0.5,0.018 center font \",9\" tc rgb \"#444444\"\n";
  if (!fig.coverage_notes.empty()) {
    std::string text;
    for (const std::string& n : fig.coverage_notes) text += (text.empty() ? "" : "; ") + n;
    gp << "set label 102 " << double_quoted(text) << " at screen 0.5,0.045 center font \",10\" tc rgb \"#b00020\"\n";
  }
  if (!fig.made_by.empty()) {
    gp << "set label 101 " << double_quoted("made by " + fig.made_by)
       << " at screen 0.5,0.905 center font \",9\" tc rgb \"#444444\"\n";
  }
  gp << "set multiplot layout 2,3 columnsfirst title " << double_quoted(fig.title)
     << " font \",14\" margins 0.07,0.98,0.09,0.85 spacing 0.075,0.12\n";
  // columnsfirst: panel order self pose, self twist, teammate pose, ... fills column by column,
  // which matches kStatistics (pose-like on top, twist-like below).
  for (std::size_t p = 0; p < kNumStatistics; ++p) {
    // Boxes of very different sizes (the thesis's O against P) would squash the smaller ones on a
    // linear axis: then the axis is logarithmic, from just below the lowest box.
    double med_lo = std::numeric_limits<double>::infinity(), med_hi = 0.0, bottom = med_lo;
    for (const auto& group : fig.boxes[fig.first + p]) {
      for (const BoxStats& b : group) {
        if (b.summary.n == 0) continue;
        med_lo = std::min(med_lo, b.summary.median);
        med_hi = std::max(med_hi, b.summary.median);
        bottom = std::min(bottom, std::max(b.whisker_lo, 0.1 * b.summary.q1));
      }
    }
    const bool log_y = options.log_ratio > 0.0 && med_lo > 0.0 && bottom > 0.0 && med_hi > options.log_ratio * med_lo;
    gp << "set title " << double_quoted(panel_title(kAllStatistics[fig.first + p])) << " font \",12\"\n";
    gp << "set ylabel " << double_quoted(panel_ylabel(kAllStatistics[fig.first + p]) + (log_y ? ", log scale" : ""))
       << "\n";
    if (log_y) {
      gp << "set logscale y\nset yrange [" << num(0.8 * bottom) << ":" << num(1.4 * ymax[p]) << "]\n";
    } else {
      gp << "unset logscale y\nset yrange [0:" << num(ymax[p] > 0.0 ? ymax[p] * 1.15 : 1.0) << "]\n";
    }
    if (p == 0) {
      gp << "set key at screen 0.5,0.925 center center horizontal maxrows 1 samplen 2.5 width 2\n";
    } else {
      gp << "unset key\n";
      gp << "unset label\n";
    }
    std::vector<std::string> clauses;
    bool any = false;
    for (std::size_t s = 0; s < 2; ++s) {
      if (!has_rows[p][s]) continue;
      any = true;
      const std::string src = single_quoted(data_file(p, s).string());
      clauses.push_back(src + " using 1:2:3:4:5 with candlesticks whiskerbars 0.5 lw 1.5 lc rgb \"" + kSeriesColour[s] +
                        "\" title " + double_quoted(fig.series[s]));
      clauses.push_back(src + " using 1:6:6:6:6 with candlesticks lw 2.5 lc rgb \"#111111\" notitle");
    }
    for (std::size_t s = 0; s < 2; ++s) {
      if (!has_rows[p][s]) continue;
      const std::string src = single_quoted(data_file(p, s).string());
      clauses.push_back(src + " using 1:7 with points pt 2 ps 1.3 lw 1.5 lc rgb \"#111111\" " +
                        (s == 0 ? "title \"mean\"" : "notitle"));
      clauses.push_back(src + " using 1:8:9 with labels offset 0,0.7 font \",9\" tc rgb \"#666666\" notitle");
    }
    for (std::size_t g = 0; g < ngroups; ++g) {
      for (std::size_t s = 0; s < 2; ++s) {
        if (fig.boxes[fig.first + p][g][s].summary.n != 0) continue;
        const double x = static_cast<double>(g + 1) + (s == 0 ? -kBoxOffset : kBoxOffset);
        gp << "set label \"no data\" at " << num(x) << ", graph 0.05 center font \",9\" tc rgb \"#999999\"\n";
      }
    }
    write_plot(gp, any ? clauses : std::vector<std::string>{});
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

namespace {

void draw_with_gnuplot(const TempDir& tmp, const std::string& script, const std::string& png_path,
                       const PlotOptions& options) {
  const fs::path script_path = tmp.path() / "figure.gp";
  const std::string partial = png_path + ".partial";
  {
    std::ofstream out(script_path);
    out << script;
    if (!out) throw std::runtime_error("cannot write " + script_path.string());
  }

  const fs::path parent = fs::path(png_path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  std::remove(partial.c_str());
  const ProgramResult run = run_program({options.gnuplot, script_path.string()});
  std::error_code ec;
  if (!run.succeeded() || !fs::is_regular_file(partial) || fs::file_size(partial, ec) == 0) {
    std::remove(partial.c_str());
    std::string why = run.describe();
    if (WIFEXITED(run.status) && WEXITSTATUS(run.status) == 127) why += " (program not found?)";
    if (run.succeeded()) why = "no image written";
    throw std::runtime_error(options.gnuplot + " failed drawing " + png_path + " (" + why +
                             "): " + tail_of(run.output, 2000));
  }
  if (std::rename(partial.c_str(), png_path.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + partial + ": " + std::strerror(errno));
  }
}

}  // namespace

namespace {

std::string folder_name(const std::string& d) {
  fs::path p = fs::path(d).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

std::string where_text(const Where& where) {
  std::string out;
  for (const auto& [k, v] : where) out += (out.empty() ? "" : ", ") + k + "=" + v;
  return out;
}

}  // namespace

std::string compare_variants(const std::string& dir, const std::string& a, const std::string& b,
                             const CompareOptions& options) {
  const bool other_b = !options.against.empty() || !options.against_where.empty();
  const SweepIndex swept_a = scan_sweep(dir, options.reuse_stale);
  const SweepIndex index_a = select_runs(swept_a, at_baseline(swept_a, options.where));
  // B's slice: --against-where; else, within the same sweep, A's; from another sweep, none of A's
  // (whose axes that sweep may not have).
  const Where& where_b = !options.against_where.empty() ? options.against_where
                         : options.against.empty()      ? options.where
                                                        : Where{};
  const SweepIndex index_b = !other_b ? index_a
                             : options.against.empty()
                                 ? select_runs(swept_a, at_baseline(swept_a, where_b),
                                               options.against_where.empty() ? "--where" : "--against-where")
                                 : [&] {
                                     const SweepIndex swept_b = scan_sweep(options.against, options.reuse_stale);
                                     return select_runs(swept_b, at_baseline(swept_b, where_b),
                                                        options.against_where.empty() ? "--where" : "--against-where");
                                   }();
  require_one_cell(index_a, "compare");
  require_one_cell(index_b, "compare");
  const std::array<const SweepIndex*, 2> index = {&index_a, &index_b};
  const std::array<std::string, 2> variant = {a, b};
  const bool all = options.network.empty() || options.network == "all";
  for (std::size_t s = 0; s < 2; ++s) {
    const SweepIndex& ix = *index[s];
    if (std::none_of(ix.runs.begin(), ix.runs.end(), [&](const SweepJob& r) { return r.variant() == variant[s]; })) {
      throw InputError(ix.dir + ": no finished runs of variant '" + variant[s] + "' under " +
                       (fs::path(ix.dir) / "runs").string());
    }
  }
  std::vector<std::string> groups;
  if (all) {
    for (const auto& n : index_a.networks()) {
      if (index_a.has(a, n) && index_b.has(b, n)) groups.push_back(n);
    }
    if (groups.empty())
      throw InputError(dir + ": variants " + a + " and " + b + " share no network with finished runs");
  } else {
    for (std::size_t s = 0; s < 2; ++s) {
      if (!index[s]->has(variant[s], options.network)) {
        throw InputError(index[s]->dir + ": no finished runs of variant '" + variant[s] + "' on network '" +
                         options.network + "'");
      }
    }
    groups.push_back(options.network);
  }

  // Series labels name where each side comes from when the two sides differ in more than the variant.
  const auto origin = [&](const std::string& folder, const Where& w) {
    std::string o = folder;
    const std::string wt = where_text(w);
    if (!wt.empty()) o += (o.empty() ? "" : ", ") + wt;
    return o;
  };
  CompareFigure fig;
  fig.series = {a, b};
  if (other_b) {
    const Where& wb = where_b;
    // From one folder, the slices tell the sides apart; from two, the folders (and slices).
    const bool one_folder = options.against.empty();
    fig.series = {a + " (" + origin(one_folder ? "" : folder_name(dir), options.where) + ")",
                  b + " (" + origin(one_folder ? "" : folder_name(options.against), wb) + ")"};
  } else if (!options.where.empty()) {
    fig.series = {a + " (" + where_text(options.where) + ")", b + " (" + where_text(options.where) + ")"};
  }
  fig.groups = groups;
  std::string nets;
  for (std::size_t g = 0; g < groups.size(); ++g) nets += (g ? ", " : "") + groups[g];
  fig.title = fig.series[0] + " vs " + fig.series[1] + " (" +
              (groups.size() == 1 ? nets + " network" : "networks " + nets) + ")";
  {
    const auto code = [](const SweepIndex& ix, const std::string& v) {
      const auto it = ix.made_by.find(v);
      return it == ix.made_by.end() ? std::string("unknown code") : it->second;
    };
    const std::string ca = code(index_a, a), cb = code(index_b, b);
    fig.made_by = ca == cb ? ca : a + ": " + ca + "; " + b + ": " + cb;
  }
  for (auto& panel : fig.boxes) panel.resize(groups.size());
  std::array<std::vector<std::array<double, 2>>, kNumAllStatistics> coverage;
  for (auto& panel : coverage) panel.resize(groups.size());
  bool opponents = false;  // either side's runs had opponents: their figure too
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (std::size_t s = 0; s < 2; ++s) {
      const PooledRuns pooled = pool_runs(index[s]->runs_of(variant[s], groups[g]));
      for (std::size_t p = 0; p < kNumAllStatistics; ++p) {
        fig.boxes[p][g][s] = pooled.stats[p];
        coverage[p][g][s] = pooled.coverage(p);
      }
      opponents |= pooled.has_opponents();
    }
  }
  // A comparison of two sides scored on different shares of their report times says so.
  for (std::size_t p = 0; p < kNumStatistics; ++p) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const double ca = coverage[p][g][0], cb = coverage[p][g][1];
      if (!coverages_differ(ca, cb)) continue;
      char note[200];
      std::snprintf(note, sizeof note, "%s %s%s%s: %s scored on %.1f %% of report times, %s on %.1f %%",
                    std::string(target_kind_name(kAllStatistics[p].kind)).c_str(),
                    std::string(quantity_name(kAllStatistics[p].quantity)).c_str(), groups.size() > 1 ? ", " : "",
                    groups.size() > 1 ? groups[g].c_str() : "", a.c_str(), 100.0 * ca, b.c_str(), 100.0 * cb);
      fig.coverage_notes.push_back(note);
    }
  }
  std::string name = compare_figure_name(a, b, all ? "all" : options.network);
  std::string suffix;
  if (!options.where.empty()) suffix += "-" + where_label(options.where);
  if (other_b) {
    suffix += "-vs";
    if (!options.against.empty()) suffix += "-" + folder_name(options.against);
    if (!options.against_where.empty()) suffix += "-" + where_label(options.against_where);
  }
  name.insert(name.size() - 4, suffix);
  const std::string png = (fs::path(dir) / "figures" / name).string();
  write_compare_figure(fig, png, options.plot);
  if (opponents) {
    fig.first = kNumStatistics;
    fig.title += ": opponents";
    write_compare_figure(fig, opponents_figure_path(png), options.plot);
  }
  return png;
}

std::string opponents_figure_path(const std::string& png) {
  std::string out = png;
  out.insert(out.size() - 4, "-opponents");
  return out;
}

// ----- sensitivity figures -----------------------------------------------------------------

std::string sensitivity_figure_name(const std::string& x, const Statistic& statistic, const Where& where) {
  std::string name = "sensitivity-" + file_name_part(x) + "-" + std::string(target_kind_name(statistic.kind)) + "-" +
                     std::string(quantity_name(statistic.quantity));
  if (!where.empty()) name += "-" + where_label(where);
  return name + ".png";
}

std::string plot_sensitivity(const std::string& dir, const SensitivityOptions& options) {
  const SweepIndex all_runs = scan_sweep(dir, options.reuse_stale);
  if (std::none_of(all_runs.axes.begin(), all_runs.axes.end(), [&](const GridAxis& a) { return a.key == options.x; })) {
    std::string keys;
    for (const auto& a : all_runs.axes) keys += (keys.empty() ? "" : ", ") + a.key;
    throw InputError("--x " + options.x + ": not an axis of the sweep in " + dir +
                     (keys.empty() ? std::string("; it has none (sweep with --grid KEY=V1,V2,... or --scenarios)")
                                   : "; its axes: " + keys));
  }
  for (const auto& [k, v] : options.where) {
    if (k == options.x)
      throw InputError("--where " + k + "=" + v + ": " + k + " is the x axis; it cannot also be fixed");
  }
  const SweepIndex index = select_runs(all_runs, at_baseline(all_runs, options.where, options.x));
  require_one_cell(index, "plot", options.x);
  std::size_t axis = 0;
  while (index.axes[axis].key != options.x) ++axis;
  std::vector<std::string> xs = index.values_of(options.x);
  if (xs.empty())
    throw InputError("plot: no finished runs in " + dir + (options.where.empty() ? "" : " in that slice"));
  if (xs.size() < 2) {
    throw InputError("--x " + options.x + ": the finished runs hold one value of it (" + xs.front() +
                     "); a sensitivity figure needs two or more (sweep more values with --grid " + options.x + "=...)");
  }
  std::vector<std::string> variants = options.variants.empty() ? index.variants() : options.variants;
  for (const auto& v : variants) {
    if (!std::any_of(index.runs.begin(), index.runs.end(), [&](const SweepJob& r) { return r.variant() == v; })) {
      throw InputError("--variants: no finished runs of variant '" + v + "' in " + dir);
    }
  }
  const std::vector<std::string> networks = index.networks();
  const std::size_t stat = statistic_index(options.statistic.kind, options.statistic.quantity);

  // Numeric x values are placed at their values (on a log axis when positive and spread over a
  // factor 10 or more); others stand side by side, labelled.
  // Lines run from the smallest value to the largest, whatever the grid's order.
  const bool numeric = order_axis_values(xs);
  std::vector<double> xnum;
  for (std::size_t i = 0; i < xs.size(); ++i)
    xnum.push_back(numeric ? *axis_number(xs[i]) : static_cast<double>(i + 1));
  const double xlo = *std::min_element(xnum.begin(), xnum.end()), xhi = *std::max_element(xnum.begin(), xnum.end());
  const bool log_x = numeric && xlo > 0 && xhi >= 10 * xlo;

  TempDir tmp;
  const std::string png =
      (fs::path(dir) / "figures" / sensitivity_figure_name(options.x, options.statistic, options.where)).string();
  std::ostringstream csv;
  csv << "variant,network," << csv_field(options.x) << ",seeds,n,q1,median,q3,mean\n";
  std::vector<std::vector<bool>> has(networks.size(), std::vector<bool>(variants.size(), false));
  double med_lo = std::numeric_limits<double>::infinity(), med_hi = 0, ymax = 0,
         ymin = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < networks.size(); ++n) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      std::ostringstream data;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        std::vector<const SweepJob*> runs;
        for (const SweepJob* r : index.runs_of(variants[v], networks[n])) {
          if (r->axis_values()[axis] == xs[i]) runs.push_back(r);
        }
        if (runs.empty()) continue;
        const Summary m = pool_runs(runs).stats[stat].summary;
        csv << variants[v] << "," << networks[n] << "," << csv_field(xs[i]) << "," << runs.size() << "," << m.n << ","
            << num(m.q1) << "," << num(m.median) << "," << num(m.q3) << "," << num(m.mean) << "\n";
        if (m.n == 0) continue;
        has[n][v] = true;
        med_lo = std::min(med_lo, m.median);
        med_hi = std::max(med_hi, m.median);
        ymax = std::max(ymax, m.q3);
        ymin = std::min(ymin, m.q1);
        data << num(xnum[i]) << ' ' << num(m.q1) << ' ' << num(m.median) << ' ' << num(m.q3) << '\n';
      }
      std::ofstream out(tmp.path() / ("line-" + std::to_string(n) + "-" + std::to_string(v) + ".dat"));
      out << data.str();
      if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
    }
  }
  if (!std::isfinite(med_lo)) throw InputError("plot: no samples of " + panel_title(options.statistic) + " in " + dir);
  const bool log_y = options.plot.log_ratio > 0 && med_lo > 0 && ymin > 0 && med_hi > options.plot.log_ratio * med_lo;

  std::ostringstream gp;
  const int width = std::max(options.plot.width_px, 520 * static_cast<int>(networks.size()));
  gp << "set terminal pngcairo size " << width << "," << options.plot.height_px * 2 / 3
     << " font \"DejaVu Sans,11\" noenhanced\n";
  gp << "set output " << single_quoted(png + ".partial") << "\n";
  gp << "set encoding utf8\nset grid lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics nomirror\n";
  gp << "set style fill transparent solid 0.18 noborder\n";
  gp << "set xlabel " << double_quoted(options.x + (log_x ? ", log scale" : "")) << "\n";
  gp << "set ylabel " << double_quoted(panel_ylabel(options.statistic) + (log_y ? ", log scale" : "")) << "\n";
  if (log_x) gp << "set logscale x\n";
  const double pad = log_x ? 1.15 : 0.05 * std::max(xhi - xlo, 1e-9);
  if (log_x) {
    gp << "set xrange [" << num(xlo / pad) << ":" << num(xhi * pad) << "]\n";
  } else {
    gp << "set xrange [" << num(xlo - (numeric ? pad : 0.5)) << ":" << num(xhi + (numeric ? pad : 0.5)) << "]\n";
  }
  if (!numeric || xs.size() <= 12) {
    gp << "set xtics (";
    for (std::size_t i = 0; i < xs.size(); ++i) gp << (i ? ", " : "") << double_quoted(xs[i]) << " " << num(xnum[i]);
    gp << ")\n";
  }
  if (log_y) {
    gp << "set logscale y\nset yrange [" << num(0.8 * ymin) << ":" << num(1.25 * ymax) << "]\n";
  } else {
    gp << "set yrange [0:" << num(ymax > 0 ? 1.15 * ymax : 1.0) << "]\n";
  }
  std::string title = panel_title(options.statistic) + " error against " + options.x +
                      ": median (line) and quartiles (band) over all seeds, robots and samples";
  if (!options.where.empty()) title += " (" + where_text(options.where) + ")";
  gp << "set multiplot layout 1," << networks.size() << " title " << double_quoted(title)
     << " font \",13\" margins 0.07,0.98,0.14,0.76 spacing 0.06,0.1\n";
  for (std::size_t n = 0; n < networks.size(); ++n) {
    gp << "set title " << double_quoted(networks[n] + " network") << " font \",12\"\n";
    if (n == 0) {
      gp << "set key at screen 0.5,0.885 center center horizontal maxrows 1 samplen 2.5 width 2\n";
    } else {
      gp << "unset key\n";
    }
    std::vector<std::string> clauses;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      if (!has[n][v]) continue;
      const std::string src =
          single_quoted((tmp.path() / ("line-" + std::to_string(n) + "-" + std::to_string(v) + ".dat")).string());
      const std::string colour = kPalette[v % std::size(kPalette)];
      clauses.push_back(src + " using 1:2:4 with filledcurves lc rgb \"" + colour + "\" notitle");
      clauses.push_back(src + " using 1:3 with linespoints lw 2 pt 7 ps 0.9 lc rgb \"" + colour + "\" title " +
                        double_quoted(variants[v]));
    }
    write_plot(gp, clauses);
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png, options.plot);
  std::string csv_path = png;
  csv_path.replace(csv_path.size() - 4, 4, ".csv");
  write_file_atomically(csv_path, csv.str());
  return png;
}

std::string plot_over_time(const std::string& run_dir, TargetKind target, const PlotOptions& options) {
  // The run stays whole while it is read and drawn into: a new run into the folder waits for this.
  const FolderLock hold = hold_for_reading(run_dir, "run");
  if (!fs::is_regular_file(fs::path(run_dir) / run_layout::kSummary)) {
    throw InputError(run_dir + ": not a finished run (no " + std::string(run_layout::kSummary) + ")");
  }
  const fs::path errors = fs::path(run_dir) / run_layout::kErrors;
  if (!fs::is_regular_file(errors)) {
    throw InputError(run_dir + ": no " + std::string(run_layout::kErrors) +
                     " (a run recorded at level errors or more has it; run with --record errors)");
  }
  const CsvTable t = CsvTable::read(errors.string(), run_layout::errors_columns());
  std::vector<Statistic> panels;
  for (const Statistic& st : kAllStatistics)
    if (st.kind == target) panels.push_back(st);
  // Lines: (observer, target) pairs in order of appearance; the teammates' rows name the teammate.
  std::vector<std::string> lines;
  TempDir tmp;
  std::vector<std::vector<std::ostringstream>> out(panels.size());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string_view who = t.text(r, 2);
    const bool of_kind = target == TargetKind::self        ? who == "self"
                         : target == TargetKind::ball      ? who == "ball"
                         : target == TargetKind::opponents ? who == "opponents"
                                                           : who != "self" && who != "ball" && who != "opponents";
    if (!of_kind) continue;
    const auto q = std::find_if(panels.begin(), panels.end(),
                                [&](const Statistic& st) { return quantity_name(st.quantity) == t.text(r, 3); });
    if (q == panels.end()) continue;
    std::string line(t.text(r, 1));
    if (target == TargetKind::teammate) line += " on " + std::string(who);
    auto l = std::find(lines.begin(), lines.end(), line);
    if (l == lines.end()) l = lines.insert(lines.end(), line);
    const auto p = static_cast<std::size_t>(q - panels.begin()), k = static_cast<std::size_t>(l - lines.begin());
    auto& streams = out[p];
    if (streams.size() <= k) streams.resize(k + 1);
    streams[k] << t.text(r, 0) << ' ' << t.text(r, 4) << '\n';
  }
  if (lines.empty()) {
    throw InputError(errors.string() + ": no rows of target kind " + std::string(target_kind_name(target)) +
                     (target == TargetKind::opponents ? " (the scenario has no opponents)" : ""));
  }
  const auto file = [&](std::size_t p, std::size_t k) {
    return tmp.path() / ("time-" + std::to_string(p) + "-" + std::to_string(k) + ".dat");
  };
  for (std::size_t p = 0; p < panels.size(); ++p) {
    for (std::size_t k = 0; k < out[p].size(); ++k) {
      std::ofstream f(file(p, k));
      f << out[p][k].str();
      if (!f) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
    }
  }
  const std::string png = (fs::path(run_dir) / ("time-" + std::string(target_kind_name(target)) + ".png")).string();
  const std::size_t cols = panels.size() > 2 ? 3 : panels.size(), rows = (panels.size() + cols - 1) / cols;
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << options.width_px << "," << options.height_px
     << " font \"DejaVu Sans,11\" noenhanced\n";
  gp << "set output " << single_quoted(png + ".partial") << "\n";
  gp << "set encoding utf8\nset grid ytics lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics "
        "nomirror\n";
  gp << "set xlabel \"t (s)\"\nset yrange [0:*]\n";
  gp << "set multiplot layout " << rows << "," << cols << " columnsfirst title "
     << double_quoted(folder_name(run_dir) + ": " + std::string(target_kind_name(target)) +
                      " errors over time, per observer")
     << " font \",13\" margins 0.06,0.98,0.08,0.86 spacing 0.07,0.12\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    gp << "set title " << double_quoted(panel_title(panels[p])) << " font \",12\"\n";
    gp << "set ylabel " << double_quoted(panel_ylabel(panels[p])) << "\n";
    gp << (p == 0 ? "set key at screen 0.5,0.925 center center horizontal maxrows 1 samplen 2.5 width 2\n"
                  : "unset key\n");
    std::vector<std::string> clauses;
    for (std::size_t k = 0; k < out[p].size(); ++k) {
      clauses.push_back(single_quoted(file(p, k).string()) + " using 1:2 with lines lw 1 lc rgb \"" +
                        kPalette[k % std::size(kPalette)] + "\" title " + double_quoted(lines[k]));
    }
    write_plot(gp, clauses);
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png, options);
  return png;
}

std::string plot_consistency(const std::string& dir, const std::vector<ConsistencyBar>& bars, const Where& where,
                             const PlotOptions& options) {
  std::vector<std::string> variants, networks;
  for (const ConsistencyBar& b : bars) {
    if (std::find(variants.begin(), variants.end(), b.variant) == variants.end()) variants.push_back(b.variant);
    if (std::find(networks.begin(), networks.end(), b.network) == networks.end()) networks.push_back(b.network);
  }
  if (bars.empty()) throw InputError("plot: no covariances to judge in " + dir);
  std::stable_sort(variants.begin(), variants.end(), [](const std::string& a, const std::string& b) {
    return std::make_pair(variant_rank(a), a) < std::make_pair(variant_rank(b), b);
  });
  std::stable_sort(networks.begin(), networks.end(), [](const std::string& a, const std::string& b) {
    return std::make_pair(network_rank(a), a) < std::make_pair(network_rank(b), b);
  });
  TempDir tmp;
  const std::string png =
      (fs::path(dir) / "figures" /
       (where.empty() ? std::string("consistency.png") : "consistency-" + where_label(where) + ".png"))
          .string();
  const double width = 0.8 / static_cast<double>(networks.size());
  for (std::size_t t = 0; t < kNumNeesTargets; ++t) {
    for (std::size_t n = 0; n < networks.size(); ++n) {
      std::ofstream out(tmp.path() / ("bars-" + std::to_string(t) + "-" + std::to_string(n) + ".dat"));
      for (const ConsistencyBar& b : bars) {
        if (b.target != t || b.network != networks[n]) continue;
        const auto v =
            static_cast<std::size_t>(std::find(variants.begin(), variants.end(), b.variant) - variants.begin());
        const double x = static_cast<double>(v) - 0.4 + width * (static_cast<double>(n) + 0.5);
        out << num(x) << ' ' << num(b.inside_share) << '\n';
      }
      if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
    }
  }
  std::ostringstream gp;
  const int w = std::max(options.width_px, 90 * static_cast<int>(variants.size()) * 2);
  gp << "set terminal pngcairo size " << w << "," << options.height_px << " font \"DejaVu Sans,11\" noenhanced\n";
  gp << "set output " << single_quoted(png + ".partial") << "\n";
  gp << "set encoding utf8\nset grid ytics lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics "
        "nomirror\n";
  gp << "set style fill solid 0.85 noborder\nset boxwidth " << num(0.95 * width) << " absolute\n";
  gp << "set yrange [0:1.05]\nset ylabel \"share of samples inside the 95 % ellipse\"\n";
  gp << "set xrange [-0.6:" << num(static_cast<double>(variants.size()) - 0.4) << "]\nset xtics (";
  for (std::size_t v = 0; v < variants.size(); ++v) gp << (v ? ", " : "") << double_quoted(variants[v]) << " " << v;
  gp << ")\n";
  std::string title =
      "Consistency of the reported covariances: share of NEES samples inside the 95 % ellipse (ideal 0.95, dashed)";
  if (!where.empty()) title += " (" + where_text(where) + ")";
  gp << "set multiplot layout 2,2 title " << double_quoted(title)
     << " font \",13\" margins 0.06,0.98,0.07,0.88 spacing 0.07,0.1\n";
  for (std::size_t t = 0; t < kNumNeesTargets; ++t) {
    const NeesTarget target = kNeesTargets[t];
    gp << "set title "
       << double_quoted(std::string(target_kind_name(nees_kind(target))) + " " +
                        std::string(quantity_name(nees_quantity(target))) + " (" + std::to_string(nees_dof(target)) +
                        " dof)")
       << " font \",12\"\n";
    gp << (t == 0 ? "set key at screen 0.5,0.945 center center horizontal maxrows 1 samplen 2.5 width 2\n"
                  : "unset key\n");
    std::vector<std::string> clauses;
    for (std::size_t n = 0; n < networks.size(); ++n) {
      const std::string src =
          single_quoted((tmp.path() / ("bars-" + std::to_string(t) + "-" + std::to_string(n) + ".dat")).string());
      clauses.push_back(src + " using 1:2 with boxes lc rgb \"" + std::string(kPalette[n % std::size(kPalette)]) +
                        "\" title " + double_quoted(networks[n]));
    }
    clauses.push_back("0.95 with lines dt 2 lw 2 lc rgb \"#333333\" notitle");
    write_plot(gp, clauses);
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png, options);
  return png;
}

void write_robustness_figure(const RobustnessFigure& fig, const std::string& png_path, const PlotOptions& options) {
  if (fig.panels.empty() || fig.xs.empty())
    throw std::runtime_error("a robustness figure needs values and panels: " + png_path);
  TempDir tmp;
  const std::size_t panels = fig.panels.size();
  const std::size_t cols = std::min<std::size_t>(panels, 3), rows = (panels + cols - 1) / cols;
  std::ostringstream gp;
  // Each value needs room for its two-line label ("0.025 (default)", "inconclusive").
  const int panel_px = std::max(options.width_px / 3, 130 * static_cast<int>(fig.xs.size()));
  gp << "set terminal pngcairo size " << std::max<int>(panel_px * static_cast<int>(cols), 640) << ","
     << options.height_px * static_cast<int>(rows) / 2 + 120 << " font \"DejaVu Sans,11\" noenhanced\n";
  gp << "set output " << single_quoted(png_path + ".partial") << "\n";
  gp << "set encoding utf8\nset grid ytics lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics "
        "nomirror\n";
  gp << "set style fill transparent solid 0.18 noborder\n";
  gp << "set xlabel " << double_quoted(fig.x_label) << " offset 0,-0.6\n";
  gp << "set xrange [0.5:" << num(static_cast<double>(fig.xs.size()) + 0.5) << "]\n";
  gp << "set xtics (";
  for (std::size_t k = 0; k < fig.xs.size(); ++k) {
    gp << (k ? ", " : "") << double_quoted(fig.xs[k] + (k == fig.baseline ? " (default)" : "") + "\n" + fig.verdicts[k])
       << " " << k + 1;
  }
  gp << ")\n";
  // The baseline and the flips, in every panel.
  gp << "set arrow from first " << fig.baseline + 1 << ", graph 0 to first " << fig.baseline + 1
     << ", graph 1 nohead lc rgb \"#aaaaaa\" lw 1\n";
  for (std::size_t k : fig.flips) {
    gp << "set arrow from first " << num(static_cast<double>(k) + 0.5) << ", graph 0 to first "
       << num(static_cast<double>(k) + 0.5) << ", graph 1 nohead dt 2 lc rgb \"#C44E52\" lw 2 front\n";
  }
  gp << "set multiplot layout " << rows << "," << cols << " title " << double_quoted(fig.title)
     << " font \",12\" margins 0.1,0.98,0.17,0.76 spacing 0.09,0.2\n";
  for (std::size_t p = 0; p < panels; ++p) {
    const RobustnessPanel& panel = fig.panels[p];
    double ymax = 0;
    std::vector<std::string> clauses;
    for (std::size_t s = 0; s < 2; ++s) {
      std::ostringstream data;
      for (std::size_t k = 0; k < panel.values[s].size(); ++k) {
        const Summary& m = panel.values[s][k];
        if (m.n == 0) continue;
        ymax = std::max(ymax, m.q3);
        data << k + 1 << ' ' << num(m.q1) << ' ' << num(m.median) << ' ' << num(m.q3) << '\n';
      }
      const fs::path file = tmp.path() / ("panel-" + std::to_string(p) + "-" + std::to_string(s) + ".dat");
      std::ofstream out(file);
      out << data.str();
      if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
      if (data.str().empty()) continue;
      const std::string src = single_quoted(file.string());
      clauses.push_back(src + " using 1:2:4 with filledcurves lc rgb \"" + kSeriesColour[s] + "\" notitle");
      clauses.push_back(src + " using 1:3 with linespoints lw 2 pt 7 ps 0.9 lc rgb \"" + kSeriesColour[s] +
                        "\" title " + double_quoted(panel.series[s]));
    }
    gp << "set title " << double_quoted(panel.title) << " font \",12\"\n";
    gp << "set ylabel " << double_quoted(panel_ylabel(panel.statistic)) << "\n";
    gp << "set yrange [0:" << num(ymax > 0 ? 1.25 * ymax : 1.0) << "]\n";
    gp << "set key bottom right horizontal samplen 2 width 1\n";
    // The check's own verdict at each value, along the panel's top: a tick, a cross or a query.
    for (std::size_t k = 0; k < panel.verdicts.size(); ++k) {
      const std::string& v = panel.verdicts[k];
      const char* mark = v == "agrees" ? "✓" : v == "differs" ? "✗" : v == "inconclusive" ? "?" : "–";
      const char* colour = v == "agrees" ? "#55A868" : v == "differs" ? "#C44E52" : "#777777";
      gp << "set label " << k + 1 << " " << double_quoted(mark) << " at first " << k + 1
         << ", graph 0.93 center font \",14\" tc rgb \"" << colour << "\"\n";
    }
    write_plot(gp, clauses);
    gp << "unset label\n";
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

void write_narrowing_figure(const NarrowingFigure& fig, const std::string& png_path, const PlotOptions& options) {
  if (fig.rows.empty() || fig.seed_counts.empty())
    throw std::runtime_error("a seeds figure needs rows and seed counts: " + png_path);
  TempDir tmp;
  const std::size_t rows = fig.rows.size(), counts = fig.seed_counts.size();
  double lo = -fig.margin_pct, hi = fig.margin_pct;
  std::vector<bool> drawn(counts, false), alone(counts, false);
  for (std::size_t c = 0; c < counts; ++c) {
    std::ofstream out(tmp.path() / ("count-" + std::to_string(c) + ".dat"));
    std::ofstream points(tmp.path() / ("points-" + std::to_string(c) + ".dat"));  // estimates without an interval
    for (std::size_t r = 0; r < rows; ++r) {
      const NarrowingRow& row = fig.rows[r];
      const double e = row.estimate[c], l = row.lo[c], h = row.hi[c];
      if (!std::isfinite(e)) continue;
      // Row r from the top; the seed counts side by side within it, the fewest on top.
      const double y = static_cast<double>(rows - 1 - r) + 0.25 -
                       0.5 * static_cast<double>(c) / static_cast<double>(std::max<std::size_t>(counts - 1, 1));
      if (!std::isfinite(l) || !std::isfinite(h)) {
        points << num(e) << ' ' << num(y) << '\n';
        lo = std::min(lo, e);
        hi = std::max(hi, e);
        alone[c] = true;
        continue;
      }
      out << num(e) << ' ' << num(y) << ' ' << num(l) << ' ' << num(h) << '\n';
      lo = std::min(lo, l);
      hi = std::max(hi, h);
      drawn[c] = true;
    }
    if (!out || !points) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
  }
  const double pad = 0.05 * (hi - lo);
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << options.width_px << "," << std::max(360, 120 + 34 * static_cast<int>(rows))
     << " font \"DejaVu Sans,11\" noenhanced\n";
  gp << "set output " << single_quoted(png_path + ".partial") << "\n";
  gp << "set encoding utf8\nset grid xtics lc rgb \"#dddddd\" lw 1\nset border 1 lc rgb \"#555555\"\nset tics "
        "nomirror\n";
  gp << "set title " << double_quoted(fig.title) << " font \",12\"\n";
  gp << "set xlabel \"paired effect B - A, % of A's median (Hodges-Lehmann, exact signed-rank interval)\"\n";
  gp << "set xrange [" << num(lo - pad) << ":" << num(hi + pad) << "]\n";
  gp << "set yrange [-0.6:" << num(static_cast<double>(rows) - 0.4) << "]\nset ytics (";
  for (std::size_t r = 0; r < rows; ++r)
    gp << (r ? ", " : "") << double_quoted(fig.rows[r].label) << " " << rows - 1 - r;
  gp << ") font \",10\"\n";
  gp << "set lmargin 54\n";
  gp << "set object 1 rect from " << num(-fig.margin_pct) << ", graph 0 to " << num(fig.margin_pct)
     << ", graph 1 behind fc rgb \"#eeeeee\" fs solid noborder\n";
  gp << "set arrow from 0, graph 0 to 0, graph 1 nohead lc rgb \"#999999\" lw 1\n";
  gp << "set key outside top center horizontal maxrows 1 width 2\n";
  std::vector<std::string> clauses;
  for (std::size_t c = 0; c < counts; ++c) {
    const std::string colour = kPalette[c % std::size(kPalette)];
    const std::string title = std::to_string(fig.seed_counts[c]) + " seeds";
    if (drawn[c]) {
      const std::string src = single_quoted((tmp.path() / ("count-" + std::to_string(c) + ".dat")).string());
      clauses.push_back(src + " using 1:2:3:4 with xerrorbars pt 7 ps 0.8 lw 1.5 lc rgb \"" + colour + "\" title " +
                        double_quoted(title));
    }
    if (alone[c]) {
      const std::string src = single_quoted((tmp.path() / ("points-" + std::to_string(c) + ".dat")).string());
      clauses.push_back(
          src + " using 1:2 with points pt 6 ps 1 lc rgb \"" + colour + "\" title " +
          double_quoted(title + (drawn[c] ? std::string(", no interval") : " (too few for an interval)")));
    }
  }
  write_plot(gp, clauses);
  gp << "set output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

void write_worlds_figure(const WorldsFigure& fig, const std::string& png_path, const PlotOptions& options) {
  const std::size_t points = fig.effect_pct.size();
  if (fig.panels.empty() || points == 0 || fig.verdicts.size() != points)
    throw std::runtime_error("a worlds figure needs panels and one verdict per point: " + png_path);
  for (const WorldsPanel& p : fig.panels)
    if (p.x.size() != points) throw std::runtime_error("a worlds panel needs one value per point: " + png_path);
  // One data file per verdict; a row per point: the effect, then each panel's x.
  constexpr const char* kVerdicts[] = {"agrees", "differs", "inconclusive", "not run"};
  constexpr const char* kStyle[] = {"pt 7 ps 1.1 lc rgb \"#55A868\"", "pt 2 ps 1.3 lw 2 lc rgb \"#C44E52\"",
                                    "pt 6 ps 1.1 lc rgb \"#888888\"", "pt 1 ps 1 lc rgb \"#BBBBBB\""};
  TempDir tmp;
  double lo = -fig.margin_pct, hi = fig.margin_pct;
  std::vector<bool> any(std::size(kVerdicts), false);
  for (std::size_t v = 0; v < std::size(kVerdicts); ++v) {
    std::ofstream out(tmp.path() / ("verdict-" + std::to_string(v) + ".dat"));
    for (std::size_t i = 0; i < points; ++i) {
      if (fig.verdicts[i] != kVerdicts[v] || !std::isfinite(fig.effect_pct[i])) continue;
      out << num(fig.effect_pct[i]);
      for (const WorldsPanel& p : fig.panels) out << ' ' << num(p.x[i]);
      out << '\n';
      lo = std::min(lo, fig.effect_pct[i]);
      hi = std::max(hi, fig.effect_pct[i]);
      any[v] = true;
    }
    if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
  }
  const double pad = 0.08 * (hi - lo) + 1e-9;
  const std::size_t n = fig.panels.size(), cols = std::min<std::size_t>(n, 5), rows = (n + cols - 1) / cols;
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << options.width_px << "," << 120 + 330 * rows
     << " font \"DejaVu Sans,10\" noenhanced\n";
  gp << "set output " << single_quoted(png_path + ".partial") << "\n";
  gp << "set encoding utf8\nset grid ytics lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics "
        "nomirror\n";
  gp << "set yrange [" << num(lo - pad) << ":" << num(hi + pad) << "]\n";
  gp << "set multiplot layout " << rows << "," << cols << " title " << double_quoted(fig.title)
     << " font \",12\" margins 0.05,0.99,0.1,0.84 spacing 0.04,0.16\n";
  for (std::size_t k = 0; k < n; ++k) {
    const WorldsPanel& p = fig.panels[k];
    gp << "set title " << double_quoted(p.key) << " font \",10\"\n";
    gp << (k % cols == 0 ? "set ylabel " + double_quoted(fig.y_label) + "\n" : std::string("unset ylabel\n"));
    if (!p.levels.empty()) {
      gp << "set xrange [-0.5:" << num(static_cast<double>(p.levels.size()) - 0.5) << "]\nset xtics (";
      for (std::size_t l = 0; l < p.levels.size(); ++l) {
        std::string label = p.levels[l];
        if (label.size() > 12) label = "level " + std::to_string(l + 1);  // a YAML list: too long to print
        gp << (l ? ", " : "") << double_quoted(label) << " " << l;
      }
      gp << ")\n";
    } else {
      // About four tics of a round step: a panel is narrow.
      double lo = INFINITY, hi = -INFINITY;
      for (double x : p.x) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      const double span = hi > lo ? hi - lo : std::max(std::abs(hi), 1.0);
      const double raw = span / 4.0, decade = std::pow(10.0, std::floor(std::log10(raw)));
      double step = decade;
      for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * decade;
        if (step >= raw) break;
      }
      const double pad = 0.05 * span;
      gp << "set xrange [" << num(lo - pad) << ":" << num(hi + pad) << "]\nset format x \"%g\"\nset xtics "
         << num(std::ceil((lo - pad) / step) * step) << ", " << num(step) << "\n";
    }
    gp << "set object 1 rect from graph 0, first " << num(-fig.margin_pct) << " to graph 1, first "
       << num(fig.margin_pct) << " behind fc rgb \"#eeeeee\" fs solid noborder\n";
    gp << (k == 0 ? "set key at screen 0.5,0.905 center center horizontal maxrows 1 samplen 1.5 width 2\n"
                  : "unset key\n");
    std::vector<std::string> clauses;
    for (std::size_t v = 0; v < std::size(kVerdicts); ++v) {
      if (!any[v]) continue;
      const std::string src = single_quoted((tmp.path() / ("verdict-" + std::to_string(v) + ".dat")).string());
      clauses.push_back(src + " using " + std::to_string(k + 2) + ":1 with points " + kStyle[v] + " title " +
                        double_quoted(std::string("finding ") + kVerdicts[v]));
    }
    write_plot(gp, clauses);
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

void write_benchmark_ratio_figure(const BenchmarkRatioFigure& fig, const std::string& png_path,
                                  const PlotOptions& options) {
  if (fig.worlds.empty() || fig.entries.empty() || fig.points.empty())
    throw std::runtime_error("a benchmark figure needs worlds, entries and points: " + png_path);
  constexpr const char* kColours[] = {"#4C72B0", "#DD8452", "#55A868", "#C44E52", "#8172B3", "#937860"};
  TempDir tmp;
  // The axis ends at kClip times the reference: an entry far worse (a filter that does not filter)
  // would squeeze every other into a sliver; its points stand at the edge as open triangles.
  constexpr double kClip = 4.0;
  double lo = 1.0, hi = 1.0;
  bool clipped = false;
  for (const BenchmarkRatioPoint& p : fig.points) {
    if (!(p.ratio > 0) || !std::isfinite(p.ratio)) continue;
    lo = std::min(lo, p.ratio);
    hi = std::max(hi, std::min(p.ratio, kClip));
    clipped = clipped || p.ratio > kClip;
  }
  // One file per world and target: rows "ratio entry-row", the first entry at the top; and one
  // per world of the clipped points.
  for (std::size_t w = 0; w < fig.worlds.size(); ++w) {
    std::ofstream beyond(tmp.path() / ("w" + std::to_string(w) + "-beyond.dat"));
    for (std::size_t t = 0; t < fig.targets.size(); ++t) {
      std::ofstream out(tmp.path() / ("w" + std::to_string(w) + "-t" + std::to_string(t) + ".dat"));
      for (const BenchmarkRatioPoint& p : fig.points) {
        if (p.world != w || p.target != t || !(p.ratio > 0) || !std::isfinite(p.ratio)) continue;
        (p.ratio > kClip ? beyond : out) << num(std::min(p.ratio, kClip)) << ' ' << fig.entries.size() - 1 - p.entry
                                         << '\n';
      }
      if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
    }
    if (!beyond) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
  }
  const std::size_t n = fig.worlds.size(), cols = std::min<std::size_t>(n, 3), rows = (n + cols - 1) / cols;
  // The key goes with the first panel that has points of the most targets (an empty series has no
  // key entry).
  std::size_t key_world = 0, key_targets = 0;
  for (std::size_t w = 0; w < n; ++w) {
    std::vector<bool> has(fig.targets.size(), false);
    for (const BenchmarkRatioPoint& p : fig.points)
      if (p.world == w && p.target < has.size()) has[p.target] = true;
    const auto k = static_cast<std::size_t>(std::count(has.begin(), has.end(), true));
    if (k > key_targets) key_world = w, key_targets = k;
  }
  const int panel_h = 140 + 24 * static_cast<int>(fig.entries.size());
  const double height = 130.0 + panel_h * static_cast<double>(rows);
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << options.width_px << "," << static_cast<int>(height)
     << " font \"DejaVu Sans,10\" noenhanced\n";
  gp << "set output " << single_quoted(png_path + ".partial") << "\n";
  gp << "set encoding utf8\nset grid xtics lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics "
        "nomirror\n";
  const double x0 = lo / 1.1, x1 = hi * 1.1;
  gp << "set logscale x\nset xrange [" << num(x0) << ":" << num(x1) << "]\nset xtics (";
  // Round tics, none closer to the one before than a twelfth of the axis (in log), 1 always.
  const double min_gap = std::log(x1 / x0) / 12.0;
  double last = -INFINITY;
  bool first_tic = true;
  for (double t : {0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 4.0, 5.0, 10.0}) {
    if (t < x0 || t > x1 || (t != 1.0 && std::log(t) - last < min_gap) || (t < 1.0 && std::log(1.0 / t) < min_gap))
      continue;
    gp << (first_tic ? "" : ", ") << double_quoted(t == kClip && clipped ? "4 or more" : num(t)) << " " << num(t);
    first_tic = false;
    last = std::log(t);
  }
  gp << ")\n";
  gp << "set yrange [-0.6:" << num(static_cast<double>(fig.entries.size()) - 0.4) << "]\nset ytics (";
  for (std::size_t e = 0; e < fig.entries.size(); ++e)
    gp << (e ? ", " : "") << double_quoted(fig.entries[e]) << " " << fig.entries.size() - 1 - e;
  gp << ")\n";
  gp << "set multiplot layout " << rows << "," << cols << " title " << double_quoted(fig.title)
     << " font \",12\" margins 0.07,0.99," << num(50.0 / height) << "," << num(1.0 - 110.0 / height) << " spacing 0.05,"
     << num(110.0 / height) << "\n";
  for (std::size_t w = 0; w < n; ++w) {
    gp << "set title " << double_quoted(fig.worlds[w]) << " font \",10\"\n";
    gp << "set xlabel \"median / the reference's median\"\n";
    gp << "set arrow 1 from 1, graph 0 to 1, graph 1 nohead lc rgb \"#555555\" dt 2\n";
    gp << (w == key_world ? "set key at screen 0.5," + num(1.0 - 50.0 / height) +
                                " center center horizontal maxrows 1 samplen 0.5 width 0 font \",9\"\n"
                          : std::string("unset key\n"));
    std::vector<std::string> clauses;
    for (std::size_t t = 0; t < fig.targets.size(); ++t) {
      const std::string src =
          single_quoted((tmp.path() / ("w" + std::to_string(w) + "-t" + std::to_string(t) + ".dat")).string());
      clauses.push_back(src + " using 1:2 with points pt " + std::to_string(5 + 2 * static_cast<int>(t % 4)) +
                        " ps 1.1 lc rgb \"" + kColours[t % std::size(kColours)] + "\" title " +
                        double_quoted(fig.targets[t]));
    }
    if (clipped) {
      clauses.push_back(single_quoted((tmp.path() / ("w" + std::to_string(w) + "-beyond.dat")).string()) +
                        " using 1:2 with points pt 8 ps 1.3 lc rgb \"#333333\" title \"4 or more times\"");
    }
    write_plot(gp, clauses);
  }
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

void write_benchmark_cost_figure(const BenchmarkCostFigure& fig, const std::string& png_path,
                                 const PlotOptions& options) {
  const std::size_t n = fig.entries.size();
  if (n == 0 || fig.cost.size() != n || fig.score.size() != n || fig.lo.size() != n || fig.hi.size() != n)
    throw std::runtime_error("a benchmark cost figure needs one cost and score per entry: " + png_path);
  TempDir tmp;
  {
    std::ofstream out(tmp.path() / "cost.dat");
    for (std::size_t e = 0; e < n; ++e) {
      if (!(fig.cost[e] > 0) || !std::isfinite(fig.score[e])) continue;
      out << num(fig.cost[e]) << ' ' << num(fig.score[e]) << ' ' << num(fig.lo[e]) << ' ' << num(fig.hi[e]) << ' '
          << double_quoted(fig.entries[e]) << '\n';
    }
    if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
  }
  const std::string src = single_quoted((tmp.path() / "cost.dat").string());
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << std::min(options.width_px, 1100)
     << ",700 font \"DejaVu Sans,10\" noenhanced\n";
  gp << "set output " << single_quoted(png_path + ".partial") << "\n";
  gp << "set encoding utf8\nset grid lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics nomirror\n";
  gp << "set title " << double_quoted(fig.title)
     << " font \",12\"\nset logscale xy\nset format x \"%g\"\nset format y \"%g\"\n"
        "set offsets graph 0.08, graph 0.08, graph 0.05, graph 0.05\n";
  gp << "set xlabel \"CPU seconds per simulated second (median of the entry's runs)\"\n";
  gp << "set ylabel \"score (geometric mean of median / the reference's; 1: the reference)\"\n";
  gp << "set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead lc rgb \"#555555\" dt 2\nunset key\n";
  write_plot(gp, {src + " using 1:2:3:4 with yerrorbars pt 7 ps 1 lc rgb \"#4C72B0\"",
                  src + " using 1:2:5 with labels offset char 1,0.6 left font \",9\""});
  gp << "set output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

void write_network_fit_figure(const NetworkFitFigure& fig, const std::string& png_path, const PlotOptions& options) {
  TempDir tmp;
  auto write_columns = [&](const char* name, const std::vector<double>& x, const std::vector<double>& a,
                           const std::vector<double>& b) {
    std::ofstream out(tmp.path() / name);
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      if (!std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
      out << num(x.empty() ? static_cast<double>(i + 1) : x[i]) << ' ' << num(a[i]) << ' ' << num(b[i]) << '\n';
    }
    if (!out) throw std::runtime_error("cannot write the figure's data in " + tmp.path().string());
    return single_quoted((tmp.path() / name).string());
  };
  const std::string cdf = write_columns("cdf.dat", fig.cdf_x, fig.cdf_trace, fig.cdf_model);
  const std::string qq = write_columns("qq.dat", fig.qq_trace, fig.qq_trace, fig.qq_model);
  const std::string acf = write_columns("acf.dat", {}, fig.acf_trace, fig.acf_model);
  const std::string runs = write_columns("runs.dat", {}, fig.runs_trace, fig.runs_model);
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << std::min(options.width_px, 1400) << "," << std::min(options.height_px, 950)
     << " font \"DejaVu Sans,10\" noenhanced\n";
  gp << "set output " << single_quoted(png_path + ".partial") << "\n";
  gp << "set encoding utf8\nset grid lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#555555\"\nset tics nomirror\n";
  gp << "set multiplot layout 2,2 title " << double_quoted(fig.title) << " font \",12\"\n";
  gp << "set key bottom right\n";
  const std::string trace_style = "lw 2 lc rgb \"#4C72B0\"", model_style = "lw 2 lc rgb \"#DD8452\" dt 2";
  gp << "set title \"latency distribution\"\nset xlabel \"latency, s\"\nset ylabel \"CDF\"\n";
  write_plot(gp, {cdf + " using 1:2 with steps " + trace_style + " title \"trace\"",
                  cdf + " using 1:3 with lines " + model_style + " title \"fitted model\""});
  gp << "set title \"QQ: latency quantiles 1-99 %\"\nset xlabel \"trace, s\"\nset ylabel \"fitted model, s\"\n"
        "set key top left\n";
  write_plot(gp, {qq + " using 2:3 with points pt 7 ps 0.6 lc rgb \"#4C72B0\" title \"quantiles\"",
                  qq + " using 2:2 with lines lc rgb \"#555555\" dt 2 title \"x = y\""});
  gp << "set title \"autocorrelation of latency\"\nset xlabel \"lag, messages\"\nset ylabel \"autocorrelation\"\n"
        "set key top right\n";
  write_plot(gp, {acf + " using 1:2 with linespoints pt 7 ps 0.5 " + trace_style + " title \"trace\"",
                  acf + " using 1:3 with linespoints pt 6 ps 0.5 " + model_style + " title \"fitted model\""});
  gp << "set title \"loss runs\"\nset xlabel \"run length, messages (the last: that many or more)\"\n"
        "set ylabel \"share of loss runs\"\nset style fill solid 0.6 border -1\nset boxwidth 0.4\n"
        "set xtics 1\n";
  write_plot(gp, {runs + " using ($1-0.2):2 with boxes lc rgb \"#4C72B0\" title \"trace\"",
                  runs + " using ($1+0.2):3 with boxes lc rgb \"#DD8452\" title \"fitted model\""});
  gp << "unset multiplot\nset output\n";
  draw_with_gnuplot(tmp, gp.str(), png_path, options);
}

}  // namespace wmsim
