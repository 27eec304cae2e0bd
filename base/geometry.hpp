#pragma once
// 2-D geometry in REP-103 conventions: metres, radians, counter-clockwise positive.
// Names carry frames: a Pose2 "pose_in_field" is the robot's frame expressed in the field frame.

#include <algorithm>
#include <cmath>

namespace wmsim {

inline constexpr double kPi = 3.14159265358979323846;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
  friend constexpr Vec2 operator/(Vec2 a, double s) { return {a.x / s, a.y / s}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
};

constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
constexpr double norm_sq(Vec2 a) { return dot(a, a); }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

// Rotates v counter-clockwise by angle a.
inline Vec2 rotate(Vec2 v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

// Wraps an angle into [-pi, pi).
inline double wrap_angle(double a) {
  if (a >= -kPi && a < kPi) return a;
  double r = std::fmod(a + kPi, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  r -= kPi;
  // fmod can round up to exactly +pi; keep the half-open interval.
  return r >= kPi ? -kPi : r;
}

struct Pose2 {
  Vec2 p;            ///< position, m
  double theta = 0;  ///< heading, rad

  friend constexpr bool operator==(const Pose2&, const Pose2&) = default;
};

// Velocity of a rigid body: linear velocity v expressed in the body's own frame, and yaw rate.
struct Twist2 {
  Vec2 v;            ///< linear velocity in the body frame, m/s
  double omega = 0;  ///< yaw rate, rad/s

  friend constexpr bool operator==(const Twist2&, const Twist2&) = default;
};

// a * b: b expressed in a's frame, mapped into a's parent frame.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  return {a.p + rotate(b.p, a.theta), wrap_angle(a.theta + b.theta)};
}

// a^-1 * b: pose b expressed in the frame of pose a.
inline Pose2 between(const Pose2& a, const Pose2& b) {
  return {rotate(b.p - a.p, -a.theta), wrap_angle(b.theta - a.theta)};
}

// A point given in the frame of `frame` mapped into the parent frame, and back.
inline Vec2 to_parent(const Pose2& frame, Vec2 point_in_frame) { return frame.p + rotate(point_in_frame, frame.theta); }
inline Vec2 to_frame(const Pose2& frame, Vec2 point_in_parent) {
  return rotate(point_in_parent - frame.p, -frame.theta);
}

// Displacement of a constant twist held for d seconds, in the body frame at the start
// (docs/thesis.md §4, thesis eq. II.1): dp = v (i - i e^{i w d}) / w, dtheta = w d, in complex notation.
// Written as v * (sin(phi)/w + i (1 - cos(phi))/w) with phi = w d; the w -> 0 limit (v d) is
// taken by series where the closed form would lose precision.
inline Pose2 twist_displacement(const Twist2& twist, double d) {
  const double phi = twist.omega * d;
  double a, b;  // (sin phi)/w and (1 - cos phi)/w
  if (std::abs(phi) < 1e-4) {
    const double phi2 = phi * phi;
    a = d * (1.0 - phi2 / 6.0);
    b = d * phi * (0.5 - phi2 / 24.0);
  } else {
    a = std::sin(phi) / twist.omega;
    b = (1.0 - std::cos(phi)) / twist.omega;
  }
  // (vx + i vy) * (a + i b)
  const Vec2 dp{twist.v.x * a - twist.v.y * b, twist.v.x * b + twist.v.y * a};
  return {dp, phi};
}

// The pose reached from `pose` after holding `twist` for d seconds.
inline Pose2 integrate_twist(const Pose2& pose, const Twist2& twist, double d) {
  const Pose2 delta = twist_displacement(twist, d);
  return {pose.p + rotate(delta.p, pose.theta), wrap_angle(pose.theta + delta.theta)};
}

// Field-frame velocity of a body-frame twist at heading theta, and back.
inline Vec2 velocity_in_field(const Twist2& twist, double theta) { return rotate(twist.v, theta); }
inline Twist2 twist_from_field(Vec2 v_in_field, double omega, double theta) {
  return {rotate(v_in_field, -theta), omega};
}

// True when the segment from a to b passes within `radius` of `centre`, strictly between them
// (an object at b hidden from an eye at a by a disc at centre).
inline bool segment_blocked(Vec2 a, Vec2 b, Vec2 centre, double radius) {
  const Vec2 ab = b - a;
  const double len_sq = norm_sq(ab);
  if (len_sq <= 0.0) return false;
  const double s = dot(centre - a, ab) / len_sq;
  if (s <= 0.0 || s >= 1.0) return false;
  return norm_sq(a + s * ab - centre) < radius * radius;
}

// The 2-sigma ellipse of a 2x2 covariance [xx xy; xy yy]: semi-axes twice the square roots of its
// eigenvalues (a along the major axis, at angle phi from x). `valid` is false when it is not a
// covariance one can draw: a non-finite or non-positive major eigenvalue, or a minor one below
// zero by more than rounding (a singular covariance gives b = 0, the segment it is). One
// computation for the replay and the MCAP export, so they draw the same ellipse.
struct TwoSigmaEllipse {
  double a = 0.0;    ///< m: semi-major axis
  double b = 0.0;    ///< m: semi-minor axis
  double phi = 0.0;  ///< rad: the major axis' angle
  bool valid = false;
};
inline TwoSigmaEllipse two_sigma_ellipse(double xx, double xy, double yy) {
  const double m = 0.5 * (xx + yy), d = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
  const double l1 = m + d, l2 = m - d;
  TwoSigmaEllipse e;
  e.valid = l1 > 0.0 && l2 >= -1e-9 * l1 && std::isfinite(l1);
  e.a = 2.0 * std::sqrt(std::max(l1, 0.0));
  e.b = 2.0 * std::sqrt(std::max(l2, 0.0));
  e.phi = 0.5 * std::atan2(2.0 * xy, xx - yy);
  return e;
}

}  // namespace wmsim
