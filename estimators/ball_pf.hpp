#pragma once
// Ball particle filter (docs/thesis.md §4.2) and its optional data (docs/thesis.md §4.3, variant SB). Particles hold
// position and velocity in the field. Motion perturbs the velocity (white-noise acceleration,
// variance q dt) and integrates the position, reflecting off the walls. A sighting weighs each
// particle by the exact anisotropic vision noise of its position relative to the observer's
// estimated pose; a frame in which the observer did not see the ball weighs the particles it could
// have seen by unseen_inside_weight and the others by 1; with the measurement's occluders, a
// particle hidden behind one of them counts as one it could not have seen. Recovery as in AMCL, around the mean.

#include <vector>

#include "model/estimator_params.hpp"
#include "base/rng.hpp"
#include "wmsim/types.hpp"
#include "estimators/particles.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

class BallPf {
 public:
  struct State {
    std::vector<double> x, y, vx, vy;  ///< particles, field frame
    RecoveryState recovery;
    Vec2 position, velocity;  ///< the estimate: weighted means
    TimeNs t = 0;             ///< of the estimate
    bool initialized = false;
  };
  // One observer's look at the ball at the measurement's stamp.
  struct Measurement {
    Pose2 observer;         ///< the observer's estimated pose in the field
    bool seen = false;      ///< false: the observer looked and did not see the ball
    Vec2 ball_in_observer;  ///< the sighting, observer's frame, when seen
    // Unseen looks of an occlusion-aware filter: the robots (field frame, discs of
    // occluder_radius) that may hide the ball, so a particle behind one could not have been seen.
    std::vector<Vec2> occluders;
    double occluder_radius = 0.0;
  };

  // `bounds`: half extents the ball's centre stays within (the walls less its radius).
  BallPf(const BallPfParams& p, const SensorModel& sensor_model, Vec2 bounds);

  // Particles around a sighting.
  void initialize(State& s, const Measurement& m, TimeNs t, Rng& rng) const;
  // Motion to t (t >= s.t); the estimate is left as it was.
  void predict(State& s, TimeNs t, Rng& rng) const;
  // Starts the filter at its first sighting (an unseen measurement before that only moves s.t),
  // otherwise predicts to t and weighs; the step the lag buffer replays.
  void apply(State& s, const Measurement& m, TimeNs t, Rng& rng);

 private:
  void resample(State& s, Rng& rng);

  BallPfParams p_;
  SensorModel sensor_model_;
  Vec2 bounds_;
  double log_unseen_inside_;
  ParticleScratch scratch_;
};

}  // namespace wmsim
