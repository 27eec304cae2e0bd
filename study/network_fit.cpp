#include "study/network_fit.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "scenarios/scenario_io.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

constexpr int kComparedStates = 3;

const std::vector<std::string>& fit_files() {
  static const std::vector<std::string> f{"network.yaml", "fit.yaml",      "cdf.csv", "qq.csv",
                                          "acf.csv",      "loss_runs.csv", "fit.png"};
  return f;
}

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

// The rows of one link, when asked for.
NetworkTrace select_link(const NetworkTrace& all, const std::string& link) {
  if (link.empty()) return all;
  if (!all.has_links())
    throw InputError("--link " + link + ": the trace " + all.source + " has no link column; leave --link out");
  NetworkTrace t;
  t.source = all.source + " (link " + link + ")";
  for (std::size_t i = 0; i < all.rows(); ++i) {
    if (all.link[i] != link) continue;
    t.latency_s.push_back(all.latency_s[i]);
    if (all.timed()) t.send_s.push_back(all.send_s[i]);
    t.link.push_back(all.link[i]);
    t.line.push_back(all.line[i]);
  }
  if (t.rows() == 0) throw InputError("--link " + link + ": the trace " + all.source + " has no rows of that link");
  return t;
}

double significant(double x, int digits) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return std::strtod(buf, nullptr);
}

// The network section of a scenario with these network parameters, as the scenario writer
// writes it, each estimate to 6 significant digits (where that keeps a mean above its minimum).
std::string network_block(const NetworkParams& fitted) {
  NetworkParams p = fitted;
  p.good_fraction = significant(p.good_fraction, 6);
  p.mean_bad_dwell = significant(p.mean_bad_dwell, 6);
  for (LinkStateParams* l : {&p.good, &p.bad}) {
    LinkStateParams r{significant(l->latency_min, 6), significant(l->latency_mean, 6), significant(l->latency_sd, 6),
                      significant(l->loss, 6)};
    if (r.latency_mean_exceeds_min() && r.latency_sd > 0.0) *l = r;
  }
  Scenario s;
  s.network = p;
  const std::string all = scenario_to_yaml(s);
  const std::size_t a = all.find("\nnetwork:");
  std::size_t b = a + 1;
  while (true) {
    b = all.find('\n', b);
    if (b == std::string::npos || b + 1 >= all.size() || all[b + 1] != ' ') break;
    ++b;
  }
  return all.substr(a + 1, b - a);
}

void write_csv(const fs::path& path, const std::vector<std::string>& columns,
               const std::vector<std::vector<double>>& rows) {
  CsvWriter w(path.string(), columns);
  for (const auto& r : rows) {
    for (double x : r) {
      if (std::isfinite(x))
        w.cell(x);
      else
        w.empty();
    }
    w.end_row();
  }
  w.commit();
}

std::string fit_yaml(const NetworkFitResult& r, const std::string& sha256) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "trace" << YAML::Value << r.trace.source;
  y << YAML::Key << "trace_sha256" << YAML::Value << sha256;
  y << YAML::Key << "messages" << YAML::Value << r.trace.rows();
  y << YAML::Key << "interval_s" << YAML::Value << r.interval_s;
  y << YAML::Key << "interval_from" << YAML::Value << r.interval_from;
  y << YAML::Key << "states" << YAML::Value << r.fits[r.chosen].states;
  y << YAML::Key << "bic_best_states" << YAML::Value << r.bic_best;
  y << YAML::Key << "fits" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < r.fits.size(); ++i) {
    const NetworkFit& f = r.fits[i];
    y << YAML::BeginMap;
    y << YAML::Key << "states" << YAML::Value << f.states;
    y << YAML::Key << "log_likelihood" << YAML::Value << f.log_likelihood;
    y << YAML::Key << "parameters" << YAML::Value << f.parameters;
    y << YAML::Key << "bic" << YAML::Value << f.bic;
    y << YAML::Key << "ks" << YAML::Value << r.checks[i].ks;
    y << YAML::Key << "iterations" << YAML::Value << f.iterations;
    y << YAML::Key << "converged" << YAML::Value << f.converged;
    y << YAML::Key << "state" << YAML::Value << YAML::BeginSeq;
    for (int j = 0; j < f.states; ++j) {
      const FittedState& s = f.state[static_cast<std::size_t>(j)];
      y << YAML::Flow << YAML::BeginMap;
      y << YAML::Key << "share" << YAML::Value << f.stationary[static_cast<std::size_t>(j)];
      y << YAML::Key << "loss" << YAML::Value << s.loss;
      y << YAML::Key << "latency_min" << YAML::Value << s.latency_min;
      y << YAML::Key << "latency_mean" << YAML::Value << s.latency_mean();
      y << YAML::Key << "latency_sd" << YAML::Value << s.latency_sd();
      y << YAML::Key << "gamma_shape" << YAML::Value << s.shape;
      y << YAML::EndMap;
    }
    y << YAML::EndSeq;
    y << YAML::Key << "transition" << YAML::Value << YAML::BeginSeq;
    for (int a = 0; a < f.states; ++a) {
      y << YAML::Flow << YAML::BeginSeq;
      for (int b = 0; b < f.states; ++b) y << f.p(a, b);
      y << YAML::EndSeq;
    }
    y << YAML::EndSeq;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::EndMap;
  return "# wmsim network fit: the hidden-Markov model fitted with 1, 2 and 3 states (docs/network.md)\n" +
         std::string(y.c_str()) + "\n";
}

}  // namespace

