// The ball tracker that fuses the teammates' estimates instead of their sightings (issue
// "beyond the thesis", hypothesis d): a Kalman filter on the own sightings, with the assumed
// anisotropic vision noise of each, and covariance intersection (Julier and Uhlmann 1997) of the
// teammates' broadcast estimates (message.ball_belief), which share information with the own
// estimate (every robot fuses every other's) in ways nobody tracks: CI is consistent whatever
// their correlation, where a Kalman update would count the shared part twice.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "estimators/ball_kf.hpp"
#include "estimators/ball_walls.hpp"
#include "estimators/builtin_components.hpp"
#include "estimators/cv_model.hpp"

namespace wmsim::builtin {
namespace {

using Vector4 = BallKf::Vector4;
using Matrix4 = BallKf::Matrix4;

class CiBall final : public BallTracker {
 public:
  explicit CiBall(const ComponentContext& c)
      : sm_(c.sensor_model),
        p_(c.params.ball_kf),
        observer_variance_(c.params.ball_pf.observer_variance),
        walls_(c.ball_walls),
        bounds_(c.ball_bounds),
        restitution_(c.params.ball_wall_restitution) {}

  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    const Vec2 z = to_parent(observer, ball_in_observer);
    Eigen::Matrix2d R;
    sighting_covariance(sm_, ball_in_observer, observer.theta, observer_variance_, R(0, 0), R(0, 1), R(1, 1));
    R(1, 0) = R(0, 1);
    if (!s_.initialized) {
      const double v = p_.initial_velocity_sigma * p_.initial_velocity_sigma;
      s_.x << z.x, 0.0, z.y, 0.0;
      s_.P.setZero();
      s_.P(0, 0) = R(0, 0), s_.P(0, 2) = s_.P(2, 0) = R(0, 1), s_.P(2, 2) = R(1, 1);
      s_.P(1, 1) = s_.P(3, 3) = v;
      s_.t = t;
      s_.initialized = true;
      ++used_;
      return;
    }
    if (t < s_.t) {  // older than what a teammate's estimate brought: its information is in there
      ++stale_;
      return;
    }
    advance(s_.x, s_.P, s_.t, t);
    s_.t = t;
    Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
    H(0, 0) = 1.0;
    H(1, 2) = 1.0;
    const Eigen::Matrix2d S = H * s_.P * H.transpose() + R;
    const Eigen::Matrix<double, 4, 2> K = s_.P * H.transpose() * S.inverse();
    s_.x += K * Eigen::Vector2d(z.x - s_.x(0), z.y - s_.x(2));
    const Matrix4 IKH = Matrix4::Identity() - K * H;
    s_.P = IKH * s_.P * IKH.transpose() + K * R * K.transpose();
    ++used_;
  }

  void message(const TeammateMessage& m) override {
    const BallBelief& b = m.ball_belief;
    if (!b.valid) return;
    Vector4 xb(b.x[0], b.x[1], b.x[2], b.x[3]);
    Matrix4 Pb = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(b.P.data());
    Pb = 0.5 * (Pb + Pb.transpose());
    if (!s_.initialized) {
      s_.x = xb, s_.P = Pb, s_.t = b.t, s_.initialized = true;
      ++fused_;
      return;
    }
    // Both at the newer of the two times.
    const TimeNs t = std::max(s_.t, b.t);
    advance(xb, Pb, b.t, t);
    advance(s_.x, s_.P, s_.t, t);
    s_.t = t;
    if (intersect(s_.x, s_.P, xb, Pb)) ++fused_;
    else ++rejected_;
  }

  ObjectEstimate estimate(bool cov) const override {
    ObjectEstimate e;
    e.pose.p = BallKf::position(s_);
    e.velocity_in_field = BallKf::velocity(s_);
    e.data_t = s_.t;
    e.valid = s_.initialized;
    e.has_covariance = s_.initialized && cov;
    e.covariance.xx = s_.P(0, 0), e.covariance.xy = s_.P(0, 2), e.covariance.yy = s_.P(2, 2);
    e.covariance.vxvx = s_.P(1, 1), e.covariance.vxvy = s_.P(1, 3), e.covariance.vyvy = s_.P(3, 3);
    return e;
  }
  bool full_covariance(std::array<double, 16>& P) const override {
    if (!s_.initialized) return false;
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(P.data()) = s_.P;
    return true;
  }
  double process_noise() const override { return p_.process_noise; }
  bool fuses_beliefs() const override { return true; }
  void add_counters(WorldModelCounters& c) const override {
    c.ball_used += used_ + fused_;
    c.ball_stale_ignored += stale_ + rejected_;
  }

 private:
  void advance(Vector4& x, Matrix4& P, TimeNs from, TimeNs to) const {
    if (to <= from) return;
    predict_cv(x, P, to_seconds(to - from), p_.process_noise);
    if (walls_) bounce_state(x, P, bounds_, restitution_);
  }

  // Covariance intersection of (xa, Pa) and (xb, Pb) into (xa, Pa): P^-1 = w Pa^-1 + (1 - w) Pb^-1,
  // x = P (w Pa^-1 xa + (1 - w) Pb^-1 xb), with the w in [0, 1] of the smallest trace of P
  // (golden-section search; the trace is convex in w). False, leaving (xa, Pa), if Pb is not
  // positive definite.
  static bool intersect(Vector4& xa, Matrix4& Pa, const Vector4& xb, const Matrix4& Pb) {
    Eigen::LLT<Matrix4> la(Pa), lb(Pb);
    if (la.info() != Eigen::Success || lb.info() != Eigen::Success) return false;
    const Matrix4 Ia = la.solve(Matrix4::Identity()), Ib = lb.solve(Matrix4::Identity());
    auto trace_at = [&](double w) { return (w * Ia + (1.0 - w) * Ib).inverse().trace(); };
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = 0.0, hi = 1.0, c = hi - g * (hi - lo), d = lo + g * (hi - lo);
    double fc = trace_at(c), fd = trace_at(d);
    for (int i = 0; i < 30; ++i) {
      if (fc < fd) {
        hi = d, d = c, fd = fc, c = hi - g * (hi - lo), fc = trace_at(c);
      } else {
        lo = c, c = d, fc = fd, d = lo + g * (hi - lo), fd = trace_at(d);
      }
    }
    double w = 0.5 * (lo + hi);
    // The ends are candidates too: one estimate may hold all the information.
    if (trace_at(0.0) < trace_at(w)) w = 0.0;
    if (trace_at(1.0) < trace_at(w)) w = 1.0;
    const Matrix4 info = w * Ia + (1.0 - w) * Ib;
    const Matrix4 P = info.inverse();
    xa = P * (w * Ia * xa + (1.0 - w) * Ib * xb);
    Pa = 0.5 * (P + P.transpose());
    return true;
  }

  const SensorModel& sm_;
  BallKfParams p_;
  double observer_variance_;
  bool walls_;
  Vec2 bounds_;
  double restitution_;
  BallKf::State s_;
  std::uint64_t used_ = 0, fused_ = 0, stale_ = 0, rejected_ = 0;
};

}  // namespace

const ComponentEntry<BallTracker> kCiBall{
    "ci_kf", "Kalman filter on the own sightings (vision noise) + covariance intersection of the teammates' estimates",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> { return std::make_unique<CiBall>(c); },
    [](const EstimatorParams&, int) { return 0.0; }, ""};

}  // namespace wmsim::builtin
