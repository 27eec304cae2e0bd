#pragma once
// Pose + twist particle filter (SPEC §4.1, variants Q to T): each particle holds a pose and a
// body-frame twist. Motion perturbs the twist (white-noise acceleration) and integrates the pose
// with it exactly (twist_displacement); odometry is not used in motion but weighed as a
// measurement of the displacement the particle's twist produces over dt, beside the landmarks and
// the compass: exp(alpha ln_vision + beta ln_compass + gamma ln_odometry). The estimate is the
// weighted mean pose and mean twist; recovery draws around both.

#include <vector>

#include "core/estimator_params.hpp"
#include "core/messages.hpp"
#include "core/rng.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/particles.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

class PoseTwistPf {
 public:
  struct State {
    std::vector<double> x, y, theta;   ///< pose in the field
    std::vector<double> cos_theta, sin_theta;  ///< of each heading, kept beside it
    std::vector<double> vx, vy, omega; ///< twist, body frame
    RecoveryState recovery;
    SelfEstimate estimate;
    bool initialized = false;
  };

  PoseTwistPf(const PoseTwistPfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks, Vec2 bounds);

  // Particles around a known pose, at rest.
  void initialize(State& s, const Pose2& pose, TimeNs t, Rng& rng) const;
  void update(State& s, const SensorFrame& frame, Rng& rng);


 private:
  PoseTwistPfParams p_;
  SensorModel sensor_model_;
  const LandmarkModel* landmarks_;  ///< the map, shared
  LandmarkFrame frame_;              ///< this filter's view of the current frame
  Vec2 bounds_;
  ParticleScratch scratch_;
};

}  // namespace wmsim
