#include "study/design.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>

#include "base/rng.hpp"

namespace wmsim {

std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t dims, std::uint64_t seed) {
  std::vector<std::vector<double>> points(n, std::vector<double>(dims));
  Rng rng(seed, "design/lhs");
  std::vector<std::size_t> strata(n);
  for (std::size_t j = 0; j < dims; ++j) {
    std::iota(strata.begin(), strata.end(), std::size_t{0});
    for (std::size_t i = n; i > 1; --i) std::swap(strata[i - 1], strata[rng.below(i)]);  // Fisher-Yates
    for (std::size_t i = 0; i < n; ++i) {
      points[i][j] = (static_cast<double>(strata[i]) + rng.uniform()) / static_cast<double>(n);
    }
  }
  return points;
}

std::vector<std::vector<std::string>> latin_hypercube_values(const std::vector<DesignRange>& ranges, std::size_t n,
                                                             std::uint64_t seed) {
  const auto unit = latin_hypercube(n, ranges.size(), seed);
  std::vector<std::vector<std::string>> values(ranges.size(), std::vector<std::string>(n));
  for (std::size_t j = 0; j < ranges.size(); ++j) {
    const DesignRange& r = ranges[j];
    if (!r.levels.empty()) {
      // Stratum k of n takes level floor(k L / n): the levels in order, as evenly as n allows.
      const std::size_t L = r.levels.size();
      for (std::size_t i = 0; i < n; ++i) {
        const auto k = std::min(n - 1, static_cast<std::size_t>(unit[i][j] * static_cast<double>(n)));
        values[j][i] = r.levels[k * L / n];
      }
      continue;
    }
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = r.lo + unit[i][j] * (r.hi - r.lo);
      if (r.integer) x[i] = std::round(x[i]);
    }
    // Six significant digits, more only where two points of different strata would print alike.
    for (int digits = 6;; ++digits) {
      std::set<std::string> seen;
      bool distinct = true;
      for (std::size_t i = 0; i < n; ++i) {
        char buf[40];
        const auto end = std::to_chars(buf, buf + sizeof buf, x[i], std::chars_format::general, digits).ptr;
        values[j][i].assign(buf, end);
        distinct &= seen.insert(values[j][i]).second || r.integer;
      }
      if (distinct || digits >= 17) break;
    }
  }
  return values;
}

}  // namespace wmsim
