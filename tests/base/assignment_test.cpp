#include "base/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "base/rng.hpp"

namespace wmsim {
namespace {

// A valid assignment: distinct columns, exactly min(rows, cols) rows assigned, total as claimed.
void check_valid(const std::vector<double>& cost, int rows, int cols, const std::vector<int>& a, double total) {
  std::vector<char> used(static_cast<std::size_t>(cols), 0);
  int assigned = 0;
  double sum = 0.0;
  for (int r = 0; r < rows; ++r) {
    if (a[r] < 0) continue;
    ASSERT_LT(a[r], cols);
    ASSERT_FALSE(used[a[r]]) << "column " << a[r] << " used twice";
    used[a[r]] = 1;
    ++assigned;
    sum += cost[static_cast<std::size_t>(r) * cols + a[r]];
  }
  EXPECT_EQ(assigned, std::min(rows, cols));
  EXPECT_NEAR(sum, total, 1e-9);
}

TEST(Assignment, HungarianEqualsBruteForceOnRandomMatrices) {
  Rng rng(1, "assignment");
  AssignmentSolver solver;
  int ties = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int rows = static_cast<int>(rng.below(7)), cols = static_cast<int>(rng.below(7));
    std::vector<double> cost(static_cast<std::size_t>(rows) * cols);
    // Squared distances like the world model's, and now and then integer costs full of ties.
    const bool integer = trial % 4 == 0;
    for (auto& c : cost) c = integer ? static_cast<double>(rng.below(4)) : rng.uniform(0.0, 9.0) * rng.uniform();
    std::vector<int> a(static_cast<std::size_t>(rows)), b(static_cast<std::size_t>(rows));
    const double hungarian = solver.solve(cost.data(), rows, cols, a.data());
    const double brute = assign_brute_force(cost.data(), rows, cols, b.data());
    ASSERT_NEAR(hungarian, brute, 1e-9) << "trial " << trial << " " << rows << "x" << cols;
    check_valid(cost, rows, cols, a, hungarian);
    check_valid(cost, rows, cols, b, brute);
    ties += a != b;
  }
  EXPECT_GT(ties, 0);  // different optimal pairings of equal cost occurred, and both were right
}

// The direct pairs are what the search finds, to the bit: on random matrices (squared distances,
// apart or crowded, and integer costs full of ties), both ways give the same pairs and total.
TEST(Assignment, DirectPairsAreTheSearchsOwn) {
  Rng rng(3, "assignment");
  AssignmentSolver direct, search(false);
  int taken_directly = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int rows = 1 + static_cast<int>(rng.below(9)), cols = 1 + static_cast<int>(rng.below(20));
    std::vector<double> cost(static_cast<std::size_t>(rows) * cols);
    const int kind = trial % 4;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        double& x = cost[static_cast<std::size_t>(r) * cols + c];
        if (kind == 0)
          x = static_cast<double>(rng.below(3));  // ties
        else if (kind == 1)
          x = rng.uniform(0.0, 9.0);  // crowded
        else
          x = (r % cols == c ? 0.0 : 4.0) + rng.uniform(0.0, kind == 2 ? 0.5 : 3.0);  // apart, mostly
      }
    }
    std::vector<int> a(static_cast<std::size_t>(rows)), b(static_cast<std::size_t>(rows));
    const double ta = direct.solve(cost.data(), rows, cols, a.data());
    const double tb = search.solve(cost.data(), rows, cols, b.data());
    ASSERT_EQ(a, b) << "trial " << trial << " " << rows << "x" << cols;
    ASSERT_EQ(std::memcmp(&ta, &tb, sizeof ta), 0) << "trial " << trial;
    // Whether this one was taken directly: every row of the smaller side at its own first cheapest.
    const bool t = rows > cols;
    const int n = t ? cols : rows, m = t ? rows : cols;
    std::vector<char> seen(static_cast<std::size_t>(m), 0);
    bool distinct = true;
    for (int i = 0; i < n && distinct; ++i) {
      int best = 0;
      for (int j = 1; j < m; ++j) {
        const auto at = [&](int k) {
          return t ? cost[static_cast<std::size_t>(k) * cols + i] : cost[static_cast<std::size_t>(i) * cols + k];
        };
        if (at(j) < at(best)) best = j;
      }
      distinct = !seen[static_cast<std::size_t>(best)];
      seen[static_cast<std::size_t>(best)] = 1;
    }
    taken_directly += distinct;
  }
  EXPECT_GT(taken_directly, 1000);  // the shortcut was taken often, and not always
  EXPECT_LT(taken_directly, 3900);
}

TEST(Assignment, LargerThanBruteForceCanReach) {
  // 40 sightings of 40 identities, each near its own: the assignment is the identity.
  Rng rng(2, "assignment");
  const int n = 40;
  std::vector<double> cost(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c)
      cost[static_cast<std::size_t>(r) * n + c] = r == c ? rng.uniform(0.0, 0.1) : 1.0 + rng.uniform();
  }
  AssignmentSolver solver;
  std::vector<int> a(n);
  solver.solve(cost.data(), n, n, a.data());
  for (int r = 0; r < n; ++r) EXPECT_EQ(a[r], r);
}

TEST(Assignment, MoreSightingsThanIdentitiesAndFewer) {
  // 3 sightings, 2 identities: the farthest sighting stays unassigned.
  const std::vector<double> three_by_two{0.1, 5.0,   // sighting 0 is identity 0
                                         4.0, 0.2,   // sighting 1 is identity 1
                                         3.0, 3.0};  // sighting 2 is nobody
  AssignmentSolver solver;
  std::vector<int> a(3);
  EXPECT_NEAR(solver.solve(three_by_two.data(), 3, 2, a.data()), 0.3, 1e-12);
  EXPECT_EQ(a, (std::vector<int>{0, 1, -1}));
  // 1 sighting, 3 identities: the closest.
  const std::vector<double> one_by_three{2.0, 0.5, 1.0};
  std::vector<int> b(1);
  EXPECT_NEAR(solver.solve(one_by_three.data(), 1, 3, b.data()), 0.5, 1e-12);
  EXPECT_EQ(b[0], 1);
  // Greedy would take the 1.0 pair first and pay 1 + 10; the optimum pays 2 + 2.
  const std::vector<double> trap{1.0, 2.0, 2.0, 10.0};
  std::vector<int> c(2);
  EXPECT_NEAR(solver.solve(trap.data(), 2, 2, c.data()), 4.0, 1e-12);
  EXPECT_EQ(c, (std::vector<int>{1, 0}));
  // Nothing to assign.
  EXPECT_EQ(solver.solve(nullptr, 0, 3, nullptr), 0.0);
  std::vector<int> d(2, 7);
  EXPECT_EQ(solver.solve(nullptr, 2, 0, d.data()), 0.0);
  EXPECT_EQ(d, (std::vector<int>{-1, -1}));
}

}  // namespace
}  // namespace wmsim
