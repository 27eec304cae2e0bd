#include "eval/gospa.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include "base/rng.hpp"
#include "base/assignment.hpp"

#include "tests/allocation_counter.hpp"

namespace wmsim {
namespace {

using Points = std::vector<Vec2>;

// c = 1, p = 2, alpha = 2 unless a test says otherwise.
constexpr double kC = 1.0, kP = 2.0;
constexpr double kTol = 1e-12;

// Up to max_size points uniform in [0, extent]^2: with c = 1 and extent 2, some pairs are closer
// than c and some are not.
Points random_set(Rng& rng, int max_size, double extent = 2.0) {
  Points s(rng.below(static_cast<std::uint64_t>(max_size) + 1));
  for (Vec2& v : s) v = {rng.uniform(0.0, extent), rng.uniform(0.0, extent)};
  return s;
}

// The alpha = 2 definition taken literally: every partial assignment gamma of pairs closer than
// c, minimizing sum d^p + c^p / 2 (|X| + |Y| - 2 |gamma|). Returns GOSPA^p and |gamma|.
void brute_gospa(const Points& x, const Points& y, double c, double p, std::size_t i, std::vector<char>& used,
                 double sum, int pairs, std::pair<double, int>& best) {
  if (i == x.size()) {
    const double total = sum + std::pow(c, p) / 2.0 * (static_cast<double>(x.size() + y.size()) - 2.0 * pairs);
    if (total < best.first) best = {total, pairs};
    return;
  }
  brute_gospa(x, y, c, p, i + 1, used, sum, pairs, best);  // x_i unassigned
  for (std::size_t j = 0; j < y.size(); ++j) {
    const double d = norm(x[i] - y[j]);
    if (used[j] || d >= c) continue;
    used[j] = 1;
    brute_gospa(x, y, c, p, i + 1, used, sum + std::pow(d, p), pairs + 1, best);
    used[j] = 0;
  }
}

// The minimum over injections of sum min(d, c)^p, by assign_brute_force.
double brute_cutoff_sum(const Points& x, const Points& y, double c, double p) {
  std::vector<double> cost;
  for (const Vec2 a : x) {
    for (const Vec2 b : y) cost.push_back(std::pow(std::min(norm(a - b), c), p));
  }
  std::vector<int> row_to_col(x.size());
  return assign_brute_force(cost.data(), static_cast<int>(x.size()), static_cast<int>(y.size()), row_to_col.data());
}

void expect_parts_add_up(const GospaParts& g, double p) {
  EXPECT_NEAR(std::pow(g.gospa, p), std::pow(g.localization, p) + std::pow(g.missed, p) + std::pow(g.false_tracks, p),
              1e-12);
}

TEST(Gospa, BothEmptyIsZero) {
  GospaScorer s(kC, kP);
  const GospaParts g = s.gospa({}, {});
  EXPECT_EQ(g.gospa, 0.0);
  EXPECT_EQ(g.localization, 0.0);
  EXPECT_EQ(g.missed, 0.0);
  EXPECT_EQ(g.false_tracks, 0.0);
  EXPECT_EQ(g.assigned, 0);
  EXPECT_EQ(g.missed_targets, 0);
  EXPECT_EQ(g.false_estimates, 0);
  EXPECT_EQ(g.cardinality_error, 0.0);
  EXPECT_TRUE(std::isnan(g.assigned_error));  // nothing assigned
}

TEST(Gospa, NoEstimatesMissesEveryTarget) {
  GospaScorer s(kC, kP);
  for (int k = 1; k <= 4; ++k) {
    const Points truth(k, Vec2{0.5 * k, -1.0});
    const GospaParts g = s.gospa({}, truth);
    // k c^2 / 2, all missed.
    EXPECT_NEAR(g.gospa, std::sqrt(k / 2.0), kTol);
    EXPECT_NEAR(g.missed, std::sqrt(k / 2.0), kTol);
    EXPECT_EQ(g.localization, 0.0);
    EXPECT_EQ(g.false_tracks, 0.0);
    EXPECT_EQ(g.missed_targets, k);
    EXPECT_EQ(g.false_estimates, 0);
    EXPECT_EQ(g.cardinality_error, k);
  }
}

TEST(Gospa, OneFalseTrack) {
  // (0, 0) matches (0, 0.3); (5, 5) is false: 0.3^2 + 1/2.
  const Points est = {{0.0, 0.0}, {5.0, 5.0}}, truth = {{0.0, 0.3}};
  const GospaParts g = gospa(est, truth, kC, kP);
  EXPECT_NEAR(g.gospa, std::sqrt(0.09 + 0.5), kTol);
  EXPECT_NEAR(g.localization, 0.3, kTol);
  EXPECT_NEAR(g.false_tracks, std::sqrt(0.5), kTol);
  EXPECT_EQ(g.missed, 0.0);
  EXPECT_EQ(g.assigned, 1);
  EXPECT_EQ(g.missed_targets, 0);
  EXPECT_EQ(g.false_estimates, 1);
  EXPECT_EQ(g.cardinality_error, 1.0);
  expect_parts_add_up(g, kP);
}

TEST(Gospa, OneMissPlusMatchedOnes) {
  // Two matches at 0.1 and 0.2, (10, 10) missed: 0.01 + 0.04 + 1/2.
  const Points est = {{0.0, 0.0}, {2.0, 0.0}}, truth = {{0.1, 0.0}, {2.0, 0.2}, {10.0, 10.0}};
  const GospaParts g = gospa(est, truth, kC, kP);
  EXPECT_NEAR(g.gospa, std::sqrt(0.05 + 0.5), kTol);
  EXPECT_NEAR(g.localization, std::sqrt(0.05), kTol);
  // Per assigned target: sqrt((0.01 + 0.04) / 2).
  EXPECT_NEAR(g.assigned_error, std::sqrt(0.025), kTol);
  EXPECT_NEAR(g.missed, std::sqrt(0.5), kTol);
  EXPECT_EQ(g.false_tracks, 0.0);
  EXPECT_EQ(g.assigned, 2);
  EXPECT_EQ(g.missed_targets, 1);
  EXPECT_EQ(g.false_estimates, 0);
  expect_parts_add_up(g, kP);
}

// The localization part grows with the number tracked; the error per assigned target does not:
// n opponents each tracked 0.2 m off give L = 0.2 sqrt(n) and an error per target of 0.2.
TEST(Gospa, TheErrorPerAssignedTargetDoesNotGrowWithTheNumberTracked) {
  for (int n = 1; n <= 6; ++n) {
    Points est, truth;
    for (int k = 0; k < n; ++k) {
      truth.push_back({2.0 * k, 0.0});
      est.push_back({2.0 * k, 0.2});
    }
    const GospaParts g = gospa(est, truth, kC, kP);
    EXPECT_NEAR(g.localization, 0.2 * std::sqrt(static_cast<double>(n)), kTol) << n;
    EXPECT_NEAR(g.assigned_error, 0.2, kTol) << n;
  }
}

TEST(Gospa, SwappedOrderIsTheOptimalAssignment) {
  // Listed in the other order than the truth: still the pairing 0.1 and 0, not the crossed one.
  const Points truth = {{0.0, 0.0}, {1.0, 0.0}};
  const Points in_order = {{0.0, 0.0}, {1.0, 0.1}}, swapped = {{1.0, 0.1}, {0.0, 0.0}};
  const GospaParts a = gospa(in_order, truth, kC, kP), b = gospa(swapped, truth, kC, kP);
  EXPECT_NEAR(a.gospa, 0.1, kTol);
  EXPECT_NEAR(b.gospa, 0.1, kTol);
  EXPECT_EQ(b.assigned, 2);
  EXPECT_NEAR(ospa(swapped, truth, kC, kP), std::sqrt(0.01 / 2.0), kTol);
}

TEST(Gospa, APairFartherThanTheCutoffIsOneMissedAndOneFalse) {
  // At 3 (and at exactly c): c^2 / 2 + c^2 / 2 = 1, not the distance.
  for (const double d : {3.0, 1.0}) {
    const GospaParts g = gospa(Points{{0.0, 0.0}}, Points{{d, 0.0}}, kC, kP);
    EXPECT_NEAR(g.gospa, 1.0, kTol);
    EXPECT_EQ(g.localization, 0.0);
    EXPECT_TRUE(std::isnan(g.assigned_error));
    EXPECT_NEAR(g.missed, std::sqrt(0.5), kTol);
    EXPECT_NEAR(g.false_tracks, std::sqrt(0.5), kTol);
    EXPECT_EQ(g.assigned, 0);
    EXPECT_EQ(g.missed_targets, 1);
    EXPECT_EQ(g.false_estimates, 1);
    EXPECT_EQ(g.cardinality_error, 0.0);
  }
}

TEST(Gospa, PartsAddUpAndCountsAgree) {
  Rng rng(3, "gospa/parts");
  for (const double p : {1.0, 2.0, 3.0}) {
    GospaScorer s(kC, p);
    for (int trial = 0; trial < 200; ++trial) {
      const Points x = random_set(rng, 6), y = random_set(rng, 6);
      const GospaParts g = s.gospa(x, y);
      expect_parts_add_up(g, p);
      EXPECT_EQ(g.missed_targets, static_cast<int>(y.size()) - g.assigned);
      EXPECT_EQ(g.false_estimates, static_cast<int>(x.size()) - g.assigned);
      EXPECT_EQ(g.cardinality_error, std::abs(static_cast<double>(x.size()) - static_cast<double>(y.size())));
    }
  }
}

TEST(Gospa, InvariantUnderMotionAndPermutation) {
  Rng rng(5, "gospa/invariance");
  GospaScorer s(kC, kP);
  const Pose2 motion{{7.0, -3.0}, 0.8};
  for (int trial = 0; trial < 100; ++trial) {
    const Points x = random_set(rng, 6), y = random_set(rng, 6);
    Points mx, my;
    for (const Vec2 v : x) mx.push_back(to_parent(motion, v));
    for (const Vec2 v : y) my.push_back(to_parent(motion, v));
    std::reverse(mx.begin(), mx.end());
    if (my.size() > 1) std::swap(my.front(), my.back());
    const GospaParts a = s.gospa(x, y), b = s.gospa(mx, my);
    EXPECT_NEAR(a.gospa, b.gospa, 1e-9);
    EXPECT_EQ(a.assigned, b.assigned);
    EXPECT_NEAR(s.ospa(x, y), s.ospa(mx, my), 1e-9);
  }
}

TEST(Gospa, SymmetricWithMissedAndFalseSwapped) {
  Rng rng(7, "gospa/symmetry");
  GospaScorer s(kC, kP);
  for (int trial = 0; trial < 200; ++trial) {
    const Points x = random_set(rng, 6), y = random_set(rng, 6);
    const GospaParts xy = s.gospa(x, y), yx = s.gospa(y, x);
    EXPECT_NEAR(xy.gospa, yx.gospa, kTol);
    EXPECT_NEAR(xy.localization, yx.localization, kTol);
    EXPECT_NEAR(xy.missed, yx.false_tracks, kTol);
    EXPECT_NEAR(xy.false_tracks, yx.missed, kTol);
    EXPECT_EQ(xy.assigned, yx.assigned);
    EXPECT_EQ(xy.missed_targets, yx.false_estimates);
    EXPECT_EQ(xy.false_estimates, yx.missed_targets);
    EXPECT_NEAR(s.ospa(x, y), s.ospa(y, x), kTol);
  }
}

TEST(Gospa, TriangleInequality) {
  Rng rng(11, "gospa/triangle");
  for (const double p : {1.0, 2.0}) {
    GospaScorer s(kC, p);
    for (int trial = 0; trial < 300; ++trial) {
      const Points x = random_set(rng, 5), y = random_set(rng, 5), z = random_set(rng, 5);
      EXPECT_LE(s.gospa(x, z).gospa, s.gospa(x, y).gospa + s.gospa(y, z).gospa + kTol);
      EXPECT_LE(s.ospa(x, z), s.ospa(x, y) + s.ospa(y, z) + kTol);
      EXPECT_EQ(s.gospa(x, x).gospa, 0.0);
      EXPECT_EQ(s.ospa(x, x), 0.0);
    }
  }
}

TEST(Gospa, AgreesWithBruteForce) {
  Rng rng(13, "gospa/brute");
  for (const double p : {1.0, 2.0, 3.0}) {
    GospaScorer s(kC, p), s_alpha1(kC, p, 1.0);
    const double cp = std::pow(kC, p);
    for (int trial = 0; trial < 300; ++trial) {
      const Points x = random_set(rng, 5), y = random_set(rng, 5);
      const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
      // alpha = 2, over partial assignments.
      std::vector<char> used(y.size(), 0);
      std::pair<double, int> best{std::numeric_limits<double>::infinity(), 0};
      brute_gospa(x, y, kC, p, 0, used, 0.0, 0, best);
      const GospaParts g = s.gospa(x, y);
      EXPECT_NEAR(g.gospa, std::pow(best.first, 1.0 / p), 1e-12);
      EXPECT_EQ(g.assigned, best.second);
      // alpha = 1 and OSPA, over injections of the smaller set.
      const double sum = brute_cutoff_sum(x, y, kC, p);
      const GospaParts g1 = s_alpha1.gospa(x, y);
      EXPECT_NEAR(g1.gospa, std::pow(sum + cp * std::abs(nx - ny), 1.0 / p), 1e-12);
      EXPECT_TRUE(std::isnan(g1.missed) && std::isnan(g1.false_tracks));
      const double n = std::max(nx, ny);
      const double expected_ospa = n == 0 ? 0.0 : std::pow((sum + cp * std::abs(nx - ny)) / n, 1.0 / p);
      EXPECT_NEAR(s.ospa(x, y), expected_ospa, 1e-12);
    }
  }
}

// Bit for bit what the two calls give, NaN included (assigned_error when nothing is assigned;
// missed and false_tracks unless alpha = 2).
void expect_same_bits(double a, double b) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b));
  } else {
    EXPECT_EQ(a, b);
  }
}

