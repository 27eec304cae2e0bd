#include "study/consistency_over_runs.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>

namespace wmsim {

AneesBand anees_band(std::size_t runs, int dof, double confidence) {
  const double k = static_cast<double>(runs) * dof;
  const boost::math::chi_squared_distribution<double> chi2(k);
  const double tail = 0.5 * (1.0 - confidence);
  return {boost::math::quantile(chi2, tail) / static_cast<double>(runs),
          boost::math::quantile(chi2, 1.0 - tail) / static_cast<double>(runs)};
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
  std::size_t inside = 0;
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
    inside += anees >= out.band.lo && anees <= out.band.hi;
  }
  if (out.times > 0) {
    out.share_inside = static_cast<double>(inside) / static_cast<double>(out.times);
    out.mean = anees_sum / static_cast<double>(out.times);
  }
  if (!finite.empty()) out.median_nees = median(finite);
  // The runs' own time averages are independent: their mean and its t interval.
  std::vector<double> means;
  for (std::size_t r = 0; r < nees.size(); ++r)
    if (run_count[r] > 0) means.push_back(run_sum[r] / static_cast<double>(run_count[r]));
  if (means.size() >= 2) {
    double m = 0.0;
    for (double x : means) m += x;
    m /= static_cast<double>(means.size());
    double ss = 0.0;
    for (double x : means) ss += (x - m) * (x - m);
    const double n = static_cast<double>(means.size());
    const double se = std::sqrt(ss / (n - 1.0) / n);
    const boost::math::students_t_distribution<double> t(n - 1.0);
    const double q = boost::math::quantile(t, 0.5 + 0.5 * confidence);
    out.mean_over_runs = {m, m - q * se, m + q * se, confidence, true};
  }
  return out;
}

}  // namespace wmsim
