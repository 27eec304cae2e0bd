#pragma once
// Space-filling designs for sweeps over continuous keys (`wmsim sweep --design lhs:N --range
// KEY=LO:HI`): N points whose every key covers its range evenly, where a product grid would need
// N^K runs to do as much for K keys.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace wmsim {

// A Latin hypercube of n points in the unit cube of `dims` dimensions (McKay, Beckman and Conover
// 1979): along every dimension each of the n strata [k/n, (k+1)/n) holds exactly one point, placed
// uniformly within it; the strata are matched across dimensions by independent random
// permutations. A pure function of (n, dims, seed). points[i][j] is point i's coordinate j.
std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t dims, std::uint64_t seed);

// One key's range of a design: lo to hi; with `integer`, the values are rounded to whole numbers.
// With `levels` (a key that takes words, or a few chosen values: `--range KEY=A,B,C`), lo and hi
// are unused and the n strata are shared out among the levels in order, each level taking
// n / levels.size() of them, rounded down or up.
struct DesignRange {
  std::string key;
  double lo = 0, hi = 1;
  bool integer = false;
  std::vector<std::string> levels;
};

// The design's values of each range, as the text an axis holds: six significant digits, more
// where two points would print alike (whole numbers for an integer range, which may repeat):
// values[j][i] is range j's value at point i.
std::vector<std::vector<std::string>> latin_hypercube_values(const std::vector<DesignRange>& ranges, std::size_t n,
                                                             std::uint64_t seed);

}  // namespace wmsim