NetworkFitResult fit_network_trace(const NetworkFitRequest& q) {
  return fit_network_trace(q, read_network_trace(q.trace_path, q.unit));
}

NetworkFitResult fit_network_trace(const NetworkFitRequest& q, const NetworkTrace& trace) {
  NetworkFitResult r;
  r.trace = select_link(trace, q.link);
  if (q.interval_s) {
    if (!(*q.interval_s > 0.0) || !std::isfinite(*q.interval_s))
      throw InputError("--interval: " + fixed(*q.interval_s, 6) + " is out of range; allowed: > 0 s");
    r.interval_s = *q.interval_s;
    r.interval_from = "--interval";
  } else if (r.trace.timed() && r.trace.rows() > 1 && r.trace.send_s.back() > r.trace.send_s.front()) {
    r.interval_s = (r.trace.send_s.back() - r.trace.send_s.front()) / static_cast<double>(r.trace.rows() - 1);
    r.interval_from = "the mean gap of send_time";
  } else {
    r.interval_s = 0.03;
    r.interval_from = "the thesis's period: the trace has no send times; --interval sets it";
  }
  if (q.states < 1 || q.states > 4)
    throw InputError("--states: " + std::to_string(q.states) + " is out of range; allowed: 1 to 4");
  // The requested K first (a trace too short for it is refused), then each other K of 1-3 the
  // trace has messages enough for (20 per state).
  std::vector<int> ks{q.states};
  for (int k = 1; k <= kComparedStates; ++k)
    if (k != q.states && r.trace.rows() >= static_cast<std::size_t>(20 * k)) ks.push_back(k);
  std::sort(ks.begin() + 1, ks.end());
  double best_bic = std::numeric_limits<double>::infinity();
  std::vector<std::pair<NetworkFit, NetworkFitCheck>> fits;
  for (int k : ks) {
    NetworkFitOptions o;
    o.states = k;
    o.seed = q.seed;
    NetworkFit f = fit_network(r.trace, o);
    NetworkFitCheck c = check_fit(r.trace, f, q.seed);
    fits.emplace_back(std::move(f), std::move(c));
  }
  std::sort(fits.begin(), fits.end(), [](const auto& a, const auto& b) { return a.first.states < b.first.states; });
  for (auto& [f, c] : fits) {
    if (f.states == q.states) r.chosen = r.fits.size();
    if (f.states <= kComparedStates && f.bic < best_bic) {
      best_bic = f.bic;
      r.bic_best = f.states;
    }
    r.fits.push_back(std::move(f));
    r.checks.push_back(std::move(c));
  }
  const NetworkFit& f = r.fits[r.chosen];
  if (f.states <= 2) {
    std::string note;
    r.scenario_block = network_block(fitted_network_params(f, r.interval_s, &note));
    r.note = note;
  } else {
    r.note = "no scenario block: the network model of a run has two states (fit.yaml holds the " +
             std::to_string(f.states) + "-state fit)";
  }

  StagedFolder folder(q.out_dir, "network fit", [](const std::string& name) {
    const auto& files = fit_files();
    return std::find(files.begin(), files.end(), name) != files.end();
  });
  const fs::path dir(folder.path());
  if (!r.scenario_block.empty()) {
    write_file_atomically((dir / "network.yaml").string(),
                          "# The network fitted to " + r.trace.source + " by wmsim network fit (" +
                              std::to_string(f.states) + (f.states == 1 ? " state" : " states") +
                              "): a scenario of the thesis world on it, `wmsim run network.yaml`,\n"
                              "# or the block to paste into a scenario.\n" +
                              r.scenario_block);
  }
  write_file_atomically((dir / "fit.yaml").string(), fit_yaml(r, q.trace_sha256));
  const NetworkFitCheck& c = r.checks[r.chosen];
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < c.cdf_x.size(); ++i) rows.push_back({c.cdf_x[i], c.cdf_trace[i], c.cdf_model[i]});
  write_csv(dir / "cdf.csv", {"latency_s", "trace", "model"}, rows);
  rows.clear();
  for (std::size_t i = 0; i < c.qq_trace.size(); ++i)
    rows.push_back({static_cast<double>(i + 1) / 100.0, c.qq_trace[i], c.qq_model[i]});
  write_csv(dir / "qq.csv", {"quantile", "trace_s", "model_s"}, rows);
  rows.clear();
  for (std::size_t i = 0; i < c.acf_trace.size(); ++i)
    rows.push_back({static_cast<double>(i + 1), c.acf_trace[i], c.acf_model[i]});
  write_csv(dir / "acf.csv", {"lag", "trace", "model"}, rows);
  rows.clear();
  for (std::size_t i = 0; i < c.loss_runs_trace.size(); ++i)
    rows.push_back({static_cast<double>(i + 1), c.loss_runs_trace[i], c.loss_runs_model[i]});
  write_csv(dir / "loss_runs.csv", {"length", "trace", "model"}, rows);
  NetworkFitFigure fig;
  fig.title = "network fit of " + fs::path(r.trace.source).filename().string() + ": " + std::to_string(f.states) +
              (f.states == 1 ? " state" : " states") + ", KS " + fixed(c.ks, 4);
  fig.cdf_x = c.cdf_x;
  fig.cdf_trace = c.cdf_trace;
  fig.cdf_model = c.cdf_model;
  fig.qq_trace = c.qq_trace;
  fig.qq_model = c.qq_model;
  fig.acf_trace = c.acf_trace;
  fig.acf_model = c.acf_model;
  fig.runs_trace = c.loss_runs_trace;
  fig.runs_model = c.loss_runs_model;
  write_network_fit_figure(fig, (dir / "fit.png").string(), q.plot);
  folder.commit();
  r.out_dir = folder.final_path();
  return r;
}

