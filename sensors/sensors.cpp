#include "sensors/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace wmsim {

RobotSensors::RobotSensors(const Scenario& scenario, RobotId self)
    : scenario_(scenario),
      self_(self),
      odometry_rng_(scenario.seed, "odometry/" + scenario.robots.team[static_cast<std::size_t>(self)].name),
      compass_rng_(scenario.seed, "compass/" + scenario.robots.team[static_cast<std::size_t>(self)].name),
      vision_rng_(scenario.seed, "vision/" + scenario.robots.team[static_cast<std::size_t>(self)].name),
      // Drawn from only when outliers are on, so a world without them reads as before.
      outlier_rng_(scenario.seed, "vision_outliers/" + scenario.robots.team[static_cast<std::size_t>(self)].name) {
  const std::size_t cap =
      scenario.sensors.vision.landmarks.size() + scenario.robots.team.size() + scenario.opponents.team.size();
  order_.reserve(cap);
  for (auto* v : {&scratch_measured_, &scratch_true_, &scratch_other_measured_, &scratch_other_true_}) v->reserve(cap);
  near_.reserve(scenario.robots.team.size() + scenario.opponents.team.size());
}

void RobotSensors::find_near_bodies(Vec2 eye, const std::vector<BodyState>& robots,
                                    const std::vector<BodyState>& opponents) {
  eye_ = eye;
  near_.clear();
  if (!scenario_.sensors.vision.occlusion) return;
  // A body that blocks a line of sight to a target in range is within its radius of a point of
  // it, so within range + radius of the eye; the margin is far above rounding.
  const double range = scenario_.sensors.vision.range;
  const auto reach_sq = [range](double radius) {
    const double r = range + radius + 1e-6;
    return r * r * (1.0 + 1e-9);
  };
  const double robot_reach = reach_sq(scenario_.robots.radius), opponent_reach = reach_sq(scenario_.opponents.radius);
  for (std::size_t j = 0; j < robots.size(); ++j)
    if (static_cast<int>(j) != self_ && norm_sq(robots[j].pose.p - eye) <= robot_reach)
      near_.push_back({robots[j].pose.p, static_cast<int>(j), false});
  for (std::size_t k = 0; k < opponents.size(); ++k)
    if (norm_sq(opponents[k].pose.p - eye) <= opponent_reach)
      near_.push_back({opponents[k].pose.p, static_cast<int>(k), true});
}

bool RobotSensors::visible(Vec2 target, int skip_robot, int skip_opponent, bool skip_ball,
                           const BodyState& ball) const {
  const Vec2 eye = eye_;
  const double range = scenario_.sensors.vision.range;
  if (norm_sq(target - eye) > range * range) return false;
  if (!scenario_.sensors.vision.occlusion) return true;
  // Only the bodies near the line of sight are asked.
  const SegmentBox near(eye, target,
                        std::max({scenario_.robots.radius, scenario_.opponents.radius, scenario_.ball.radius}));
  for (const NearBody& b : near_) {
    if (b.index == (b.opponent ? skip_opponent : skip_robot) || near.outside(b.p)) continue;
    if (segment_blocked(eye, target, b.p, b.opponent ? scenario_.opponents.radius : scenario_.robots.radius))
      return false;
  }
  return skip_ball || !segment_blocked(eye, target, ball.pose.p, scenario_.ball.radius);
}

Vec2 RobotSensors::noisy(Vec2 rel) {
  // docs/thesis.md §2: variance 0.0036 d along the line of sight, 0.0009 d across it.
  const VisionParams& vp = scenario_.sensors.vision;
  const double d = norm(rel);
  if (d <= 0.0) return rel;
  const Vec2 along = rel / d, across{-along.y, along.x};
  const double k =
      vp.outlier_probability > 0.0 && outlier_rng_.bernoulli(vp.outlier_probability) ? vp.outlier_scale : 1.0;
  const double n_along = vision_rng_.normal(0.0, k * std::sqrt(vp.variance_along * d));
  const double n_across = vision_rng_.normal(0.0, k * std::sqrt(vp.variance_across * d));
  return rel + n_along * along + n_across * across;
}

void RobotSensors::emit_shuffled(const std::vector<Vec2>& measured, const std::vector<Vec2>& true_rel,
                                 std::vector<Vec2>& measured_out, std::vector<Vec2>& true_out) {
  const std::size_t n = measured.size();
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = i;
  for (std::size_t i = n; i > 1; --i) std::swap(order_[i - 1], order_[vision_rng_.below(i)]);
  measured_out.clear();
  true_out.clear();
  for (std::size_t i : order_) {
    measured_out.push_back(measured[i]);
    true_out.push_back(true_rel[i]);
  }
}

