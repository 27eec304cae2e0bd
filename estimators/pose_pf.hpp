#pragma once
// Pose particle filter, AMCL (docs/thesis.md §4.1, variants P): particles are poses moved by displacements
// sampled around the odometry reading; weighted by thesis algorithm III.1,
// exp(alpha ln_vision + beta ln_compass); the estimate is the weighted mean position and circular
// mean heading, its twist the difference of successive estimates over dt; low-variance resampling,
// then AMCL recovery around the mean pose.

#include <vector>

#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"
#include "base/rng.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/particles.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

class PosePf {
 public:
  struct State {
    std::vector<double> x, y, theta;           ///< particles: pose in the field
    std::vector<double> cos_theta, sin_theta;  ///< of each particle's heading, kept beside it
    RecoveryState recovery;
    SelfEstimate estimate;
    bool initialized = false;
  };

  // `bounds`: half extents the robot's centre cannot leave (the walls less the radius); particles
  // outside get zero weight.
  PosePf(const PosePfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks, Vec2 bounds);

  // Particles around a known pose.
  void initialize(State& s, const Pose2& pose, TimeNs t, Rng& rng) const;
  // One period: motion from the frame's odometry over dt = frame.t - s.estimate.t, then weighting
  // and resampling.
  void update(State& s, const SensorFrame& frame, Rng& rng);

 private:
  PosePfParams p_;
  SensorModel sensor_model_;
  const LandmarkModel* landmarks_;  ///< the map, shared
  LandmarkFrame frame_;             ///< this filter's view of the current frame
  Vec2 bounds_;
  ParticleScratch scratch_;
};

}  // namespace wmsim
