#pragma once
// One-step out-of-sequence update of the ball Kalman filter by retrodiction (Bar-Shalom,
// "Update with out-of-sequence measurements in tracking: exact solution", IEEE Trans. AES 38(3),
// 2002, algorithm A1), instead of a history replay: the filter keeps, from its last in-sequence
// update at t_k, the estimate x_k|k and P_k|k, the prior P_k|k-1, the innovation nu_k and its
// covariance S_k. A measurement z_d stamped t_d < t_k is applied as
//   F = F(t_d <- t_k) (the constant-velocity transition backwards), Q = Q(t_k - t_d),
//   P_vv = Q - Q H' S_k^-1 H Q,  P_xv = Q - P_k|k-1 H' S_k^-1 H Q,
//   x_d|k = F (x_k|k - Q H' S_k^-1 nu_k),  P_d|k = F (P_k|k + P_vv - P_xv - P_xv') F',
//   P_xz = (P_k|k - P_xv) F' H',  S_d = H P_d|k H' + R_d,
//   x_k|k += P_xz S_d^-1 (z_d - H x_d|k),  P_k|k -= P_xz S_d^-1 P_xz'.
// This is exact for a linear-Gaussian model when t_{k-1} <= t_d < t_k and it is the only late
// measurement in that interval. Approximations, as in the paper: a measurement older than t_{k-1}
// (a multi-step lag) goes through the same formulas, which then ignore the in-sequence updates
// between t_d and t_{k-1}; a second late measurement before the next in-sequence one reuses the
// stored nu_k, S_k and P_k|k-1, which no longer describe the updated x_k|k. With a lag of many
// periods the approximate P_d|k (or the updated P_k|k) can lose its positive definiteness (it
// subtracts the process noise of the whole lag but the information of one update only); such a
// measurement is rejected and the state left as it was (in the thesis world with the good
// network: lags of 0.24 s and more, 8 to 17 periods). One stamped later
// than, or at, t_k is an ordinary predict and update (dt 0 for an equal stamp).
//
// Before any in-sequence update there is no prior: the filter starts at its first sighting. A
// measurement earlier than that first one restarts the filter at it and applies the first one
// again as an in-sequence update, which is exact.

#include <Eigen/Core>

#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"
#include "estimators/ball_kf.hpp"

namespace wmsim {

class BallRetrodiction {
 public:
  struct State {
    BallKf::State kf;                                     ///< x_k|k, P_k|k at t_k = kf.t
    BallKf::Matrix4 prior = BallKf::Matrix4::Identity();  ///< P_k|k-1
    BallKf::Innovation innovation;                        ///< nu_k and S_k
    // Whether t_k's step was the filter's start (no prior yet), and that first measurement.
    bool started_only = true;
    BallKf::VisionMeasurement first;
  };
  const BallKfParams& params() const { return kf_.params(); }

  // dropped: older than max_lag; rejected: the retrodicted covariance was not positive definite.
  enum class Outcome { in_sequence, retrodicted, dropped, rejected };

  // `max_lag`: a measurement more than this behind t_k is dropped.
  // With `walls` on, in-sequence predictions bounce off them; a retrodiction ignores them.
  BallRetrodiction(const BallKfParams& p, double max_lag, BallWalls walls = {})
      : kf_(p, walls), max_lag_ns_(seconds_to_ns(max_lag)) {}

  Outcome take(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const;
  // The in-sequence step at t >= t_k and the retrodicted one at t < t_k (no age check).
  void in_sequence(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const;
  // false (and the state unchanged) if the measurement is rejected.
  bool retrodict(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const;

 private:
  BallKf kf_;
  TimeNs max_lag_ns_;
};

}  // namespace wmsim
