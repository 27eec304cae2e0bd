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
#include "estimators/builtin_components.hpp"

namespace wmsim::builtin {
namespace {

using Vector4 = BallKf::Vector4;
using Matrix4 = BallKf::Matrix4;

class CiBall final : public BallTracker {
 public:
  explicit CiBall(const ComponentContext& c)
      : sm_(c.sensor_model), kf_(c.params.ball_kf, c.walls()), observer_variance_(c.params.ball_kf.observer_variance) {}

  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    if (s_.initialized && t < s_.t) {  // older than what a teammate's estimate brought: its information is in there
      ++stale_;
      return;
    }
    kf_.apply_vision(s_, vision_sighting(sm_, observer, ball_in_observer, observer_variance_), t);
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
    BallKf::State other;
    other.x = xb, other.P = Pb, other.t = b.t, other.initialized = true;
    const TimeNs t = std::max(s_.t, b.t);
    kf_.predict(other, t);
    kf_.predict(s_, t);
    xb = other.x, Pb = other.P;
    if (intersect(s_.x, s_.P, xb, Pb))
      ++fused_;
    else
      ++rejected_;
  }

  ObjectEstimate estimate(bool cov) const override { return from_kf(s_, cov); }
  bool full_covariance(std::array<double, 16>& P) const override { return kf_covariance(s_, P); }
  double process_noise() const override { return kf_.params().process_noise; }
  bool fuses_beliefs() const override { return true; }
  void add_counters(Counters& c) const override {
    add_count(c, "ball_used", used_ + fused_);
    add_count(c, "ball_stale_ignored", stale_ + rejected_);
  }

 private:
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
  BallKf kf_;
  double observer_variance_;
  BallKf::State s_;
  std::uint64_t used_ = 0, fused_ = 0, stale_ = 0, rejected_ = 0;
};

}  // namespace

extern const BuiltinComponent<BallTracker> kCiBall{
    "ci_kf", "Kalman filter on the own sightings (vision noise) + covariance intersection of the teammates' estimates",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<BallTracker> { return std::make_unique<CiBall>(c); },
    [](const EstimatorParams&, int) { return 0.0; }, ""};

}  // namespace wmsim::builtin
