#pragma once
// Vision-corrected teammate filter (docs/thesis.md §4.4, variant T): pose + twist particles moved as in the
// pose + twist localization (white-noise acceleration of the body twist, exact twist integration),
// weighed by two kinds of measurement: the teammate's broadcast pose and twist (compared directly,
// with the broadcast sigmas), and own sightings of it (its position relative to the observer's
// estimated pose, with the vision noise). Meant to run inside a LagBuffer, since broadcasts arrive
// late. It starts at the first broadcast; sightings before that are ignored.

#include <cstdint>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/rng.hpp"
#include "wmsim/types.hpp"
#include "estimators/particles.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

class TeammatePf {
 public:
  struct State {
    std::vector<double> x, y, theta, vx, vy, omega;  ///< pose in the field, body-frame twist
    std::vector<double> cos_theta, sin_theta;        ///< of each heading, kept beside it
    RecoveryState recovery;
    Pose2 pose;  ///< the estimate: weighted means
    Twist2 twist;
    TimeNs t = 0;
    bool initialized = false;
  };
  struct Measurement {
    enum class Kind : std::uint8_t { broadcast, sighting };
    Kind kind = Kind::broadcast;
    Pose2 pose;        ///< broadcast: the teammate's pose; sighting: the observer's estimated pose
    Twist2 twist;      ///< broadcast: the teammate's twist
    Vec2 in_observer;  ///< sighting: the teammate's position in the observer's frame
  };

  // `bounds`: half extents the robot's centre stays within.
  TeammatePf(const TeammatePfParams& p, const SensorModel& sensor_model, Vec2 bounds);

  // Particles around a broadcast.
  void initialize(State& s, const Pose2& pose, const Twist2& twist, TimeNs t, Rng& rng) const;
  // Motion to t (t >= s.t); the estimate is left as it was.
  void predict(State& s, TimeNs t, Rng& rng) const;
  void apply(State& s, const Measurement& m, TimeNs t, Rng& rng);

 private:
  TeammatePfParams p_;
  SensorModel sensor_model_;
  Vec2 bounds_;
  ParticleScratch scratch_;
};

}  // namespace wmsim