void RobotSensors::read(TimeNs t, const std::vector<BodyState>& robots, const std::vector<BodyState>& opponents,
                        const BodyState& ball, const Pose2& wheel_displacement, const Hidden& hidden,
                        SensorFrame& frame, SensorTruth& truth) {
  const Pose2 pose = robots[static_cast<std::size_t>(self_)].pose;
  frame.t = t;
  frame.robot = self_;
  find_near_bodies(pose.p, robots, opponents);

  // Odometry: the displacement since the previous period in the previous robot frame, with
  // variance 0.02 x the true distance on each axis (and per radian on the heading).
  const Pose2 true_delta = has_previous_ ? between(previous_pose_, pose) : Pose2{};
  previous_pose_ = pose;
  has_previous_ = true;
  const OdometryParams& op = scenario_.sensors.odometry;
  const Pose2 delta = op.source == OdometrySource::wheels ? wheel_displacement : true_delta;
  const double sd_xy = std::sqrt(op.variance_per_metre * norm(delta.p));
  const double sd_theta = std::sqrt(op.variance_per_radian * std::abs(delta.theta));
  truth.odometry = true_delta;
  frame.odometry = {{op.scale * delta.p.x + odometry_rng_.normal(0.0, sd_xy),
                     op.scale * delta.p.y + odometry_rng_.normal(0.0, sd_xy)},
                    delta.theta + odometry_rng_.normal(0.0, sd_theta)};

  truth.compass = pose.theta;
  frame.compass = wrap_angle(pose.theta + scenario_.sensors.compass.bias +
                             compass_rng_.normal(0.0, scenario_.sensors.compass.sigma));

  const double miss = scenario_.sensors.vision.miss_probability;
  const double misread = scenario_.sensors.vision.team_misread_probability;

  // Landmarks.
  scratch_measured_.clear();
  scratch_true_.clear();
  for (const Vec2& l : scenario_.sensors.vision.landmarks) {
    if (!visible(l, -1, -1, false, ball)) continue;
    if (vision_rng_.bernoulli(miss)) continue;
    const Vec2 rel = relative_position(pose, l);
    scratch_true_.push_back(rel);
    scratch_measured_.push_back(noisy(rel));
  }
  emit_shuffled(scratch_measured_, scratch_true_, frame.landmarks, truth.landmarks);

  // Robots of both teams, by the colour vision reads: the own team's into the first scratch
  // lists, the other team's into the second. A misread is drawn only where it can happen, so a
  // world without opponents and misreads draws exactly the numbers it drew before they existed.
  scratch_measured_.clear();
  scratch_true_.clear();
  scratch_other_measured_.clear();
  scratch_other_true_.clear();
  const auto sight = [&](Vec2 p, bool teammate) {
    const Vec2 rel = relative_position(pose, p);
    const Vec2 m = noisy(rel);
    const bool read_as_teammate = misread > 0.0 && vision_rng_.bernoulli(misread) ? !teammate : teammate;
    (read_as_teammate ? scratch_true_ : scratch_other_true_).push_back(rel);
    (read_as_teammate ? scratch_measured_ : scratch_other_measured_).push_back(m);
  };
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (static_cast<int>(j) == self_ || hidden.robot(j)) continue;
    if (!visible(robots[j].pose.p, static_cast<int>(j), -1, false, ball)) continue;
    if (vision_rng_.bernoulli(miss)) continue;
    sight(robots[j].pose.p, true);
  }
  for (std::size_t k = 0; k < opponents.size(); ++k) {
    if (hidden.opponent(k)) continue;
    if (!visible(opponents[k].pose.p, -1, static_cast<int>(k), false, ball)) continue;
    if (vision_rng_.bernoulli(miss)) continue;
    sight(opponents[k].pose.p, false);
  }
  emit_shuffled(scratch_measured_, scratch_true_, frame.teammates, truth.teammates);
  emit_shuffled(scratch_other_measured_, scratch_other_true_, frame.opponents, truth.opponents);

  // Ball.
  frame.ball_seen = false;
  if (!hidden.ball && visible(ball.pose.p, -1, -1, true, ball) && !vision_rng_.bernoulli(miss)) {
    truth.ball = relative_position(pose, ball.pose.p);
    frame.ball = noisy(truth.ball);
    frame.ball_seen = true;
  }
}

}  // namespace wmsim
