#pragma once
// A synthetic world for the estimator tests: kinematic robots driving to random targets under the
// docs/thesis.md §1 limits, the random-walk ball bouncing off the walls, and readings with the docs/thesis.md §2 noise
// (no physics engine, no occlusion). Truth and readings come from seeded streams, so every test
// run sees the same world.

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/geometry.hpp"
#include "wmsim/types.hpp"
#include "model/params.hpp"
#include "base/rng.hpp"

namespace wmsim::synthetic {

struct WorldParams {
  int n_robots = 3;
  double period_s = 0.03;
  int substeps = 6;  ///< kinematic steps per period
  Vec2 wall_half{5.5, 4.0};
  double robot_radius = 0.25;
  double ball_radius = 0.11;
  double max_speed = 2.0, max_accel = 1.5, max_omega = 3.0, max_alpha = 6.0;
  double ball_accel_variance = 0.16, ball_max_speed = 2.0;
  double odometry_variance_per_metre = 0.02;
  double odometry_variance_per_radian = 0.02;
  double compass_sigma = 0.05;
  double vision_variance_along = 0.0036, vision_variance_across = 0.0009;
  double vision_range = 4.0;
  double miss_probability = 0.05;
  std::vector<Vec2> landmarks = VisionParams{}.landmarks;
  std::vector<Pose2> starts = {{{-2.0, 0.0}, 0.0}, {{1.0, 1.5}, -kPi / 2}, {{1.0, -1.5}, kPi / 2}};
  Vec2 ball_start{0.0, 0.0};
  bool robots_move = true;
};

class World {
 public:
  World(const WorldParams& p, std::uint64_t seed)
      : p_(p), motion_rng_(seed, "synthetic/motion"), sense_rng_(seed, "synthetic/sensors") {
    for (int i = 0; i < p.n_robots; ++i) {
      Robot r;
      r.pose = i < static_cast<int>(p.starts.size()) ? p.starts[i] : Pose2{{-3.0 + 1.5 * i, 2.0}, 0.0};
      r.prev_pose = r.pose;
      r.target = r.pose;
      robots_.push_back(r);
    }
    ball_ = p.ball_start;
    for (auto& r : robots_) new_target(r);
  }

  TimeNs t() const { return t_; }
  double period_s() const { return p_.period_s; }
  int n_robots() const { return p_.n_robots; }
  const Pose2& pose(int i) const { return robots_[i].pose; }
  Vec2 velocity_in_field(int i) const { return robots_[i].v_field; }
  double omega(int i) const { return robots_[i].omega; }
  Twist2 twist(int i) const { return twist_from_field(robots_[i].v_field, robots_[i].omega, robots_[i].pose.theta); }
  Vec2 ball() const { return ball_; }
  Vec2 ball_velocity() const { return ball_v_; }
  const WorldParams& params() const { return p_; }

  // Moves a robot somewhere else without its odometry noticing (the kidnapped robot).
  void kidnap(int i, const Pose2& pose) {
    robots_[i].pose = pose;
    robots_[i].prev_pose = pose;
    robots_[i].v_field = {};
    robots_[i].omega = 0.0;
    new_target(robots_[i]);
  }

  // One period of truth.
  void step() {
    for (auto& r : robots_) r.prev_pose = r.pose;
    const double h = p_.period_s / p_.substeps;
    for (int k = 0; k < p_.substeps; ++k) {
      if (p_.robots_move) {
        for (auto& r : robots_) drive(r, h);
      }
    }
    // The random-walk ball (docs/thesis.md §1): velocity increments ~ N(0, 0.16 dt) per period, capped.
    const double sv = std::sqrt(p_.ball_accel_variance * p_.period_s);
    ball_v_.x += sv * motion_rng_.normal();
    ball_v_.y += sv * motion_rng_.normal();
    const double speed = norm(ball_v_);
    if (speed > p_.ball_max_speed) ball_v_ *= p_.ball_max_speed / speed;
    ball_ += p_.period_s * ball_v_;
    const Vec2 lim{p_.wall_half.x - p_.ball_radius, p_.wall_half.y - p_.ball_radius};
    if (std::abs(ball_.x) > lim.x) {
      ball_.x = std::copysign(2 * lim.x, ball_.x) - ball_.x;
      ball_v_.x = -ball_v_.x;
    }
    if (std::abs(ball_.y) > lim.y) {
      ball_.y = std::copysign(2 * lim.y, ball_.y) - ball_.y;
      ball_v_.y = -ball_v_.y;
    }
    t_ += seconds_to_ns(p_.period_s);
  }

