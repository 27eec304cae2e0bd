#pragma once
// wmsim's public value types: what a world model, a component or a plugin is given and answers.
// They depend on nothing but the C++ standard library; wmsim's own code uses the same types.
//
// Frames and units: the field frame is the scenario's (origin at the centre spot, x along the
// length, angles counter-clockwise from x, REP-103); a robot frame has its origin at the robot's
// centre, x forward. Lengths in m, angles in rad, velocities in m/s and rad/s, times as integer
// nanoseconds of simulated time since the start of a run (no wall clock is ever read inside a
// run). Names say their frame: *_in_field, *_in_robot, *_in_observer; a Pose2 "pose_in_field" is
// the robot's frame expressed in the field frame.

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace wmsim {

// ---- Time ---------------------------------------------------------------------------------------

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;

constexpr double to_seconds(TimeNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

// Rounds to the nearest nanosecond; callers validate that s is finite and in range.
inline TimeNs seconds_to_ns(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

// ---- Geometry -----------------------------------------------------------------------------------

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

// ---- What flows between robots ------------------------------------------------------------------

using RobotId = int;  ///< index into the scenario's team, 0-based

// One robot's readings of one period, all taken at time t.
struct SensorFrame {
  TimeNs t = 0;
  RobotId robot = 0;
  // Odometry: the pose displacement since the previous period, in the robot frame at the
  // previous period (dx, dy, dtheta).
  Pose2 odometry;
  double compass = 0.0;  ///< absolute heading, rad
  // Vision, in the robot frame, unlabeled and in random order.
  std::vector<Vec2> landmarks;
  // Robots, as vision reads their team colour: the own team's and the other team's (vision reads a
  // colour wrong with sensors.vision.team_misread_probability).
  std::vector<Vec2> teammates;
  std::vector<Vec2> opponents;
  bool ball_seen = false;
  Vec2 ball;  ///< relative ball position, valid when ball_seen
};

// A world model's own ball estimate with its covariance, state order (x, vx, y, vy) in the field,
// at its data time t: what trackers that fuse estimates instead of sightings take from a teammate
// (covariance intersection, estimators/ball_fusion.cpp).
struct BallBelief {
  bool valid = false;
  TimeNs t = 0;
  std::array<double, 4> x{};   ///< m, m/s
  std::array<double, 16> P{};  ///< row-major 4 x 4
};

// A world model's broadcast: its own motion and, when it saw the ball, its sighting, all as they
// were at the sensor timestamp `stamp`; its ball estimate; and its opponent sightings.
struct TeammateMessage {
  RobotId sender = 0;
  TimeNs stamp = 0;
  Pose2 pose;    ///< sender's estimate of its own pose in the field
  Twist2 twist;  ///< sender's estimate of its own twist (body frame)
  bool ball_seen = false;
  Vec2 ball;                    ///< sender's relative ball sighting (its own robot frame), when ball_seen
  BallBelief ball_belief;       ///< sender's ball estimate (built-in world models fill it)
  std::vector<Vec2> opponents;  ///< sender's opponent sightings (its own robot frame), as its frame had them
};

// ---- What a world model knows and assumes -------------------------------------------------------

// What a robot knows before the match.
struct WorldModelSetup {
  RobotId self = 0;
  int n_robots = 1;
  std::vector<std::string> team_names;     ///< indexed by RobotId (empty when built in code)
  std::vector<Vec2> landmarks;             ///< the map, field frame, m
  Pose2 initial_pose;                      ///< own start pose, field frame
  double robot_radius = 0.25;              ///< m
  double ball_radius = 0.11;               ///< m
  double period_s = 0.03;                  ///< s between sensor frames
  Vec2 field_half_extent_lines{4.5, 3.0};  ///< m, half the field inside its lines along x and y
  Vec2 field_half_extent_walls{5.5, 4.0};  ///< m, half the walled area along x and y
  std::uint64_t seed = 1;                  ///< master seed: the model's random streams derive from it
};

// What the estimators assume about the sensors; defaults are the simulator's values (docs/thesis.md §2).
struct AssumedSensorModel {
  double vision_variance_along = 0.0036;   ///< m^2 per m of distance, along the line of sight
  double vision_variance_across = 0.0009;  ///< m^2 per m of distance, across it
  // Keeps an object at (almost) zero distance from getting a zero variance; 1 mm^2 is far below
  // the variance at any distance that occurs (0.0009 m^2 at 1 m).
  double vision_variance_floor = 1e-6;        ///< m^2, added along and across
  double vision_range = 4.0;                  ///< m
  double field_of_view = 2.0 * kPi;           ///< rad, centred on the robot's heading (2 pi: all round)
  double odometry_variance_per_metre = 0.02;  ///< m^2 per m of displacement, on dx and dy
  double odometry_variance_per_radian =
      0.02;  ///< rad^2 per rad of rotation, on dtheta (the thesis is silent: the same factor)
  // Added to every odometry component. A component with no motion reads exactly (docs/thesis.md §2: the
  // variance is proportional to the true motion), which at face value makes the odometry
  // likelihood so sharp that the pose + twist filter is starved of particles. The floor is measured
  // in docs/performance.md.
  double odometry_variance_floor = 1e-3;  ///< m^2 (rad^2)
  double compass_sigma = 0.05;            ///< rad
};

// A plugin's own parameters: its plugins.NAME section of the scenario, key -> the value's YAML text.
using PluginParams = std::map<std::string, std::string>;

// ---- What a world model answers -----------------------------------------------------------------

// An estimate's covariance (field frame): position, heading, velocity, yaw rate, with the
// position-heading cross terms (the pose's whole 3 x 3 block). Only the blocks the estimate has are
// meaningful (a ball has no heading).
struct Covariance {
  double xx = 0, xy = 0, yy = 0;        ///< m^2
  double theta = 0;                     ///< rad^2
  double xtheta = 0, ytheta = 0;        ///< m rad
  double vxvx = 0, vxvy = 0, vyvy = 0;  ///< (m/s)^2
  double omega = 0;                     ///< (rad/s)^2
};

// One tracked object as reported.
struct ObjectEstimate {
  Pose2 pose;              ///< field frame; the ball's theta is 0
  Vec2 velocity_in_field;  ///< m/s
  double omega = 0.0;      ///< rad/s; 0 for the ball
  TimeNs data_t = 0;       ///< stamp of the newest data behind the estimate
  bool valid = false;      ///< false until there is any data
  bool has_covariance = false;
  Covariance covariance;  ///< when has_covariance
};

// One tracked opponent: its track id, the same while the track lives and never reused by the
// tracker, and its estimate (position and velocity with their covariance; no heading: theta 0).
struct OpponentTrack {
  std::uint64_t id = 0;
  ObjectEstimate estimate;
};

// An own pose and twist estimate at time t.
struct SelfEstimate {
  Pose2 pose;
  Twist2 twist;
  TimeNs t = 0;
};

// One particle of one of the world model's particle clouds, for recording (particles.csv) and the
// replay.
struct ParticleSample {
  static constexpr int kSelf = -1;  ///< `filter` of the own localization's particles
  static constexpr int kBall = -2;  ///< `filter` of the ball's
  int filter = kSelf;               ///< kSelf, kBall, or the RobotId of the teammate the cloud tracks
  double x = 0.0, y = 0.0;          ///< field frame, m
  double weight = 0.0;              ///< normalized within its cloud (the clouds sum to one each)
};

// One named count a world model or a component keeps (late data inserted, sightings assigned...):
// a list of them, in the order they were added, is what counters answer.
struct Counter {
  std::string name;  ///< letters, digits or '_'
  std::uint64_t value = 0;
};
using Counters = std::vector<Counter>;

// Adds `value` to the count `name` of `counters`, appending it if it is not there yet.
inline void add_count(Counters& counters, std::string_view name, std::uint64_t value) {
  for (Counter& c : counters) {
    if (c.name == name) {
      c.value += value;
      return;
    }
  }
  counters.push_back({std::string(name), value});
}

// The count `name` of `counters`, 0 when it has none.
inline std::uint64_t count_of(const Counters& counters, std::string_view name) {
  for (const Counter& c : counters)
    if (c.name == name) return c.value;
  return 0;
}

}  // namespace wmsim
