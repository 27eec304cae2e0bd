#pragma once
// A synthetic match for the world-model tests: the synthetic world of synthetic_world.hpp, one
// WorldModel per robot, and a two-state network (docs/thesis.md §3: shifted-gamma latency and loss, a shared
// hidden state) between them. Each period: messages due by now are delivered, every robot takes
// its sensor frame and broadcasts, and every world model reports; the errors of docs/thesis.md §6 against
// the truth are collected.

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

#include "model/params.hpp"
#include "estimators/world_model.hpp"
#include "synthetic_world.hpp"

namespace wmsim::synthetic {

struct TeamParams {
  WorldParams world;
  double good_fraction = 0.8;  ///< docs/thesis.md §3: good 0.8, medium 0.5, bad 0.2
  double mean_bad_dwell = 1.0;
  LinkStateParams good;
  LinkStateParams bad{0.150, 0.300, 0.100, 0.65};
  double warmup_s = 1.0;  ///< errors are collected after this
};

struct Errors {
  std::vector<double> self_pose, self_twist, mate_pose, mate_twist, ball_position, ball_velocity;
};

class Team {
 public:
  Team(const EstimatorParams& ep, const TeamParams& tp, std::uint64_t seed)
      : tp_(tp), world_(tp.world, seed), net_rng_(seed, "synthetic/network") {
    for (int i = 0; i < world_.n_robots(); ++i) {
      WorldModelSetup s;
      s.self = i;
      s.n_robots = world_.n_robots();
      s.landmarks = tp.world.landmarks;
      s.initial_pose = world_.pose(i);
      s.robot_radius = tp.world.robot_radius;
      s.ball_radius = tp.world.ball_radius;
      s.period_s = tp.world.period_s;
      s.field_half_extent_walls = tp.world.wall_half;
      s.seed = seed;
      models_.emplace_back(ep, s);
    }
    reports_.resize(models_.size());
  }

  void step() {
    world_.step();
    const TimeNs now = world_.t();
    advance_network();
    // Messages that arrived since the last period, in arrival order, before the new frames.
    while (!queue_.empty() && queue_.top().arrival <= now) {
      const Pending p = queue_.top();
      queue_.pop();
      models_[static_cast<std::size_t>(p.receiver)].on_message(p.message);
    }
    for (int i = 0; i < world_.n_robots(); ++i) {
      world_.sense_into(i, frame_);
      TeammateMessage out;
      models_[static_cast<std::size_t>(i)].on_sensor_frame(frame_, out);
      for (int j = 0; j < world_.n_robots(); ++j) {
        if (j == i) continue;
        const LinkStateParams& link = good_ ? tp_.good : tp_.bad;
        if (net_rng_.bernoulli(link.loss)) continue;
        const double latency = link.latency_min + net_rng_.gamma(link.gamma_shape(), link.gamma_scale());
        queue_.push({now + seconds_to_ns(latency), seq_++, j, out});
      }
    }
    const bool collect = to_seconds(now) >= tp_.warmup_s;
    for (int i = 0; i < world_.n_robots(); ++i) {
      Report& r = reports_[static_cast<std::size_t>(i)];
      models_[static_cast<std::size_t>(i)].report(now, true, r);
      if (!collect) continue;
      add_robot(r.self, i, errors_.self_pose, errors_.self_twist);
      for (int j = 0; j < world_.n_robots(); ++j) {
        if (j != i && r.teammates[static_cast<std::size_t>(j)].valid) {
          add_robot(r.teammates[static_cast<std::size_t>(j)], j, errors_.mate_pose, errors_.mate_twist);
        }
      }
      if (r.ball.valid) {
        errors_.ball_position.push_back(norm(r.ball.pose.p - world_.ball()));
        errors_.ball_velocity.push_back(norm(r.ball.velocity_in_field - world_.ball_velocity()));
      }
    }
  }

  void run(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / tp_.world.period_s));
    for (int k = 0; k < steps; ++k) step();
  }

  const Errors& errors() const { return errors_; }
  const std::vector<Report>& reports() const { return reports_; }
  const World& world() const { return world_; }
  const WorldModel& model(int i) const { return models_[static_cast<std::size_t>(i)]; }
  WorldModel& model(int i) { return models_[static_cast<std::size_t>(i)]; }

 private:
  struct Pending {
    TimeNs arrival;
    std::uint64_t seq;
    int receiver;
    TeammateMessage message;
    bool operator>(const Pending& o) const { return arrival != o.arrival ? arrival > o.arrival : seq > o.seq; }
  };

  // The shared hidden state, switching once per period with the dwell times of docs/thesis.md §3.
  void advance_network() {
    const double dt = tp_.world.period_s;
    const double p_bad_to_good = dt / tp_.mean_bad_dwell;
    const double f = tp_.good_fraction;
    const double p_good_to_bad = f < 1.0 ? p_bad_to_good * (1.0 - f) / f : 0.0;
    if (good_ ? net_rng_.bernoulli(p_good_to_bad) : net_rng_.bernoulli(p_bad_to_good)) good_ = !good_;
  }

  void add_robot(const ObjectEstimate& e, int robot, std::vector<double>& pose_err, std::vector<double>& twist_err) {
    if (!e.valid) return;
    pose_err.push_back(pose_error(e.pose, world_.pose(robot)));
    const double dv = norm(e.velocity_in_field - world_.velocity_in_field(robot));
    const double dw = e.omega - world_.omega(robot);
    twist_err.push_back(std::sqrt(dv * dv + dw * dw * 0.4 * 0.25 * 0.25));
  }

  TeamParams tp_;
  World world_;
  Rng net_rng_;
  bool good_ = true;
  std::vector<WorldModel> models_;
  std::vector<Report> reports_;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> queue_;
  std::uint64_t seq_ = 0;
  SensorFrame frame_;
  Errors errors_;
};

}  // namespace wmsim::synthetic
