#pragma once
// Ball Kalman filter (docs/thesis.md §4.2): state (x, vx, y, vy) in the field, constant-velocity transition
// with white-noise acceleration q (velocity variance q dt, position variance q dt^3 / 3,
// covariance q dt^2 / 2), measurement of the absolute position with R = sigma^2 I, or with a
// given 2x2 R per measurement (the vision noise of a sighting rotated into the field).

#include <Eigen/Core>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "wmsim/types.hpp"
#include "estimators/ball_walls.hpp"

namespace wmsim {

class BallKf {
 public:
  using Vector4 = Eigen::Matrix<double, 4, 1>;
  using Matrix4 = Eigen::Matrix<double, 4, 4>;

  struct State {
    Vector4 x = Vector4::Zero();      ///< (x, vx, y, vy), m and m/s
    Matrix4 P = Matrix4::Identity();  ///< covariance
    TimeNs t = 0;                     ///< time of the estimate
    bool initialized = false;
  };
  // An absolute ball position in the field.
  struct Measurement {
    Vec2 position_in_field;
  };

  // A ball position in the field with its own 2x2 noise covariance R (field frame).
  struct VisionMeasurement {
    Vec2 position_in_field;
    Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  };
  // The innovation of an update and its covariance S = H P H' + R.
  struct Innovation {
    Eigen::Vector2d nu = Eigen::Vector2d::Zero();
    Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  };

  // With `walls` on, every prediction bounces off them (estimators/ball_walls.hpp).
  explicit BallKf(const BallKfParams& p, BallWalls walls = {}) : p_(p), walls_(walls) {}

  // Starts the filter at a first sighting: position variance sigma^2, velocity zero with variance
  // initial_velocity_sigma^2.
  void initialize(State& s, Vec2 position_in_field, TimeNs t) const;
  // Advances to t (t >= s.t), off the walls if they are on.
  void predict(State& s, TimeNs t) const;
  void update(State& s, Vec2 position_in_field) const;
  // initialize, or predict to t and update: the step the lag buffer replays.
  void apply(State& s, const Measurement& m, TimeNs t) const;

  // The same with a measurement's own R: initialize with position covariance R (velocity as
  // above), update in Joseph form (returning the innovation if `innovation` is not null), and the
  // step the lag buffer replays.
  void initialize(State& s, Vec2 position_in_field, const Eigen::Matrix2d& R, TimeNs t) const;
  void update(State& s, Vec2 position_in_field, const Eigen::Matrix2d& R, Innovation* innovation = nullptr) const;
  void apply_vision(State& s, const VisionMeasurement& m, TimeNs t) const;

  const BallKfParams& params() const { return p_; }
  // The constant-velocity transition over dt (negative dt: backwards) and the white-noise
  // acceleration covariance of intensity q accumulated over |dt|, the matrices predict uses.
  static Matrix4 transition(double dt);
  static Matrix4 process_noise(double q, double dt);
  // process_noise's distinct terms, for the predictions that write F P F' + Q out: position q |dt|^3 / 3,
  // position-velocity q dt^2 / 2, velocity q |dt|.
  struct NoiseTerms {
    double pp, pv, vv;
  };
  static NoiseTerms noise_terms(double q, double dt) {
    const double d = dt < 0.0 ? -dt : dt;
    return {q * d * d * d / 3.0, q * d * d / 2.0, q * d};
  }
  // The measurement matrix: the position rows of (x, vx, y, vy).
  static Eigen::Matrix<double, 2, 4> measurement_matrix();

  static Vec2 position(const State& s) { return {s.x(0), s.x(2)}; }
  static Vec2 velocity(const State& s) { return {s.x(1), s.x(3)}; }

 private:
  BallKfParams p_;
  BallWalls walls_;
};

}  // namespace wmsim