  // Robot i's readings of the current period (docs/thesis.md §2).
  SensorFrame sense(int i) {
    SensorFrame f;
    sense_into(i, f);
    return f;
  }
  void sense_into(int i, SensorFrame& f) {
    const Robot& r = robots_[i];
    f.t = t_;
    f.robot = i;
    // Odometry: variance 0.02 x distance on dx and dy, 0.02 x rotation on dtheta (docs/thesis.md §2).
    const Pose2 d = between(r.prev_pose, r.pose);
    const double so = std::sqrt(p_.odometry_variance_per_metre * norm(d.p));
    const double sth = std::sqrt(p_.odometry_variance_per_radian * std::abs(d.theta));
    f.odometry = {{d.p.x + so * sense_rng_.normal(), d.p.y + so * sense_rng_.normal()},
                  wrap_angle(d.theta + sth * sense_rng_.normal())};
    f.compass = wrap_angle(r.pose.theta + p_.compass_sigma * sense_rng_.normal());
    f.landmarks.clear();
    for (const Vec2& l : p_.landmarks) {
      Vec2 obs;
      if (see(r.pose, l, obs)) f.landmarks.push_back(obs);
    }
    shuffle(f.landmarks);
    f.teammates.clear();
    for (int j = 0; j < p_.n_robots; ++j) {
      Vec2 obs;
      if (j != i && see(r.pose, robots_[j].pose.p, obs)) f.teammates.push_back(obs);
    }
    shuffle(f.teammates);
    f.ball_seen = see(r.pose, ball_, f.ball);
  }

 private:
  struct Robot {
    Pose2 pose, prev_pose, target;
    Vec2 v_field;
    double omega = 0.0;
  };

  void new_target(Robot& r) {
    const double mx = p_.wall_half.x - p_.robot_radius - 0.5, my = p_.wall_half.y - p_.robot_radius - 0.5;
    r.target = {{motion_rng_.uniform(-mx, mx), motion_rng_.uniform(-my, my)}, motion_rng_.uniform(-kPi, kPi)};
  }

  // Straight to the target while rotating towards its heading, within the speed and acceleration
  // limits (docs/thesis.md §1).
  void drive(Robot& r, double h) {
    const Vec2 to = r.target.p - r.pose.p;
    const double dist = norm(to);
    const double dth = wrap_angle(r.target.theta - r.pose.theta);
    if (dist < 0.05 && std::abs(dth) < 0.05 && norm(r.v_field) < 0.1) new_target(r);
    const double want_speed = std::min(p_.max_speed, std::sqrt(2.0 * p_.max_accel * std::max(0.0, dist - 0.02)));
    const Vec2 want_v = dist > 1e-9 ? (want_speed / dist) * to : Vec2{};
    Vec2 dv = want_v - r.v_field;
    const double dvn = norm(dv), dv_max = p_.max_accel * h;
    if (dvn > dv_max) dv *= dv_max / dvn;
    r.v_field += dv;
    const double want_w =
        std::clamp(std::copysign(std::sqrt(2.0 * p_.max_alpha * std::abs(dth)), dth), -p_.max_omega, p_.max_omega);
    r.omega += std::clamp(want_w - r.omega, -p_.max_alpha * h, p_.max_alpha * h);
    r.pose.p += h * r.v_field;
    r.pose.theta = wrap_angle(r.pose.theta + h * r.omega);
    const Vec2 lim{p_.wall_half.x - p_.robot_radius, p_.wall_half.y - p_.robot_radius};
    r.pose.p.x = std::clamp(r.pose.p.x, -lim.x, lim.x);
    r.pose.p.y = std::clamp(r.pose.p.y, -lim.y, lim.y);
  }

  // A relative sighting of `point` with the anisotropic vision noise, unless out of range or missed.
  bool see(const Pose2& robot, Vec2 point, Vec2& obs) {
    const Vec2 rel = to_frame(robot, point);
    const double r = norm(rel);
    if (r > p_.vision_range || r < 1e-6) return false;
    if (sense_rng_.bernoulli(p_.miss_probability)) return false;
    const Vec2 u = rel / r, n{-u.y, u.x};
    obs = rel + (std::sqrt(p_.vision_variance_along * r) * sense_rng_.normal()) * u +
          (std::sqrt(p_.vision_variance_across * r) * sense_rng_.normal()) * n;
    return true;
  }

  void shuffle(std::vector<Vec2>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[sense_rng_.below(i)]);
  }

  WorldParams p_;
  Rng motion_rng_, sense_rng_;
  std::vector<Robot> robots_;
  Vec2 ball_, ball_v_;
  TimeNs t_ = 0;
};

// Pose error of docs/thesis.md §6 with I/M = 0.4 r^2.
inline double pose_error(const Pose2& a, const Pose2& b, double radius = 0.25) {
  const double dth = wrap_angle(a.theta - b.theta);
  const double chord_sq = 2.0 - 2.0 * std::cos(dth);  // |e^{i dth} - 1|^2
  return std::sqrt(norm_sq(a.p - b.p) + chord_sq * 0.4 * radius * radius);
}

// Median of a sample (copied).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace wmsim::synthetic
