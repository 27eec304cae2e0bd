#pragma once
// Vision-corrected teammate Kalman filter: the cheaper sibling of TeammatePf for teams of many
// robots, with the same assumptions (the TeammatePfParams: accelerations, broadcast errors,
// observer variance, restart) and the same two measurements, in closed form. The state is two
// independent linear blocks: the position and velocity in the field (x, vx, y, vy), constant
// velocity under white-noise acceleration of intensity linear_acceleration_sigma^2 (BallKf's
// model, without walls), and the heading and yaw rate (theta, omega) under white-noise angular
// acceleration of intensity angular_acceleration_sigma^2. A broadcast measures the whole state
// (its body twist turned into the field by its own heading; R diagonal from the broadcast sigmas),
// a sighting the position with the vision noise of its line of sight plus observer_variance.
// Meant to run inside a LagBuffer, as TeammatePf: late broadcasts are replayed exactly. Its
// parameters are the particle filter's, chosen for it (docs/tuning.md), not tuned for this filter.

#include <Eigen/Core>

#include "estimators/ball_kf.hpp"
#include "estimators/sensor_model.hpp"
#include "estimators/teammate_pf.hpp"
#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

class TeammateKf {
 public:
  struct State {
    BallKf::State motion;                               ///< (x, vx, y, vy) and its covariance; t, initialized
    Eigen::Vector2d heading = Eigen::Vector2d::Zero();  ///< (theta, omega), theta in [-pi, pi)
    Eigen::Matrix2d P_heading = Eigen::Matrix2d::Identity();
    TimeNs t() const { return motion.t; }
    bool initialized() const { return motion.initialized; }
    Pose2 pose() const { return {BallKf::position(motion), heading(0)}; }
    // The twist in the body frame, as a broadcast carries it.
    Twist2 twist() const;
  };
  using Measurement = TeammatePf::Measurement;
  // A measurement with what apply derives from it alone, computed once (a history replays it):
  // a broadcast's velocity in the field, a sighting's position in the field and its noise.
  struct Prepared {
    Measurement m;
    Vec2 velocity_in_field;              ///< broadcast
    BallKf::VisionMeasurement in_field;  ///< sighting
  };
  Prepared prepare(const Measurement& m) const;

  // `bounds`: half extents the robot's centre stays within (the mean is kept inside).
  TeammateKf(const TeammatePfParams& p, const SensorModel& sensor_model, Vec2 bounds);

  // The state of a broadcast, with the broadcast sigmas as its covariance.
  void initialize(State& s, const Pose2& pose, const Twist2& twist, TimeNs t) const;
  // Motion to t (t >= s.t).
  void predict(State& s, TimeNs t) const;
  // Predicts to t and takes the measurement; a broadcast starts the filter, and restarts it when
  // its log-likelihood under the prediction (-0.5 x its squared Mahalanobis distance) is below
  // restart_log_likelihood; a sighting that unlikely is left out (an outlier). Sightings before
  // the first broadcast are ignored.
  void apply(State& s, const Measurement& m, TimeNs t) const { apply(s, prepare(m), t); }
  void apply(State& s, const Prepared& p, TimeNs t) const;

  // The position at t, moved at the state's velocity from its time (never backwards); false
  // before the first broadcast.
  bool position_at(const State& s, TimeNs t, Vec2& p) const;

  // The covariance as an estimate reports it (field frame; no position-heading terms: the blocks
  // are independent).
  static Covariance covariance(const State& s);

 private:
  TeammatePfParams p_;
  SensorModel sensor_model_;
  Vec2 bounds_;
  BallKf motion_;
  BallKf::Matrix4 broadcast_R_;          ///< a broadcast's noise, (x, vx, y, vy)
  Eigen::Matrix2d broadcast_R_heading_;  ///< and (theta, omega)
};

}  // namespace wmsim
