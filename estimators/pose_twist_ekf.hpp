#pragma once
// Pose + twist extended Kalman filter: the model of the pose + twist particle filter
// (estimators/pose_twist_pf.hpp) with a Gaussian belief. State s = (x, y, theta, vx, vy, omega),
// the twist in the body frame. Parameters: PoseTwistEkfParams (the initial spread is
// pose_twist_pf's).
// - Predict over dt: the twist does a random walk (variance linear_acceleration_sigma^2 dt on vx
//   and vy, angular_acceleration_sigma^2 dt on omega) and the pose integrates the perturbed twist
//   exactly (integrate_twist), as the particle filter's motion does: P <- F (P + Q) F', F the
//   Jacobian of the prediction (analytic).
// - Odometry: a measurement of the displacement the twist produces over dt (twist_displacement),
//   with the sensor model's assumed odometry variance divided by odometry_weight.
// - Compass: a measurement of theta, variance compass_sigma^2 / compass_weight.
// - Landmarks (unlabeled): each sighting is associated with the map landmark of the smallest
//   Mahalanobis distance of its predicted relative position R(theta)' (l - p), under the
//   anisotropic vision noise at the sighting's distance (divided by vision_weight); accepted below
//   the chi-square gate, then one sequential update per sighting (Joseph form).
// Everything is fixed-size: an update allocates nothing.

#include <Eigen/Dense>

#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/sensor_model.hpp"
#include "wmsim/world_model.hpp"

namespace wmsim {

class PoseTwistEkf {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;

  struct State {
    Vec6 x = Vec6::Zero();  ///< x, y, theta (field), vx, vy, omega (body)
    Mat6 P = Mat6::Zero();
    SelfEstimate estimate;
    bool initialized = false;
    int accepted = 0;  ///< landmark sightings used by the last update
    int rejected = 0;  ///< landmark sightings the gate refused in the last update
  };

  // `model`: the initial spread (shared with the particle filter); `ekf`: the random walk, the
  // weights and the gate. Bounds are unused (the signature of the particle
  // filters, for the tests' harness).
  PoseTwistEkf(const PoseTwistPfParams& model, const SensorModel& sensor_model, const LandmarkModel& landmarks,
               Vec2 bounds = {}, const PoseTwistEkfParams& ekf = {});

  // At `pose` at rest, P the initial spread squared. The Rng is unused (the particle filters'
  // signature).
  template <class R>
  void initialize(State& s, const Pose2& pose, TimeNs t, R&) const {
    initialize(s, pose, t);
  }
  void initialize(State& s, const Pose2& pose, TimeNs t) const;
  template <class R>
  void update(State& s, const SensorFrame& frame, R&) const {
    update(s, frame);
  }
  void update(State& s, const SensorFrame& frame) const;

  // The single steps, public for the tests.
  void predict(State& s, double dt) const;
  void update_odometry(State& s, const Pose2& odometry, double dt) const;
  void update_compass(State& s, double compass) const;
  // Associates one sighting (robot frame) and updates with it; false if the gate refused it.
  bool update_landmark(State& s, Vec2 observed_in_robot) const;

  // The covariance as the world model reports it: pose block and the twist in the field frame.
  Covariance covariance(const State& s) const;

 private:
  PoseTwistPfParams model_;
  PoseTwistEkfParams ekf_;
  SensorModel sensor_model_;
  const LandmarkModel* landmarks_;
};

}  // namespace wmsim
