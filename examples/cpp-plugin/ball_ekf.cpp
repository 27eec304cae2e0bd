// A world-model plugin: variant EKF is the built-in variant T for the robot itself and its
// teammates, with its own ball filter: an extended Kalman filter whose measurement noise is the
// vision's anisotropic, distance-dependent noise rotated into the field frame (the sensor model
// the scenario's estimators.sensor_model states), fed by the own sightings and the teammates'.
#include <Eigen/Dense>

#include <cmath>
#include <memory>

#include <wmsim/world_model.hpp>

#include "estimators/world_model.hpp"  // the built-in world models, to reuse T's localization

namespace {

using namespace wmsim;
using Vector4 = Eigen::Matrix<double, 4, 1>;
using Matrix4 = Eigen::Matrix<double, 4, 4>;

class BallEkf final : public WorldModelInterface {
 public:
  explicit BallEkf(const WorldModelContext& c)
      : sensor_(c.params.sensor_model), q_(c.params.ball_kf.process_noise), inner_(make_inner(c)) {}

  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) override {
    inner_->on_sensor_frame(frame, broadcast);
    Report own;
    inner_->report(frame.t, own);  // the own pose at the frame's time
    if (frame.ball_seen) update(frame.t, own.self.pose, frame.ball);
  }

  void on_message(const TeammateMessage& m) override {
    inner_->on_message(m);
    if (m.ball_seen) update(m.stamp, m.pose, m.ball);
  }

  void report(TimeNs now, Report& out) override {
    inner_->report(now, out);  // self and teammates as variant T has them
    out.ball = {};
    if (!initialized_) return;
    // Constant velocity to the report time, with the covariance grown as the motion model says.
    Vector4 x = x_;
    Matrix4 P = P_;
    if (now > t_) predict(x, P, to_seconds(now - t_));
    out.ball.valid = true;
    out.ball.data_t = t_;
    out.ball.pose.p = {x(0), x(1)};
    out.ball.velocity_in_field = {x(2), x(3)};
    out.ball.has_covariance = true;
    out.ball.covariance.xx = P(0, 0);
    out.ball.covariance.xy = P(0, 1);
    out.ball.covariance.yy = P(1, 1);
    out.ball.covariance.vxvx = P(2, 2);
    out.ball.covariance.vxvy = P(2, 3);
    out.ball.covariance.vyvy = P(3, 3);
  }

  void particles(std::vector<ParticleSample>& out) const override {
    inner_->particles(out);
    std::erase_if(out, [](const ParticleSample& p) { return p.filter == ParticleSample::kBall; });
  }

 private:
  static std::unique_ptr<WorldModelInterface> make_inner(const WorldModelContext& c) {
    EstimatorParams p = c.params;
    p.variant = "T";
    return make_world_model(p, c.setup);
  }

  // White-noise acceleration of intensity q (m^2/s^3) over dt.
  void predict(Vector4& x, Matrix4& P, double dt) const {
    Matrix4 F = Matrix4::Identity();
    F(0, 2) = F(1, 3) = dt;
    Matrix4 Q = Matrix4::Zero();
    const double a = q_ * dt * dt * dt / 3.0, b = q_ * dt * dt / 2.0, c = q_ * dt;
    Q(0, 0) = Q(1, 1) = a;
    Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = b;
    Q(2, 2) = Q(3, 3) = c;
    x = F * x;
    P = F * P * F.transpose() + Q;
  }

  // A sighting at t by an observer at `observer` (field frame), the ball at `b` in its frame.
  void update(TimeNs t, const Pose2& observer, Vec2 b) {
    const double d = std::hypot(b.x, b.y);
    const double phi = observer.theta + std::atan2(b.y, b.x);  // line of sight in the field
    const double va = sensor_.vision_variance_along * d + sensor_.vision_variance_floor;
    const double vc = sensor_.vision_variance_across * d + sensor_.vision_variance_floor;
    const double c = std::cos(phi), s = std::sin(phi);
    Eigen::Matrix2d R;
    R << c * c * va + s * s * vc, c * s * (va - vc), c * s * (va - vc), s * s * va + c * c * vc;
    const Vec2 z = to_parent(observer, b);
    if (!initialized_) {
      x_ << z.x, z.y, 0.0, 0.0;
      P_ = Matrix4::Identity();
      P_.topLeftCorner<2, 2>() = R;
      t_ = t;
      initialized_ = true;
      return;
    }
    if (t < t_) return;  // older than the estimate: this simple filter does not go back in time
    predict(x_, P_, to_seconds(t - t_));
    t_ = t;
    const Eigen::Vector2d innovation(z.x - x_(0), z.y - x_(1));
    const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
    const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
    x_ += K * innovation;
    P_ -= K * P_.topRows<2>();
    P_ = 0.5 * (P_ + P_.transpose());
  }

  SensorModelParams sensor_;
  double q_;
  std::unique_ptr<WorldModelInterface> inner_;
  Vector4 x_ = Vector4::Zero();
  Matrix4 P_ = Matrix4::Identity();
  TimeNs t_ = 0;
  bool initialized_ = false;
};

void register_models(PluginRegistry& registry) {
  registry.add_world_model({"EKF", "T with a ball EKF under the anisotropic vision noise",
                            [](const WorldModelContext& c) { return std::make_unique<BallEkf>(c); }});
}

}  // namespace

WMSIM_PLUGIN(register_models)
