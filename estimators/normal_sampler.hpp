#pragma once
// Standard normal draws for the particle filters, which take several per particle per step: the
// ziggurat method (Marsaglia and Tsang 2000, in Doornik's 2005 "ZIGNOR" form, 128 layers) takes one
// 64-bit draw of the Rng in 98.8 % of calls and no logarithm, a fraction of the cost of the polar
// method of Rng::normal. Every bit still comes from the Rng passed in (no hidden randomness), and
// the tables are computed once from fixed constants.

#include <cmath>
#include <cstdint>

#include "base/rng.hpp"

namespace wmsim {

namespace ziggurat {

inline constexpr int kLayers = 128;

struct Tables {
  double x[kLayers + 1];  ///< layer edges; x[0] is the virtual width of the base layer
  double ratio[kLayers];  ///< x[i + 1] / x[i]: the share of layer i inside the layer above
  Tables();
};

inline const Tables& tables() {
  static const Tables t;
  return t;
}
// The rare cases: the tail and the wedges.
double slow_path(Rng& rng, int layer, double u);

}  // namespace ziggurat

inline double standard_normal(Rng& rng) {
  const ziggurat::Tables& t = ziggurat::tables();
  const std::uint64_t r = rng.next_u64();
  const int i = static_cast<int>(r & (ziggurat::kLayers - 1));
  const double u = 2.0 * (static_cast<double>(r >> 11) * 0x1.0p-53) - 1.0;  // in [-1, 1)
  if (std::abs(u) < t.ratio[i]) return u * t.x[i];                          // inside the rectangle of layer i
  return ziggurat::slow_path(rng, i, u);
}

inline double gaussian(Rng& rng, double mean, double sigma) { return mean + sigma * standard_normal(rng); }

}  // namespace wmsim
