#include "estimators/ball_imm.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace wmsim {

namespace {
BallKfParams with_q(BallKfParams p, double q) {
  p.process_noise = q;
  return p;
}
}  // namespace

BallImm::BallImm(const BallKfParams& kf, const BallImmParams& p, BallWalls walls)
    : kf_{BallKf(with_q(kf, p.q_roll), walls), BallKf(with_q(kf, p.q_kick), walls)}, p_(p) {}

Eigen::Matrix2d BallImm::transition(double dt) const {
  const double d = std::max(0.0, dt);
  const double to_kick = -std::expm1(-p_.rate_to_kick * d), to_roll = -std::expm1(-p_.rate_to_roll * d);
  Eigen::Matrix2d T;
  T << 1.0 - to_kick, to_kick, to_roll, 1.0 - to_roll;
  return T;
}

void BallImm::apply(State& s, const BallKf::VisionMeasurement& m, TimeNs t) const {
  if (!s.combined.initialized) {
    for (int j = 0; j < 2; ++j) kf_[j].initialize(s.mode[j], m.position_in_field, m.R, t);
    s.probability << 1.0 - p_.initial_kick_probability, p_.initial_kick_probability;
    combine(s);
    return;
  }
  // Mixing: c_j = sum_i T_ij mu_i, mu_i|j = T_ij mu_i / c_j.
  const Eigen::Matrix2d T = transition(to_seconds(t - s.combined.t));
  const Eigen::Vector2d c = T.transpose() * s.probability;
  std::array<BallKf::State, 2> mixed = s.mode;
  for (int j = 0; j < 2; ++j) {
    if (!(c(j) > 0.0)) continue;  // a mode with no probability keeps its own estimate
    BallKf::Vector4 x = BallKf::Vector4::Zero();
    for (int i = 0; i < 2; ++i) x += (T(i, j) * s.probability(i) / c(j)) * s.mode[i].x;
    BallKf::Matrix4 P = BallKf::Matrix4::Zero();
    for (int i = 0; i < 2; ++i) {
      const BallKf::Vector4 d = s.mode[i].x - x;
      P += (T(i, j) * s.probability(i) / c(j)) * (s.mode[i].P + d * d.transpose());
    }
    mixed[j].x = x;
    mixed[j].P = 0.5 * (P + P.transpose());
  }
  // Mode-matched filters and their log-likelihoods.
  Eigen::Vector2d log_l;
  for (int j = 0; j < 2; ++j) {
    kf_[j].predict(mixed[j], t);
    BallKf::Innovation in;
    kf_[j].update(mixed[j], m.position_in_field, m.R, &in);
    const double maha = in.nu.dot(in.S.inverse() * in.nu);
    log_l(j) = -0.5 * maha - 0.5 * std::log(in.S.determinant()) - std::log(2.0 * kPi);
  }
  s.mode = mixed;
  // mu_j = c_j L_j / sum, in logs against the larger term so neither underflows alone.
  Eigen::Vector2d log_w;
  for (int j = 0; j < 2; ++j) log_w(j) = c(j) > 0.0 ? std::log(c(j)) + log_l(j) : -INFINITY;
  const double top = log_w.maxCoeff();
  Eigen::Vector2d w((log_w.array() - top).exp());
  s.probability = w / w.sum();
  combine(s);
}

void BallImm::combine(State& s) {
  const BallKf::State& a = s.mode[0];
  BallKf::State& out = s.combined;
  out.x = s.probability(0) * a.x + s.probability(1) * s.mode[1].x;
  out.P = BallKf::Matrix4::Zero();
  for (int j = 0; j < 2; ++j) {
    const BallKf::Vector4 d = s.mode[j].x - out.x;
    out.P += s.probability(j) * (s.mode[j].P + d * d.transpose());
  }
  out.P = 0.5 * (out.P + out.P.transpose()).eval();
  out.t = a.t;
  out.initialized = a.initialized;
}

}  // namespace wmsim
