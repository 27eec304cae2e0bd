#pragma once
// Interacting multiple model ball filter (Blom and Bar-Shalom 1988; Bar-Shalom, Li and
// Kirubarajan, "Estimation with Applications to Tracking and Navigation", 11.6.6): two
// constant-velocity Kalman modes of the same state (x, vx, y, vy), rolling (white-noise
// acceleration q_roll) and kicked or bounced (q_kick), switching as a Markov chain with rates per
// second, over dt p = 1 - exp(-rate dt). One cycle: mixing of the mode estimates with the mixing
// probabilities, mode-matched predict and update (with the measurement's own R), the mode
// likelihoods N(nu; 0, S) of the innovations, the mode probability update, and the combined
// estimate: the moment-matched mixture (mean and covariance, spread of the means included).

#include <array>

#include <Eigen/Core>

#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"
#include "estimators/ball_kf.hpp"

namespace wmsim {

class BallImm {
 public:
  static constexpr int kRoll = 0, kKick = 1;
  struct State {
    std::array<BallKf::State, 2> mode;                        ///< the mode-matched estimates, kRoll and kKick
    Eigen::Vector2d probability = Eigen::Vector2d(1.0, 0.0);  ///< of each mode
    BallKf::State combined;                                   ///< the moment-matched mixture: what the filter reports
  };

  // `kf`: initial_velocity_sigma; its process_noise is unused (the modes have theirs).
  BallImm(const BallKfParams& kf, const BallImmParams& p, BallWalls walls = {});

  // Starts every mode at the first sighting, or runs one cycle to t (t >= the state's time).
  void apply(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const;
  // The mode transition probabilities over dt: row i, column j is P(mode j at t + dt | mode i at t),
  // with the chance of leaving mode i within dt 1 - exp(-rate_i dt) (not the two-state chain's
  // matrix exponential, which also counts switching back; they differ at second order in dt).
  Eigen::Matrix2d transition(double dt) const;

 private:
  static void combine(State& s);
  std::array<BallKf, 2> kf_;
  BallImmParams p_;
};

}  // namespace wmsim
