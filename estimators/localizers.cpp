// The built-in localizers: odometry alone (naive), the pose particle filter (AMCL) and the pose +
// twist particle filter (docs/thesis.md §4.1), fixed or with KLD-sampling, and the pose + twist extended
// Kalman filter.
#include <bit>

#include "estimators/builtin_components.hpp"
#include "estimators/pose_pf.hpp"
#include "estimators/pose_twist_ekf.hpp"
#include "estimators/pose_twist_pf.hpp"

namespace wmsim::builtin {
namespace {

// Dead reckoning; its covariance is the assumed odometry noise summed over the match (docs/thesis.md §2:
// variance proportional to the motion, plus the floor), which is what it assumes of itself.
class NaiveLocalizer final : public Localizer {
 public:
  explicit NaiveLocalizer(const ComponentContext& c) : initial_(c.setup.initial_pose), sm_(c.params.sensor_model) {}
  void update(const SensorFrame& f, bool first, double dt, TimeNs start) override {
    if (first) OdometryLocalizer::initialize(state_, initial_, start);
    OdometryLocalizer::update(state_, f, dt);
    const double step = norm(f.odometry.p), turn = std::abs(f.odometry.theta);
    var_xy_ += sm_.odometry_variance_per_metre * step + sm_.odometry_variance_floor;
    var_theta_ += sm_.odometry_variance_per_radian * turn + sm_.odometry_variance_floor;
    var_v_ = dt > 0 ? 2.0 * (sm_.odometry_variance_per_metre * step + sm_.odometry_variance_floor) / (dt * dt) : 0.0;
    var_omega_ =
        dt > 0 ? 2.0 * (sm_.odometry_variance_per_radian * turn + sm_.odometry_variance_floor) / (dt * dt) : 0.0;
  }
  const SelfEstimate& estimate() const override { return state_.estimate; }
  Covariance covariance() const override {
    Covariance c;
    c.xx = c.yy = var_xy_;
    c.theta = var_theta_;
    c.vxvx = c.vyvy = var_v_;
    c.omega = var_omega_;
    return c;
  }

 private:
  Pose2 initial_;
  SensorModelParams sm_;
  OdometryLocalizer::State state_;
  double var_xy_ = 0, var_theta_ = 0, var_v_ = 0, var_omega_ = 0;
};

// A particle localizer over filter F (PosePf, PoseTwistPf or PoseTwistPfKld); with KLD-sampling
// the cloud's size changes from update to update, and both the covariance and the particles
// take the current one.
template <class F, class P>
class ParticleLocalizer final : public Localizer {
 public:
  ParticleLocalizer(const ComponentContext& c, const P& params, Rng& rng)
      : filter_(params, c.sensor_model, c.landmarks, c.robot_bounds), initial_(c.setup.initial_pose), rng_(rng) {}
  void update(const SensorFrame& f, bool first, double, TimeNs start) override {
    if (first) filter_.initialize(state_, initial_, start, rng_);
    filter_.update(state_, f, rng_);
  }
  const SelfEstimate& estimate() const override { return state_.estimate; }
  Covariance covariance() const override {
    const SelfEstimate& e = state_.estimate;
    const std::size_t n = state_.x.size();
    if constexpr (requires { state_.vx; }) {
      return cloud_covariance(n, state_.x.data(), state_.y.data(), state_.theta.data(), state_.cos_theta.data(),
                              state_.sin_theta.data(), state_.vx.data(), state_.vy.data(), state_.omega.data(), e.pose,
                              velocity_in_field(e.twist, e.pose.theta), e.twist.omega);
    } else {
      return cloud_covariance(n, state_.x.data(), state_.y.data(), state_.theta.data(), nullptr, nullptr, nullptr,
                              nullptr, nullptr, e.pose, {}, 0.0);
    }
  }
  void particles(std::vector<ParticleSample>& out) const override {
    append_cloud(ParticleSample::kSelf, state_.x, state_.y, out);
  }

 private:
  F filter_;
  typename F::State state_;
  Pose2 initial_;
  Rng& rng_;
};

// The pose + twist extended Kalman filter.
class EkfLocalizer final : public Localizer {
 public:
  explicit EkfLocalizer(const ComponentContext& c)
      : filter_(c.params.pose_twist_pf, c.sensor_model, c.landmarks, c.robot_bounds, c.params.pose_twist_ekf),
        initial_(c.setup.initial_pose) {}
  void update(const SensorFrame& f, bool first, double, TimeNs start) override {
    if (first) filter_.initialize(state_, initial_, start);
    filter_.update(state_, f);
  }
  const SelfEstimate& estimate() const override { return state_.estimate; }
  Covariance covariance() const override { return filter_.covariance(state_); }

 private:
  PoseTwistEkf filter_;
  PoseTwistEkf::State state_;
  Pose2 initial_;
};

}  // namespace

extern const BuiltinComponent<Localizer> kNaiveLocalizer{
    "naive", "odometry composed onto the start pose",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<Localizer> { return std::make_unique<NaiveLocalizer>(c); },
    [](const EstimatorParams&, int) { return 0.0; }, ""};

extern const BuiltinComponent<Localizer> kPosePfLocalizer{
    "pose_pf", "pose particle filter (AMCL) with recovery",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<Localizer> {
      return std::make_unique<ParticleLocalizer<PosePf, PosePfParams>>(c, c.params.pose_pf, rng);
    },
    [](const EstimatorParams& p, int) { return cloud_bytes(p.pose_pf.particles, 5); }, "estimators.pose_pf.particles"};

extern const BuiltinComponent<Localizer> kPoseTwistPfLocalizer{
    "pose_twist_pf", "pose + twist particle filter, odometry as a measurement of the twist",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<Localizer> {
      return std::make_unique<ParticleLocalizer<PoseTwistPf, PoseTwistPfParams>>(c, c.params.pose_twist_pf, rng);
    },
    [](const EstimatorParams& p, int) { return cloud_bytes(p.pose_twist_pf.particles, 8); },
    "estimators.pose_twist_pf.particles"};

// Memory: the cloud at max_particles (every array is sized for it once) and the bin set, a
// 64-bit key and a 32-bit stamp per slot, at least twice max_particles slots (a power of two).
extern const BuiltinComponent<Localizer> kPoseTwistPfKldLocalizer{
    "pose_twist_pf_kld", "pose + twist particle filter with KLD-sampling: the particle count adapts to the spread",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<Localizer> {
      return std::make_unique<ParticleLocalizer<PoseTwistPfKld, PoseTwistPfParams>>(c, c.params.pose_twist_pf, rng);
    },
    [](const EstimatorParams& p, int) {
      const double max = p.pose_twist_pf.kld.max_particles;
      const double slots = std::bit_ceil(static_cast<unsigned long>(std::max(2.0 * max, 2.0)));
      return cloud_bytes(max, 8) + 12.0 * slots;
    },
    "estimators.pose_twist_pf.kld.max_particles"};

// Memory: the state and its covariance live in the localizer object itself.
extern const BuiltinComponent<Localizer> kPoseTwistEkfLocalizer{
    "pose_twist_ekf", "pose + twist extended Kalman filter, gated nearest-landmark association",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<Localizer> { return std::make_unique<EkfLocalizer>(c); },
    [](const EstimatorParams&, int) { return 0.0; }, ""};

}  // namespace wmsim::builtin
