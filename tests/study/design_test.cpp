#include "study/design.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <string>
#include <set>

namespace wmsim {
namespace {

TEST(Design, ALatinHypercubeHasOnePointInEveryStratumOfEveryDimension) {
  for (std::size_t n : {2u, 7u, 30u, 200u}) {
    const auto p = latin_hypercube(n, 4, 1);
    ASSERT_EQ(p.size(), n);
    for (std::size_t j = 0; j < 4; ++j) {
      std::set<std::size_t> strata;
      for (const auto& point : p) {
        ASSERT_GE(point[j], 0.0);
        ASSERT_LT(point[j], 1.0);
        strata.insert(static_cast<std::size_t>(point[j] * static_cast<double>(n)));
      }
      EXPECT_EQ(strata.size(), n) << "n " << n << ", dimension " << j;
    }
  }
}

TEST(Design, ADesignIsAPureFunctionOfItsSeed) {
  EXPECT_EQ(latin_hypercube(30, 3, 5), latin_hypercube(30, 3, 5));
  EXPECT_NE(latin_hypercube(30, 3, 5), latin_hypercube(30, 3, 6));
  // The dimensions are matched by independent permutations: not all points on the diagonal.
  const auto p = latin_hypercube(30, 2, 5);
  int same = 0;
  for (const auto& x : p) same += static_cast<int>(x[0] * 30) == static_cast<int>(x[1] * 30);
  EXPECT_LT(same, 10);
}

TEST(Design, ValuesSpanTheirRangesAsShortTextWholeNumbersWhereAsked) {
  const std::vector<DesignRange> ranges = {{"a.real", 2.0, 6.0, false, {}}, {"b.count", 50.0, 400.0, true, {}}};
  const auto v = latin_hypercube_values(ranges, 20, 3);
  ASSERT_EQ(v.size(), 2u);
  std::set<std::string> reals;
  for (std::size_t i = 0; i < 20; ++i) {
    const double a = std::strtod(v[0][i].c_str(), nullptr), b = std::strtod(v[1][i].c_str(), nullptr);
    EXPECT_GE(a, 2.0);
    EXPECT_LE(a, 6.0);
    EXPECT_LE(v[0][i].size(), 7u) << v[0][i];  // six significant digits suffice here
    reals.insert(v[0][i]);
    EXPECT_EQ(b, static_cast<double>(static_cast<long>(b))) << v[1][i];
    EXPECT_GE(b, 50.0);
    EXPECT_LE(b, 400.0);
  }
  EXPECT_EQ(reals.size(), 20u);
  // A range so narrow that six digits would merge points gets the digits it needs.
  const auto narrow = latin_hypercube_values({{"c", 1000000.0, 1000000.5, false, {}}}, 10, 1);
  EXPECT_EQ(std::set<std::string>(narrow[0].begin(), narrow[0].end()).size(), 10u);
}

TEST(Design, LevelsShareTheStrataOutEvenlyAndAreMatchedWithTheOtherKeys) {
  const std::vector<DesignRange> ranges = {{"links", 0, 1, false, {"shared", "per_link"}},
                                           {"mode", 0, 1, false, {"a", "b", "c"}},
                                           {"x", 0.0, 1.0, false, {}}};
  for (std::size_t n : {2u, 7u, 8u, 30u}) {
    const auto v = latin_hypercube_values(ranges, n, 4);
    for (std::size_t j = 0; j < 2; ++j) {
      const std::size_t L = ranges[j].levels.size();
      std::map<std::string, std::size_t> count;
      for (const auto& level : v[j]) ++count[level];
      std::size_t total = 0;
      for (const auto& level : ranges[j].levels) {
        // n / L points each, rounded down or up; every level present once n >= L.
        EXPECT_GE(count[level], n / L) << "n " << n << ", level " << level;
        EXPECT_LE(count[level], (n + L - 1) / L) << "n " << n << ", level " << level;
        total += count[level];
      }
      EXPECT_EQ(total, n) << "a value that is not a level";
    }
  }
  // The same levels with the lower half of x and with the upper half: matched by the permutation,
  // not in order.
  const auto v = latin_hypercube_values(ranges, 30, 4);
  std::size_t shared_low = 0;
  for (std::size_t i = 0; i < 30; ++i) shared_low += v[0][i] == "shared" && std::stod(v[2][i]) < 0.5;
  EXPECT_GT(shared_low, 2u);
  EXPECT_LT(shared_low, 13u);
}

}  // namespace
}  // namespace wmsim
