#pragma once
// Naive localization (docs/thesis.md §4.1, variant O): accumulate odometry, no correction. Also the
// conversion of a pose displacement back to the twist that produces it, used wherever a twist is
// derived from successive poses.

#include "base/geometry.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

// The constant twist that moves a body by `delta` (in its frame at the start) in d > 0 seconds:
// the exact inverse of twist_displacement (docs/thesis.md §4, thesis eq. II.1).
Twist2 twist_from_displacement(const Pose2& delta, double d);

class OdometryLocalizer {
 public:
  struct State {
    SelfEstimate estimate;
  };

  static void initialize(State& s, const Pose2& pose, TimeNs t) { s.estimate = {pose, {}, t}; }
  // Composes the odometry displacement onto the pose; the twist is the raw odometry over dt.
  static void update(State& s, const SensorFrame& frame, double dt);
};

}  // namespace wmsim
