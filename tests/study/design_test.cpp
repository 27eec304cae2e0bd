#include "study/design.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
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
  const std::vector<DesignRange> ranges = {{"a.real", 2.0, 6.0, false}, {"b.count", 50.0, 400.0, true}};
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
  const auto narrow = latin_hypercube_values({{"c", 1000000.0, 1000000.5, false}}, 10, 1);
  EXPECT_EQ(std::set<std::string>(narrow[0].begin(), narrow[0].end()).size(), 10u);
}

}  // namespace
}  // namespace wmsim
