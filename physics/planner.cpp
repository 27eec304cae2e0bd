#include "physics/planner.hpp"

#include <algorithm>
#include <cmath>

namespace wmsim {

Vec2 PlannerField::free_half_extent(double radius) const {
  const double keep = radius + 2.0 * ball_radius + 0.02;
  return {wall_half_x - keep, wall_half_y - keep};
}

Vec2 PlannerField::clamp_to_free(Vec2 p, double radius) const {
  const Vec2 h = free_half_extent(radius);
  return {std::clamp(p.x, -h.x, h.x), std::clamp(p.y, -h.y, h.y)};
}

Planner::Planner(const RobotsParams& params, const PlannerField& field, const Pose2& start, Rng rng)
    : params_(&params), field_(field), rng_(rng), target_(start) {}

void Planner::set_target(const Pose2& target, bool hold) {
  target_ = target;
  mode_ = Mode::roam;
  leg_time_ = 0.0;
  hold_ = hold;
}

void Planner::carried(Vec2 ball) {
  velocity_ = {0, 0};
  omega_ = 0.0;
  hold_ = false;
  new_leg(ball);
}

void Planner::new_leg(Vec2 ball) {
  leg_time_ = 0.0;
  if (play() && rng_.bernoulli(params_->planner.chase_probability)) {
    // Go for the ball and kick it towards a random point of the field.
    mode_ = Mode::chase;
    const double fx = 0.5 * field_.length, fy = 0.5 * field_.width;
    kick_target_ = {rng_.uniform(-fx, fx), rng_.uniform(-fy, fy)};
    chase(ball);
    return;
  }
  mode_ = Mode::roam;
  const Vec2 h = field_.free_half_extent(params_->radius);
  const double mx = std::max(0.0, h.x - params_->planner.target_margin);
  const double my = std::max(0.0, h.y - params_->planner.target_margin);
  target_ = {{rng_.uniform(-mx, mx), rng_.uniform(-my, my)}, rng_.uniform(-kPi, kPi)};
}

void Planner::chase(Vec2 ball) {
  // Line up just behind the ball, facing the kick target.
  Vec2 dir = kick_target_ - ball;
  const double n = norm(dir);
  dir = n > 1e-9 ? dir / n : Vec2{1, 0};
  const double behind = params_->radius + field_.ball_radius + 0.02;
  target_ = {field_.clamp_to_free(ball - behind * dir, params_->radius), std::atan2(dir.y, dir.x)};
}

void Planner::escape(Vec2 p, Vec2 away, bool stop_dead) {
  if (stop_dead) {
    velocity_ = {0, 0};
    omega_ = 0.0;
  }
  hold_ = false;
  mode_ = Mode::roam;
  ++collision_stops_;
  const double dir = std::atan2(away.y, away.x) + rng_.uniform(-kPi / 3, kPi / 3);
  const Vec2 t =
      field_.clamp_to_free(p + params_->planner.escape_distance * Vec2{std::cos(dir), std::sin(dir)}, params_->radius);
  target_ = {t, rng_.uniform(-kPi, kPi)};
  leg_time_ = 0.0;
}

std::optional<Vec2> Planner::plan(const Pose2& body, Vec2 body_velocity, double body_omega, bool touching, Vec2 ball,
                                  double dt) {
  const RobotsParams& rp = *params_;
  const PlannerParams& pp = rp.planner;
  const Vec2 p = body.p;
  const double theta = body.theta;
  std::optional<Vec2> kick;
  // Plans from the commanded motion (what the wheels do): while a robot is pushed or blocked its
  // wheels do not follow its body. Once free, the controller takes up the body's motion again.
  if (dynamic() && !touching) {
    velocity_ = body_velocity;
    omega_ = body_omega;
  }
  const Vec2 v_now = velocity_;
  const double w_now = omega_;

  if (mode_ == Mode::chase) chase(ball);
  Vec2 to_target = target_.p - p;
  double dist = norm(to_target);
  double heading_err = wrap_angle(target_.theta - theta);
  leg_time_ += dt;
  if (hold_) leg_time_ = 0.0;
  if (mode_ == Mode::chase) {
    // Kick when lined up behind the ball and touching it.
    if (dist < 0.08 && std::abs(heading_err) < 0.15 && norm(ball - p) < rp.radius + field_.ball_radius + 0.1) {
      const double speed = rng_.uniform(pp.kick_speed_min, std::max(pp.kick_speed_min, pp.kick_speed_max));
      kick = speed * Vec2{std::cos(target_.theta), std::sin(target_.theta)};
      new_leg(ball);
    } else if (leg_time_ > pp.max_leg_time) {
      new_leg(ball);
    }
  } else {
    const bool reached = dist < pp.position_tolerance && std::abs(heading_err) < pp.heading_tolerance;
    if (!hold_ && (reached || leg_time_ > pp.max_leg_time)) new_leg(ball);
  }
  to_target = target_.p - p;
  dist = norm(to_target);
  heading_err = wrap_angle(target_.theta - theta);

  // Linear: head for the target at the speed from which it can still stop in time, changing
  // velocity by at most max_acceleration * dt (a convex step, so the speed limit holds too).
  Vec2 v_des{0, 0};
  if (dist > 1e-9) {
    const double s = std::min(rp.max_speed, std::sqrt(2.0 * rp.max_acceleration * dist));
    v_des = (s / dist) * to_target;
  }
  Vec2 dv = v_des - v_now;
  const double dv_max = rp.max_acceleration * dt;
  if (norm(dv) > dv_max) dv = (dv_max / norm(dv)) * dv;
  velocity_ = v_now + dv;

  // Angular: the same profile on the heading error.
  const double w_des = std::copysign(
      std::min(rp.max_angular_speed, std::sqrt(2.0 * rp.max_angular_acceleration * std::abs(heading_err))),
      heading_err);
  const double dw_max = rp.max_angular_acceleration * dt;
  omega_ = w_now + std::clamp(w_des - w_now, -dw_max, dw_max);
  return kick;
}

}  // namespace wmsim
