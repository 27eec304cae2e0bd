#pragma once
// Error metrics of docs/thesis.md §6. Positions and velocities: Euclidean distance. Poses and twists: the
// RMS distance (or RMS velocity difference) between corresponding points of the robot's body,
// after Bregier et al. 2018 reduced to 2-D, which needs the body's I/M (m^2).

#include "base/geometry.hpp"
#include "model/params.hpp"

namespace wmsim {

// I/M of the robot body, m^2: inertia_ratio * r^2 (docs/thesis.md §6 reads 0.4 as 0.4 r^2).
inline double inertia_per_mass(const EvaluationParams& params, double robot_radius_m) {
  return params.inertia_ratio * robot_radius_m * robot_radius_m;
}

// |a - b|, m.
double position_distance(Vec2 a, Vec2 b);
// |a - b|, m/s.
double velocity_distance(Vec2 a, Vec2 b);

// sqrt(|dp|^2 + |e^{i dtheta} - 1|^2 I/M), m. |e^{i dtheta} - 1| = 2 |sin(dtheta / 2)|, which
// needs no angle wrapping and keeps precision for small dtheta.
double pose_distance(const Pose2& a, const Pose2& b, double inertia_per_mass_m2);

// sqrt(|dv|^2 + domega^2 I/M), m/s, with both linear velocities in the field frame: the RMS
// difference of the field-frame velocities of the body's points.
double twist_distance(Vec2 v_a_in_field, double omega_a, Vec2 v_b_in_field, double omega_b, double inertia_per_mass_m2);

}  // namespace wmsim
