#include "estimators/ball_retrodiction.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace wmsim {

namespace {
void symmetrize(BallKf::Matrix4& P) { P = 0.5 * (P + P.transpose()).eval(); }
}  // namespace

BallRetrodiction::Outcome BallRetrodiction::take(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const {
  if (!s.kf.initialized || t >= s.kf.t) {
    in_sequence(s, m, t);
    return Outcome::in_sequence;
  }
  if (s.kf.t - t > max_lag_ns_) return Outcome::dropped;
  return retrodict(s, m, t) ? Outcome::retrodicted : Outcome::rejected;
}

void BallRetrodiction::in_sequence(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const {
  if (!s.kf.initialized) {
    kf_.initialize(s.kf, m.position_in_field, m.R, t);
    s.started_only = true;
    s.first = m;
    return;
  }
  kf_.predict(s.kf, t);
  s.prior = s.kf.P;
  kf_.update(s.kf, m.position_in_field, m.R, &s.innovation);  // leaves P symmetric
  s.started_only = false;
}

bool BallRetrodiction::retrodict(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const {
  if (s.started_only) {
    // Only the first sighting so far: start again at the earlier one and apply the first in
    // sequence.
    const BallKf::VisionMeasurement first = s.first;
    const TimeNs t_first = s.kf.t;
    s.kf = BallKf::State{};
    in_sequence(s, m, t);
    in_sequence(s, first, t_first);
    return true;
  }
  using Matrix4 = BallKf::Matrix4;
  const double dt = to_seconds(s.kf.t - t);  // > 0
  const Matrix4 F = BallKf::transition(-dt);
  const Matrix4 Q = BallKf::process_noise(kf_.params().process_noise, dt);
  const Eigen::Matrix<double, 2, 4> H = BallKf::measurement_matrix();
  const Eigen::Matrix2d S_inv = s.innovation.S.inverse();
  const Eigen::Matrix<double, 4, 2> QHt = Q * H.transpose();
  const Matrix4 P_vv = Q - QHt * S_inv * QHt.transpose();
  const Matrix4 P_xv = Q - s.prior * H.transpose() * S_inv * QHt.transpose();
  const BallKf::Vector4 x_d = F * (s.kf.x - QHt * S_inv * s.innovation.nu);
  Matrix4 P_d = F * (s.kf.P + P_vv - P_xv - P_xv.transpose()) * F.transpose();
  symmetrize(P_d);
  const Eigen::Matrix<double, 4, 2> P_xz = (s.kf.P - P_xv) * F.transpose() * H.transpose();
  const Eigen::Matrix2d S_d = H * P_d * H.transpose() + m.R;
  const Eigen::Matrix<double, 4, 2> W = P_xz * S_d.inverse();
  Matrix4 P = s.kf.P - W * P_xz.transpose();
  symmetrize(P);
  // Where the formulas are only approximate, the retrodicted covariance can lose its positive
  // definiteness, and the update with it would be wild: such a measurement is rejected.
  if (Eigen::LLT<Matrix4>(P_d).info() != Eigen::Success || Eigen::LLT<Matrix4>(P).info() != Eigen::Success) {
    return false;
  }
  const Eigen::Vector2d nu_d(m.position_in_field.x - x_d(0), m.position_in_field.y - x_d(2));
  s.kf.x += W * nu_d;
  s.kf.P = P;
  return true;
}

}  // namespace wmsim
