#include "base/assignment.hpp"

#include <limits>

namespace wmsim {

bool AssignmentSolver::take_cheapest(const double* a, int n, int m) {
  // When every row's first cheapest column is a column no earlier row has, search() takes exactly
  // those: row i starts with all column potentials still 0, so its first step finds its own
  // cheapest column (the first of equals, as `<` scanning upwards keeps), free, and ends there.
  // Those pairs are taken here, O(n m) instead of O(n^2 m) (sightings of teammates that are
  // apart, most of the time).
  for (int i = 1; i <= n; ++i) {
    const double* row = a + static_cast<std::size_t>(i - 1) * m;
    int best = 1;
    for (int j = 2; j <= m; ++j)
      if (row[j - 1] < row[best - 1]) best = j;
    if (p_[best] != 0) {
      p_.assign(m + 1, 0);
      return false;
    }
    p_[best] = i;
  }
  return true;
}

void AssignmentSolver::search(const double* a, int n, int m) {
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials u (rows), v (columns).
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  way_.assign(m + 1, 0);
  minv_.resize(m + 1);
  used_.resize(m + 1);
  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    minv_.assign(m + 1, inf);
    used_.assign(m + 1, 0);
    do {
      used_[j0] = 1;
      const int i0 = p_[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double cur = a[static_cast<std::size_t>(i0 - 1) * m + (j - 1)] - u_[i0] - v_[j];
        if (cur < minv_[j]) {
          minv_[j] = cur;
          way_[j] = j0;
        }
        if (minv_[j] < delta) {
          delta = minv_[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[p_[j]] += delta;
          v_[j] -= delta;
        } else {
          minv_[j] -= delta;
        }
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {
      const int j1 = way_[j0];
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
}

double AssignmentSolver::solve(const double* cost, int rows, int cols, int* row_to_col) {
  for (int r = 0; r < rows; ++r) row_to_col[r] = -1;
  if (rows == 0 || cols == 0) return 0.0;
  // The algorithm wants n <= m: more rows than columns are solved transposed.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  const double* a = cost;
  if (transpose) {
    transposed_.resize(static_cast<std::size_t>(n) * m);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c)
        transposed_[static_cast<std::size_t>(c) * m + r] = cost[static_cast<std::size_t>(r) * cols + c];
    }
    a = transposed_.data();
  }
  // p[j]: the row (1-based) matched to column j (1-based; 0 = none).
  p_.assign(m + 1, 0);
  if (!direct_ || !take_cheapest(a, n, m)) search(a, n, m);
  double total = 0.0;
  for (int j = 1; j <= m; ++j) {
    if (p_[j] == 0) continue;
    const int i = p_[j] - 1, c = j - 1;
    total += a[static_cast<std::size_t>(i) * m + c];
    if (transpose) {
      row_to_col[c] = i;
    } else {
      row_to_col[i] = c;
    }
  }
  return total;
}

namespace {

struct Search {
  const double* cost;
  int rows, cols;
  bool transpose;
  std::vector<int> current, best;
  std::vector<char> used;
  double best_total = std::numeric_limits<double>::infinity();

  double at(int i, int j) const {
    return transpose ? cost[static_cast<std::size_t>(j) * cols + i] : cost[static_cast<std::size_t>(i) * cols + j];
  }
  // Row i (of the smaller side) takes each free column in turn.
  void go(int i, int n, int m, double total) {
    if (i == n) {
      if (total < best_total) {
        best_total = total;
        best = current;
      }
      return;
    }
    for (int j = 0; j < m; ++j) {
      if (used[j]) continue;
      used[j] = 1;
      current[i] = j;
      go(i + 1, n, m, total + at(i, j));
      used[j] = 0;
    }
  }
};

}  // namespace

double assign_brute_force(const double* cost, int rows, int cols, int* row_to_col) {
  for (int r = 0; r < rows; ++r) row_to_col[r] = -1;
  if (rows == 0 || cols == 0) return 0.0;
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  Search s{cost, rows, cols, transpose, std::vector<int>(n), {}, std::vector<char>(m, 0)};
  s.go(0, n, m, 0.0);
  for (int i = 0; i < n; ++i) {
    if (transpose) {
      row_to_col[s.best[i]] = i;
    } else {
      row_to_col[i] = s.best[i];
    }
  }
  return s.best_total;
}

}  // namespace wmsim
