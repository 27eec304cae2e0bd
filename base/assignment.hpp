#pragma once
// Assignment of unlabeled sightings to identities (docs/thesis.md §4.4): the pairing of rows with distinct
// columns of minimum total cost, min(rows, cols) pairs, so more sightings than identities and fewer
// are both handled. The Hungarian algorithm (shortest augmenting paths with potentials, O(n^2 m))
// and brute force, which checks it.

#include <vector>

namespace wmsim {

class AssignmentSolver {
 public:
  // With `direct` (the default), when the rows (of the smaller side) all have different cheapest
  // columns, those pairs are taken without the search, which would take exactly them (the same
  // pairs and the same total, to the bit). Without it the search always runs (tests compare).
  explicit AssignmentSolver(bool direct = true) : direct_(direct) {}

  // cost: rows x cols, row-major, finite. Fills row_to_col[0..rows) with the column of each row or
  // -1, and returns the total cost. Allocation-free once it has seen the largest size.
  double solve(const double* cost, int rows, int cols, int* row_to_col);

 private:
  // The direct pairs into p_ when the rows' first cheapest columns all differ (else p_ is left
  // empty and false returned); the shortest-augmenting-path search into p_.
  bool take_cheapest(const double* a, int n, int m);
  void search(const double* a, int n, int m);

  bool direct_;
  std::vector<double> u_, v_, minv_, transposed_;
  std::vector<int> p_, way_;
  std::vector<char> used_;
};

// Every assignment tried (for few rows and columns); same contract as AssignmentSolver::solve.
double assign_brute_force(const double* cost, int rows, int cols, int* row_to_col);

}  // namespace wmsim