TEST(Gospa, ScoreIsGospaAndOspaFromOneAssignment) {
  Rng rng(17, "gospa/score");
  for (const double alpha : {2.0, 1.0}) {
    for (const double p : {1.0, 2.0, 3.0}) {
      GospaScorer one(kC, p, alpha), apart(kC, p, alpha);
      for (int trial = 0; trial < 300; ++trial) {
        // Empty sets on either side or both come up often with sizes 0-5.
        const Points x = random_set(rng, 5), y = random_set(rng, 5);
        const GospaScorer::Scores s = one.score(x, y);
        const GospaParts g = apart.gospa(x, y);
        expect_same_bits(s.gospa.gospa, g.gospa);
        expect_same_bits(s.gospa.localization, g.localization);
        expect_same_bits(s.gospa.assigned_error, g.assigned_error);
        expect_same_bits(s.gospa.missed, g.missed);
        expect_same_bits(s.gospa.false_tracks, g.false_tracks);
        EXPECT_EQ(s.gospa.assigned, g.assigned);
        EXPECT_EQ(s.gospa.missed_targets, g.missed_targets);
        EXPECT_EQ(s.gospa.false_estimates, g.false_estimates);
        EXPECT_EQ(s.gospa.cardinality_error, g.cardinality_error);
        EXPECT_EQ(s.ospa, apart.ospa(x, y));
      }
      const GospaScorer::Scores none = one.score({}, {});
      EXPECT_EQ(none.gospa.gospa, 0.0);
      EXPECT_EQ(none.ospa, 0.0);
      EXPECT_EQ(one.score(Points{{0.5, 0.5}}, {}).ospa, kC);
    }
  }
}

