#pragma once
// Multi-target metrics between a finite set of estimated points X and true points Y (2-D, m),
// with cut-off c > 0 and order p >= 1; both are metrics on finite sets (the triangle inequality
// holds), and neither needs labels.
//
// GOSPA (Rahmathullah, Garcia-Fernandez and Svensson, "Generalized optimal sub-pattern assignment
// metric", FUSION 2017), with d_c(x, y) = min(|x - y|, c) and, for |X| <= |Y| (else swapped),
//   GOSPA = ( min over injections pi of sum_i d_c(x_i, y_pi(i))^p + c^p / alpha (|Y| - |X|) )^(1/p),
// 0 < alpha <= 2. For alpha = 2 (the usual choice) it equals the paper's assignment form
//   GOSPA^p = min over assignments gamma of sum_{(i,j) in gamma} |x_i - y_j|^p
//             + c^p / 2 (|X| + |Y| - 2 |gamma|),
// where only pairs closer than c may be assigned: a pair at c or farther is one missed target and
// one false estimate (c^p / 2 each). It splits exactly, GOSPA^p = L^p + M^p + F^p, into
//   localization L = (sum of assigned |x_i - y_j|^p)^(1/p),
//   missed       M = (c^p / 2 * true points not assigned)^(1/p),
//   false        F = (c^p / 2 * estimates not assigned)^(1/p).
// L grows with the number of pairs assigned, so beside it the error per assigned target,
// (L^p / assigned)^(1/p) (the p-mean distance of the assigned pairs), compares trackers that
// track different numbers of opponents.
// The minimizing pairing of d_c^p is the same for every alpha (alpha only scales a constant), so
// L and the counts are reported for every alpha; M and F only for alpha = 2 (NaN otherwise).
//
// OSPA (Schuhmacher, Vo and Vo, "A consistent metric for performance evaluation of multi-object
// filters", IEEE TSP 2008), for m = |X| <= n = |Y| (else swapped):
//   OSPA = ( (min over injections pi of sum_i d_c(x_i, y_pi(i))^p + c^p (n - m)) / n )^(1/p),
// 0 when both sets are empty and c when exactly one is. It is the per-target average, bounded by
// c; GOSPA is not normalized, so it grows with the number of targets missed or invented.
//
// Both minimize over the same cost matrix d_c^p with the Hungarian solver of
// base/assignment.hpp.

#include <memory>
#include <span>
#include <vector>

#include "base/geometry.hpp"

namespace wmsim {

class AssignmentSolver;

// GOSPA and its parts (m, except the counts).
struct GospaParts {
  double gospa = 0;              ///< the metric
  double localization = 0;       ///< L, of the assigned pairs
  double assigned_error = 0;     ///< (L^p / assigned)^(1/p); NaN when nothing is assigned
  double missed = 0;             ///< M (NaN unless alpha = 2)
  double false_tracks = 0;       ///< F (NaN unless alpha = 2)
  int assigned = 0;              ///< pairs closer than c in the optimal assignment
  int missed_targets = 0;        ///< true points not assigned, |Y| - assigned
  int false_estimates = 0;       ///< estimates not assigned, |X| - assigned
  double cardinality_error = 0;  ///< ||X| - |Y||
};

// Scores pairs of sets with fixed parameters, reusing its scratch (cost matrix, assignment and
// solver): no allocation once it has seen the largest |X| |Y|.
class GospaScorer {
 public:
  // std::invalid_argument unless 0 < c, 1 <= p and 0 < alpha <= 2, all finite.
  GospaScorer(double cutoff, double order, double alpha = 2.0);
  ~GospaScorer();
  GospaScorer(GospaScorer&&) noexcept;
  GospaScorer& operator=(GospaScorer&&) noexcept;

  // std::invalid_argument when a point is not finite.
  GospaParts gospa(std::span<const Vec2> estimates, std::span<const Vec2> truth);
  double ospa(std::span<const Vec2> estimates, std::span<const Vec2> truth);
  // Both of one pair of sets, from one optimal assignment: what gospa() and ospa() return, for
  // half their work.
  struct Scores {
    GospaParts gospa;
    double ospa = 0;
  };
  Scores score(std::span<const Vec2> estimates, std::span<const Vec2> truth);

  double cutoff() const { return cutoff_; }
  double order() const { return order_; }
  double alpha() const { return alpha_; }

 private:
  // The optimal pairing of d_c^p: the pairs closer than c, their sum of d^p, and how many pairs
  // are at c or farther (each costs c^p).
  struct Matching {
    int assigned = 0;
    int far_pairs = 0;
    double localization_sum = 0;
  };
  Matching match(std::span<const Vec2> estimates, std::span<const Vec2> truth);
  GospaParts parts_of(const Matching& m, std::size_t n_estimates, std::size_t n_truth) const;
  double ospa_of(const Matching& m, std::size_t n_estimates, std::size_t n_truth) const;

  double cutoff_, order_, alpha_;
  double cutoff_p_;  ///< c^p
  std::vector<double> cost_;
  std::vector<int> row_to_col_;
  std::unique_ptr<AssignmentSolver> solver_;
};

// One-off scores (allocate their scratch each call).
GospaParts gospa(std::span<const Vec2> estimates, std::span<const Vec2> truth, double cutoff, double order,
                 double alpha = 2.0);
double ospa(std::span<const Vec2> estimates, std::span<const Vec2> truth, double cutoff, double order);

}  // namespace wmsim
