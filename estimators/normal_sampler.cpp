#include "estimators/normal_sampler.hpp"

namespace wmsim::ziggurat {

namespace {

constexpr double kR = 3.442619855899;       ///< start of the tail
constexpr double kV = 9.91256303526217e-3;  ///< area of each layer

// The tail beyond kR (Marsaglia 1964).
double tail(Rng& rng, bool negative) {
  double x, y;
  do {
    x = std::log(1.0 - rng.uniform()) / kR;  // 1 - U lies in (0, 1]
    y = std::log(1.0 - rng.uniform());
  } while (-2.0 * y < x * x);
  return negative ? x - kR : kR - x;
}

}  // namespace

Tables::Tables() {
  const double f = std::exp(-0.5 * kR * kR);
  x[0] = kV / f;
  x[1] = kR;
  x[kLayers] = 0.0;
  for (int i = 2; i < kLayers; ++i)
    x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + std::exp(-0.5 * x[i - 1] * x[i - 1])));
  for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
}

double slow_path(Rng& rng, int layer, double u) {
  const Tables& t = tables();
  for (;;) {
    if (layer == 0) return tail(rng, u < 0.0);
    // In the wedge of the layer: accept under the density.
    const double x = u * t.x[layer];
    const double f0 = std::exp(-0.5 * (t.x[layer] * t.x[layer] - x * x));
    const double f1 = std::exp(-0.5 * (t.x[layer + 1] * t.x[layer + 1] - x * x));
    if (f1 + rng.uniform() * (f0 - f1) < 1.0) return x;
    // Rejected: a fresh draw, which again is usually inside a rectangle.
    const std::uint64_t r = rng.next_u64();
    layer = static_cast<int>(r & (kLayers - 1));
    u = 2.0 * (static_cast<double>(r >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < t.ratio[layer]) return u * t.x[layer];
  }
}

}  // namespace wmsim::ziggurat
