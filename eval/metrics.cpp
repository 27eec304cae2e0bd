#include "eval/metrics.hpp"

#include <cmath>

namespace wmsim {

double position_distance(Vec2 a, Vec2 b) { return norm(a - b); }

double velocity_distance(Vec2 a, Vec2 b) { return norm(a - b); }

double pose_distance(const Pose2& a, const Pose2& b, double inertia_per_mass_m2) {
  const double chord = 2.0 * std::sin(0.5 * (a.theta - b.theta));
  return std::sqrt(norm_sq(a.p - b.p) + chord * chord * inertia_per_mass_m2);
}

double twist_distance(Vec2 v_a_in_field, double omega_a, Vec2 v_b_in_field, double omega_b,
                      double inertia_per_mass_m2) {
  const double domega = omega_a - omega_b;
  return std::sqrt(norm_sq(v_a_in_field - v_b_in_field) + domega * domega * inertia_per_mass_m2);
}

}  // namespace wmsim