std::string network_fit_text(const NetworkFitResult& r) {
  std::ostringstream o;
  std::size_t lost = 0;
  for (double x : r.trace.latency_s) lost += std::isnan(x);
  const NetworkFit& f = r.fits[r.chosen];
  const NetworkFitCheck& c = r.checks[r.chosen];
  o << "wmsim network fit: " << r.trace.source << ", " << r.trace.rows() << " messages ("
    << fixed(100.0 * static_cast<double>(lost) / static_cast<double>(r.trace.rows()), 1) << " % lost), "
    << fixed(r.interval_s, 4) << " s apart (" << r.interval_from << ")\n";
  o << "states  log-likelihood  parameters           BIC      KS  converged\n";
  for (std::size_t i = 0; i < r.fits.size(); ++i) {
    const NetworkFit& g = r.fits[i];
    char line[160];
    std::snprintf(line, sizeof line, "%-6d  %14.1f  %10d  %12.1f  %6.4f  %s%s\n", g.states, g.log_likelihood,
                  g.parameters, g.bic, r.checks[i].ks, g.converged ? "yes" : "no",
                  g.states == r.bic_best ? "   <- least BIC" : "");
    o << line;
  }
  o << f.states << (f.states == 1 ? " state" : " states") << " (--states), BIC prefers " << r.bic_best << ":\n";
  o << "state  share    loss  latency_min     mean       sd   (s)\n";
  for (int j = 0; j < f.states; ++j) {
    const FittedState& s = f.state[static_cast<std::size_t>(j)];
    const std::string name = f.states == 2 ? (j == 0 ? "good" : "bad") : std::to_string(j + 1);
    char line[160];
    std::snprintf(line, sizeof line, "%-5s  %5.3f  %6.4f  %11.4f  %7.4f  %7.4f\n", name.c_str(),
                  f.stationary[static_cast<std::size_t>(j)], s.loss, s.latency_min, s.latency_mean(), s.latency_sd());
    o << line;
  }
  o << "fit against the trace: KS " << fixed(c.ks, 4) << "; loss " << fixed(c.loss_trace, 4) << " (model "
    << fixed(c.loss_model, 4) << "); latency autocorrelation at lag 1 " << fixed(c.acf_trace[0], 3) << " (model "
    << fixed(c.acf_model[0], 3) << "), at lag 10 " << fixed(c.acf_trace[9], 3) << " (model " << fixed(c.acf_model[9], 3)
    << ")\n";
  if (!r.note.empty()) o << "note: " << r.note << "\n";
  if (!r.scenario_block.empty()) o << "\n" << r.scenario_block << "\n";
  o << "outputs in " << r.out_dir << "/: " << (r.scenario_block.empty() ? "" : "network.yaml, ")
    << "fit.yaml, cdf.csv, qq.csv, acf.csv, loss_runs.csv, fit.png\n";
  return o.str();
}

}  // namespace wmsim
