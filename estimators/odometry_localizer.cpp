#include "estimators/odometry_localizer.hpp"

namespace wmsim {

Twist2 twist_from_displacement(const Pose2& delta, double d) {
  const double omega = delta.theta / d;
  // twist_displacement of a unit forward velocity gives (a, b) with dp = v (a + i b).
  const Vec2 ab = twist_displacement({{1.0, 0.0}, omega}, d).p;
  const double den = ab.x * ab.x + ab.y * ab.y;
  // v = dp / (a + i b) = dp (a - i b) / (a^2 + b^2)
  const Vec2 v{(delta.p.x * ab.x + delta.p.y * ab.y) / den, (delta.p.y * ab.x - delta.p.x * ab.y) / den};
  return {v, omega};
}

void OdometryLocalizer::update(State& s, const SensorFrame& frame, double dt) {
  s.estimate.pose = compose(s.estimate.pose, frame.odometry);
  if (dt > 0.0) s.estimate.twist = twist_from_displacement(frame.odometry, dt);
  s.estimate.t = frame.t;
}

}  // namespace wmsim
