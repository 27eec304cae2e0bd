#pragma once
// The built-in components of the registry (estimators/registry.cpp), one entry per component,
// each defined in the file of its kind.

#include <vector>

#include "estimators/components.hpp"

namespace wmsim::builtin {

// estimators/localizers.cpp
extern const ComponentEntry<Localizer> kNaiveLocalizer, kPosePfLocalizer, kPoseTwistPfLocalizer;
// estimators/ball_trackers.cpp
extern const ComponentEntry<BallTracker> kRawBall, kKfBall, kPfBall, kOosmPfBall, kOosmPfOptionalBall, kOosmKfBall,
    kOosmKfCombinedBall;
// estimators/teammate_trackers.cpp
extern const ComponentEntry<TeammateTracker> kRawTeammates, kVisionPfTeammates;

// Appends a cloud's positions with equal weights (filters resample every update).
inline void append_cloud(int filter, const std::vector<double>& x, const std::vector<double>& y,
                         std::vector<ParticleSample>& out) {
  const std::size_t n = std::min(x.size(), y.size());
  const double w = n ? 1.0 / static_cast<double>(n) : 0.0;
  for (std::size_t i = 0; i < n; ++i) out.push_back({filter, x[i], y[i], w});
}

// Bytes of a cloud of `particles` with k arrays of doubles, its resampling spares, three weight
// arrays and a 32-bit index per particle (estimators/particles.hpp).
inline double cloud_bytes(double particles, double k) { return particles * (8.0 * (2.0 * k + 3.0) + 4.0); }

}  // namespace wmsim::builtin