TEST(Ospa, HandComputedCases) {
  EXPECT_EQ(ospa({}, {}, kC, kP), 0.0);
  EXPECT_NEAR(ospa(Points{{1.0, 2.0}}, {}, kC, kP), kC, kTol);
  EXPECT_NEAR(ospa({}, Points{{1.0, 2.0}, {3.0, 4.0}}, 2.5, kP), 2.5, kTol);
  EXPECT_NEAR(ospa(Points{{0.0, 0.0}}, Points{{0.3, 0.4}}, kC, kP), 0.5, kTol);
  // One matched at 0 and one extra estimate: (0 + c^2) / 2.
  EXPECT_NEAR(ospa(Points{{0.0, 0.0}, {4.0, 4.0}}, Points{{0.0, 0.0}}, kC, kP), std::sqrt(0.5), kTol);
  // A pair beyond the cut-off counts c: (0.5^2 + 1) / 2.
  EXPECT_NEAR(ospa(Points{{0.0, 0.0}, {9.0, 0.0}}, Points{{0.5, 0.0}, {0.0, 9.0}}, kC, kP), std::sqrt(1.25 / 2.0),
              kTol);
}

TEST(Gospa, InvalidParametersThrow) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const double c : {0.0, -1.0, inf, nan}) EXPECT_THROW((GospaScorer{c, kP}), std::invalid_argument);
  for (const double p : {0.5, 0.0, inf, nan}) EXPECT_THROW((GospaScorer{kC, p}), std::invalid_argument);
  for (const double alpha : {0.0, -1.0, 2.5, nan}) EXPECT_THROW((GospaScorer{kC, kP, alpha}), std::invalid_argument);
  EXPECT_THROW(ospa({}, {}, 0.0, kP), std::invalid_argument);
  GospaScorer s(kC, kP);
  const Points good = {{0.0, 0.0}}, bad = {{0.0, nan}}, worse = {{inf, 0.0}};
  EXPECT_THROW(s.gospa(bad, good), std::invalid_argument);
  EXPECT_THROW(s.gospa(good, worse), std::invalid_argument);
  EXPECT_THROW(s.ospa(good, bad), std::invalid_argument);
  EXPECT_THROW(s.gospa({}, bad), std::invalid_argument);
}

TEST(Gospa, ScoringAllocatesNothingOnceSized) {
  Rng rng(17, "gospa/alloc");
  std::vector<std::pair<Points, Points>> cases;
  for (int i = 0; i < 50; ++i) cases.emplace_back(random_set(rng, 8), random_set(rng, 8));
  GospaScorer s(kC, kP);
  // The largest sizes, and the largest with more estimates than true points (solved transposed).
  const Points eight(8, Vec2{1.0, 1.0}), seven(7, Vec2{1.5, 1.0});
  s.gospa(eight, eight);
  s.gospa(eight, seven);
  double total = 0.0;
  const long before = g_allocations.load();
  for (const auto& [x, y] : cases) total += s.gospa(x, y).gospa + s.ospa(x, y);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(total, 0.0);
}

}  // namespace
}  // namespace wmsim
