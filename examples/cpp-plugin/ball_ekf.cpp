// A component plugin: one ball tracker, ekf_ball, and the variant EKF that composes it with the
// built-in localization and teammate tracking of variant T. The whole plugin is this file; it
// includes only wmsim's public headers and links nothing of wmsim.
//
// ekf_ball is a Kalman filter on (x, vx, y, vy) in the field frame whose measurement noise is the
// vision's anisotropic, distance-dependent noise (the estimators' assumed sensor model, scenario
// key estimators.sensor_model) rotated into the field, fed by the own sightings and the teammates'.
// Data older than its estimate is ignored and counted. wmsim predicts its estimate to the report
// time with process_noise() and full_covariance(), as it does for the built-in trackers.
#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <memory>

#include <wmsim/world_model.hpp>

namespace {

using namespace wmsim;
using Vector4 = Eigen::Matrix<double, 4, 1>;
using Matrix4 = Eigen::Matrix<double, 4, 4>;

class EkfBall final : public BallTracker {
 public:
  explicit EkfBall(const ComponentSetup& c)
      : sensor_(c.sensor_model),
        q_(param_number(c.params, "process_noise", 0.16)),
        observer_variance_(param_number(c.params, "observer_variance", 0.003)) {}

  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball_in_observer) override {
    if (!seen) return;
    if (initialized_ && t < t_) {  // older than the estimate: this filter does not go back in time
      ++late_ignored_;
      return;
    }
    update(t, observer, ball_in_observer);
  }

  ObjectEstimate estimate(bool with_covariance) const override {
    ObjectEstimate e;
    if (!initialized_) return e;
    e.valid = true;
    e.data_t = t_;
    e.pose.p = {x_(0), x_(2)};
    e.velocity_in_field = {x_(1), x_(3)};
    e.has_covariance = with_covariance;
    e.covariance.xx = P_(0, 0);
    e.covariance.xy = P_(0, 2);
    e.covariance.yy = P_(2, 2);
    e.covariance.vxvx = P_(1, 1);
    e.covariance.vxvy = P_(1, 3);
    e.covariance.vyvy = P_(3, 3);
    return e;
  }
  bool full_covariance(std::array<double, 16>& P) const override {
    if (!initialized_) return false;
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(P.data()) = P_;
    return true;
  }
  double process_noise() const override { return q_; }
  void add_counters(Counters& c) const override {
    add_count(c, "ball_used", used_);
    add_count(c, "ekf_ball_late_ignored", late_ignored_);
  }

 private:
  // White-noise acceleration of intensity q ((m/s)^2/s) over dt.
  void predict(double dt) {
    Matrix4 F = Matrix4::Identity();
    F(0, 1) = F(2, 3) = dt;
    const double a = q_ * dt * dt * dt / 3.0, b = q_ * dt * dt / 2.0, c = q_ * dt;
    Matrix4 Q = Matrix4::Zero();
    Q(0, 0) = Q(2, 2) = a;
    Q(0, 1) = Q(1, 0) = Q(2, 3) = Q(3, 2) = b;
    Q(1, 1) = Q(3, 3) = c;
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + Q;
  }

  // A sighting at t by an observer at `observer` (field frame), the ball at `b` in its frame.
  void update(TimeNs t, const Pose2& observer, Vec2 b) {
    const double d = std::hypot(b.x, b.y);
    const double phi = observer.theta + std::atan2(b.y, b.x);  // line of sight in the field
    const double va = sensor_.vision_variance_along * d + sensor_.vision_variance_floor + observer_variance_;
    const double vc = sensor_.vision_variance_across * d + sensor_.vision_variance_floor + observer_variance_;
    const double c = std::cos(phi), s = std::sin(phi);
    Eigen::Matrix2d R;
    R << c * c * va + s * s * vc, c * s * (va - vc), c * s * (va - vc), s * s * va + c * c * vc;
    const Vec2 z = to_parent(observer, b);
    ++used_;
    if (!initialized_) {
      x_ << z.x, 0.0, z.y, 0.0;
      P_ = Matrix4::Identity();
      P_(0, 0) = R(0, 0), P_(0, 2) = P_(2, 0) = R(0, 1), P_(2, 2) = R(1, 1);
      t_ = t;
      initialized_ = true;
      return;
    }
    predict(to_seconds(t - t_));
    t_ = t;
    Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
    H(0, 0) = H(1, 2) = 1.0;
    const Eigen::Vector2d innovation(z.x - x_(0), z.y - x_(2));
    const Eigen::Matrix2d S = H * P_ * H.transpose() + R;
    const Eigen::Matrix<double, 4, 2> K = P_ * H.transpose() * S.inverse();
    x_ += K * innovation;
    const Matrix4 I_KH = Matrix4::Identity() - K * H;
    P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();  // Joseph form: stays symmetric PSD
  }

  AssumedSensorModel sensor_;
  double q_, observer_variance_;
  Vector4 x_ = Vector4::Zero();
  Matrix4 P_ = Matrix4::Identity();
  TimeNs t_ = 0;
  bool initialized_ = false;
  std::uint64_t used_ = 0, late_ignored_ = 0;
};

void register_plugin(PluginRegistry& registry) {
  // The component: estimators.ball: ekf_ball in any variant, or the variant below.
  registry.add(BallTrackerRegistration{"ekf_ball",
                                       "Kalman filter under the anisotropic vision noise, late data ignored",
                                       [](const ComponentSetup& c) { return std::make_unique<EkfBall>(c); },
                                       [](const PluginParams& p) {  // plugins.ekf_ball: its own parameters
                                         param_keys(p, {"process_noise", "observer_variance"});
                                         param_number(p, "process_noise", 0.16, 0.0, 100.0);
                                         param_number(p, "observer_variance", 0.003, 0.0, 1.0);
                                       }});
  // The variant line: T with this ball tracker.
  registry.add(VariantRegistration{"EKF", "T with the ball tracker ekf_ball", "T", "", "ekf_ball"});
}

}  // namespace

WMSIM_PLUGIN(register_plugin)
