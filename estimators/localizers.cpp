// The built-in localizers: odometry alone (naive), the pose particle filter (AMCL) and the pose +
// twist particle filter (SPEC §4.1).
#include "estimators/builtin_components.hpp"
#include "estimators/pose_pf.hpp"
#include "estimators/pose_twist_pf.hpp"

namespace wmsim::builtin {
namespace {

class NaiveLocalizer final : public Localizer {
 public:
  explicit NaiveLocalizer(const ComponentContext& c) : initial_(c.setup.initial_pose) {}
  void update(const SensorFrame& f, bool first, double dt, TimeNs start) override {
    if (first) OdometryLocalizer::initialize(state_, initial_, start);
    OdometryLocalizer::update(state_, f, dt);
  }
  const SelfEstimate& estimate() const override { return state_.estimate; }

 private:
  Pose2 initial_;
  OdometryLocalizer::State state_;
};

// A particle localizer over filter F (PosePf or PoseTwistPf).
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
  void particles(std::vector<ParticleSample>& out) const override {
    append_cloud(ParticleSample::kSelf, state_.x, state_.y, out);
  }

 private:
  F filter_;
  typename F::State state_;
  Pose2 initial_;
  Rng& rng_;
};

}  // namespace

const ComponentEntry<Localizer> kNaiveLocalizer{
    "naive", "odometry composed onto the start pose",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<Localizer> { return std::make_unique<NaiveLocalizer>(c); },
    [](const EstimatorParams&, int) { return 0.0; }, ""};

const ComponentEntry<Localizer> kPosePfLocalizer{
    "pose_pf", "pose particle filter (AMCL) with recovery",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<Localizer> {
      return std::make_unique<ParticleLocalizer<PosePf, PosePfParams>>(c, c.params.pose_pf, rng);
    },
    [](const EstimatorParams& p, int) { return cloud_bytes(p.pose_pf.particles, 5); }, "estimators.pose_pf.particles"};

const ComponentEntry<Localizer> kPoseTwistPfLocalizer{
    "pose_twist_pf", "pose + twist particle filter, odometry as a measurement of the twist",
    [](const ComponentContext& c, Rng& rng) -> std::unique_ptr<Localizer> {
      return std::make_unique<ParticleLocalizer<PoseTwistPf, PoseTwistPfParams>>(c, c.params.pose_twist_pf, rng);
    },
    [](const EstimatorParams& p, int) { return cloud_bytes(p.pose_twist_pf.particles, 8); },
    "estimators.pose_twist_pf.particles"};

}  // namespace wmsim::builtin
