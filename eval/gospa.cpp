#include "eval/gospa.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "base/assignment.hpp"

namespace wmsim {

namespace {

void require_finite(std::span<const Vec2> points) {
  for (const Vec2 v : points) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) throw std::invalid_argument("GOSPA: a point is not finite");
  }
}

}  // namespace

GospaScorer::GospaScorer(double cutoff, double order, double alpha)
    : cutoff_(cutoff),
      order_(order),
      alpha_(alpha),
      cutoff_p_(std::pow(cutoff, order)),
      solver_(std::make_unique<AssignmentSolver>()) {
  if (!(cutoff > 0.0) || !std::isfinite(cutoff) || !(order >= 1.0) || !std::isfinite(order) || !(alpha > 0.0) ||
      !(alpha <= 2.0) || !std::isfinite(cutoff_p_)) {
    throw std::invalid_argument("GOSPA needs cut-off c > 0, order 1 <= p and 0 < alpha <= 2, all finite");
  }
}

GospaScorer::~GospaScorer() = default;
GospaScorer::GospaScorer(GospaScorer&&) noexcept = default;
GospaScorer& GospaScorer::operator=(GospaScorer&&) noexcept = default;

GospaScorer::Matching GospaScorer::match(std::span<const Vec2> estimates, std::span<const Vec2> truth) {
  require_finite(estimates);
  require_finite(truth);
  const int rows = static_cast<int>(estimates.size()), cols = static_cast<int>(truth.size());
  // Estimates are rows, true points columns; resize keeps the capacity, so no allocation once the
  // largest sizes have been seen.
  cost_.resize(estimates.size() * truth.size());
  row_to_col_.resize(estimates.size());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      // min(|g|, c), without the hypot where shorter_than's squares already put g beyond c.
      const Vec2 g = estimates[i] - truth[j];
      const double d = shorter_than(g, cutoff_) ? norm(g) : cutoff_;
      // p = 2 (the default) squares: the same double as pow(d, 2), which rounds d * d correctly.
      cost_[static_cast<std::size_t>(i) * cols + j] = order_ == 2.0 ? d * d : std::pow(d, order_);
    }
  }
  solver_->solve(cost_.data(), rows, cols, row_to_col_.data());
  Matching m;
  for (int i = 0; i < rows; ++i) {
    const int j = row_to_col_[i];
    if (j < 0) continue;
    if (norm(estimates[i] - truth[j]) < cutoff_) {
      ++m.assigned;
      m.localization_sum += cost_[static_cast<std::size_t>(i) * cols + j];
    } else {
      ++m.far_pairs;  // one missed target and one false estimate
    }
  }
  return m;
}

GospaParts GospaScorer::gospa(std::span<const Vec2> estimates, std::span<const Vec2> truth) {
  return parts_of(match(estimates, truth), estimates.size(), truth.size());
}

double GospaScorer::ospa(std::span<const Vec2> estimates, std::span<const Vec2> truth) {
  return ospa_of(match(estimates, truth), estimates.size(), truth.size());
}

GospaScorer::Scores GospaScorer::score(std::span<const Vec2> estimates, std::span<const Vec2> truth) {
  const Matching m = match(estimates, truth);
  Scores s;
  s.gospa = parts_of(m, estimates.size(), truth.size());
  s.ospa = ospa_of(m, estimates.size(), truth.size());
  return s;
}

GospaParts GospaScorer::parts_of(const Matching& m, std::size_t n_estimates, std::size_t n_truth) const {
  const int nx = static_cast<int>(n_estimates), ny = static_cast<int>(n_truth);
  const double inv_p = 1.0 / order_;
  GospaParts r;
  r.assigned = m.assigned;
  r.missed_targets = ny - m.assigned;
  r.false_estimates = nx - m.assigned;
  r.cardinality_error = std::abs(nx - ny);
  r.localization = std::pow(m.localization_sum, inv_p);
  r.assigned_error =
      m.assigned > 0 ? std::pow(m.localization_sum / m.assigned, inv_p) : std::numeric_limits<double>::quiet_NaN();
  // The permutation form: far pairs at c^p, the unpaired points of the larger set at c^p / alpha.
  r.gospa = std::pow(m.localization_sum + cutoff_p_ * m.far_pairs + cutoff_p_ / alpha_ * r.cardinality_error, inv_p);
  if (alpha_ == 2.0) {
    r.missed = std::pow(cutoff_p_ / 2.0 * r.missed_targets, inv_p);
    r.false_tracks = std::pow(cutoff_p_ / 2.0 * r.false_estimates, inv_p);
  } else {
    r.missed = r.false_tracks = std::numeric_limits<double>::quiet_NaN();
  }
  return r;
}

double GospaScorer::ospa_of(const Matching& mt, std::size_t n_estimates, std::size_t n_truth) const {
  const std::size_t n = std::max(n_estimates, n_truth), m = std::min(n_estimates, n_truth);
  if (n == 0) return 0.0;
  const double sum =
      mt.localization_sum + cutoff_p_ * static_cast<double>(static_cast<std::size_t>(mt.far_pairs) + (n - m));
  return std::pow(sum / static_cast<double>(n), 1.0 / order_);
}

GospaParts gospa(std::span<const Vec2> estimates, std::span<const Vec2> truth, double cutoff, double order,
                 double alpha) {
  return GospaScorer(cutoff, order, alpha).gospa(estimates, truth);
}

double ospa(std::span<const Vec2> estimates, std::span<const Vec2> truth, double cutoff, double order) {
  return GospaScorer(cutoff, order).ospa(estimates, truth);
}

}  // namespace wmsim
