#include "study/consistency_over_runs.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "eval/consistency.hpp"
#include "model/run_layout.hpp"

namespace wmsim {

AneesBand anees_band(std::size_t runs, int dof, double confidence) {
  const double k = static_cast<double>(runs) * dof;
  const boost::math::chi_squared_distribution<double> chi2(k);
  const double tail = 0.5 * (1.0 - confidence);
  return {boost::math::quantile(chi2, tail) / static_cast<double>(runs),
          boost::math::quantile(chi2, 1.0 - tail) / static_cast<double>(runs)};
}

Interval mean_interval(const std::vector<double>& x, double confidence) {
  if (x.size() < 2) return {};
  double m = 0.0;
  for (double v : x) m += v;
  const double n = static_cast<double>(x.size());
  m /= n;
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  const double se = std::sqrt(ss / (n - 1.0) / n);
  const boost::math::students_t_distribution<double> t(n - 1.0);
  const double q = boost::math::quantile(t, 0.5 + 0.5 * confidence);
  return {m, m - q * se, m + q * se, confidence, true};
}

AneesOverRuns anees_over_runs(const std::vector<std::vector<double>>& nees, int dof, double confidence) {
  AneesOverRuns out;
  out.runs = nees.size();
  if (nees.empty()) return out;
  out.band = anees_band(nees.size(), dof, confidence);
  std::size_t longest = 0;
  for (const auto& run : nees) longest = std::max(longest, run.size());
  std::vector<double> finite;
  std::vector<double> run_sum(nees.size(), 0.0);
  std::vector<std::size_t> run_count(nees.size(), 0);
  double anees_sum = 0.0;
  for (std::size_t k = 0; k < longest; ++k) {
    double sum = 0.0;
    bool all = true;
    for (std::size_t r = 0; r < nees.size(); ++r) {
      if (k >= nees[r].size()) {
        all = false;
        continue;
      }
      const double x = nees[r][k];
      if (x < 0) {  // not scored
        all = false;
        continue;
      }
      if (!std::isfinite(x)) {
        ++out.degenerate;
        all = false;
        continue;
      }
      finite.push_back(x);
      run_sum[r] += x;
      ++run_count[r];
      sum += x;
    }
    if (!all) continue;
    const double anees = sum / static_cast<double>(nees.size());
    ++out.times;
    anees_sum += anees;
    out.inside += anees >= out.band.lo && anees <= out.band.hi;
  }
  if (out.times > 0) {
    out.share_inside = static_cast<double>(out.inside) / static_cast<double>(out.times);
    out.mean = anees_sum / static_cast<double>(out.times);
  }
  if (!finite.empty()) out.median_nees = median(finite);
  // The runs' own time averages are independent: their mean and its t interval.
  std::vector<double> means;
  for (std::size_t r = 0; r < nees.size(); ++r)
    if (run_count[r] > 0) means.push_back(run_sum[r] / static_cast<double>(run_count[r]));
  out.mean_over_runs = mean_interval(means, confidence);
  return out;
}

AneesOverRuns anees_over_runs_of_tracks(const std::vector<std::vector<std::vector<double>>>& tracks, int dof,
                                        double confidence) {
  AneesOverRuns out;
  double anees_sum = 0.0;
  std::vector<double> run_sum, finite;
  std::vector<std::size_t> run_count;
  for (const auto& track : tracks) {
    const AneesOverRuns a = anees_over_runs(track, dof, confidence);
    if (a.runs > out.runs) {
      out.runs = a.runs;
      out.band = a.band;
    }
    out.times += a.times;
    out.degenerate += a.degenerate;
    out.inside += a.inside;
    anees_sum += a.mean * static_cast<double>(a.times);
    if (run_sum.size() < track.size()) {
      run_sum.resize(track.size(), 0.0);
      run_count.resize(track.size(), 0);
    }
    for (std::size_t r = 0; r < track.size(); ++r) {
      for (double x : track[r]) {
        if (x < 0 || !std::isfinite(x)) continue;
        run_sum[r] += x;
        ++run_count[r];
        finite.push_back(x);
      }
    }
  }
  if (out.times > 0) {
    out.share_inside = static_cast<double>(out.inside) / static_cast<double>(out.times);
    out.mean = anees_sum / static_cast<double>(out.times);
  }
  if (!finite.empty()) out.median_nees = median(finite);
  std::vector<double> means;
  for (std::size_t r = 0; r < run_sum.size(); ++r)
    if (run_count[r] > 0) means.push_back(run_sum[r] / static_cast<double>(run_count[r]));
  out.mean_over_runs = mean_interval(means, confidence);
  return out;
}

std::vector<std::pair<std::size_t, AneesOverRuns>> anees_of_runs(const std::vector<const SweepJob*>& runs,
                                                                 double confidence) {
  // tracks[target][column][time in µs][run]: the runs' rows lined up by their time (a run with
  // nothing scored in some second has no row for it), a time or track a run lacks not scored.
  std::array<std::map<std::string, std::map<long long, std::vector<double>>>, kNumNeesTargets> tracks;
  std::size_t n = 0;
  for (const SweepJob* r : runs) {
    const std::filesystem::path path = std::filesystem::path(r->run_dir()) / run_layout::kNeesSeries;
    if (!std::filesystem::exists(path)) continue;  // a run of an earlier version
    const NeesSeries s = read_nees_series_csv(path.string());
    for (const NeesTrack& t : s.tracks) {
      auto& by_time = tracks[static_cast<std::size_t>(t.target)][t.column()];
      for (std::size_t i = 0; i < s.times.size(); ++i) {
        auto& at = by_time[std::llround(s.times[i] * 1e6)];
        at.resize(n, kNeesNotScored);
        at.push_back(t.nees[i]);
      }
    }
    ++n;
  }
  std::vector<std::pair<std::size_t, AneesOverRuns>> out;
  for (std::size_t k = 0; k < kNumNeesTargets; ++k) {
    if (tracks[k].empty()) continue;
    std::vector<std::vector<std::vector<double>>> all;
    for (auto& [column, by_time] : tracks[k]) {
      std::vector<std::vector<double>> by_run(n, std::vector<double>(by_time.size(), kNeesNotScored));
      std::size_t i = 0;
      for (auto& [time, values] : by_time) {
        for (std::size_t r = 0; r < values.size(); ++r) by_run[r][i] = values[r];
        ++i;
      }
      all.push_back(std::move(by_run));
    }
    out.emplace_back(k, anees_over_runs_of_tracks(all, nees_dof(kNeesTargets[k]), confidence));
  }
  return out;
}

}  // namespace wmsim
