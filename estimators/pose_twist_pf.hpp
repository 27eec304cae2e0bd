#pragma once
// Pose + twist particle filter (docs/thesis.md §4.1, variants Q to T): each particle holds a pose and a
// body-frame twist. Motion perturbs the twist (white-noise acceleration) and integrates the pose
// with it exactly (twist_displacement); odometry is not used in motion but weighed as a
// measurement of the displacement the particle's twist produces over dt, beside the landmarks and
// the compass: exp(alpha ln_vision + beta ln_compass + gamma ln_odometry). The estimate is the
// weighted mean pose and mean twist; recovery draws around both.
//
// PoseTwistPfKld is the same filter with KLD-sampling (Fox 2003, as nav2 AMCL; KldParams): it
// starts with max_particles, and each update resamples particle by particle (multinomial draws,
// as nav2's pf_update_resample) into a histogram of (x, y, theta) bins until the count reaches
// the KLD bound for the bins occupied so far, clamped to [min_particles, max_particles]. Every
// array is sized for max_particles once; an update allocates nothing.

#include <cstdint>
#include <string>
#include <vector>

#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"
#include "base/rng.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/particles.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

// Fox's KLD bound (k - 1) / (2 epsilon) (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3 on the
// number of samples for k occupied bins, unrounded and unclamped; 0 for k <= 1.
double kld_sample_bound(std::size_t k, double epsilon, double z);
// The bound rounded up and clamped to [min_particles, max_particles]; min_particles for k <= 1.
std::size_t kld_particle_count(std::size_t k, const KldParams& p, double z);
// Throws InputError naming `key`.max_particles if max_particles < min_particles.
void check_kld(const KldParams& p, const std::string& key);
// The standard normal quantile of probability p in (0, 1) (to within 1e-15 by bisection on erfc).
double standard_normal_quantile(double p);

// The set of occupied histogram bins of one resampling: open addressing over a power-of-two
// table of at least twice the most bins it takes, sized once; clear() is a generation bump, so a
// resampling costs no pass over the table and no allocation.
class BinSet {
 public:
  void reserve(std::size_t max_bins);
  void clear();
  // Adds the bin; true if it was not in the set.
  bool insert(std::int64_t ix, std::int64_t iy, std::int64_t itheta);
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return keys_.size(); }

 private:
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> stamp_;  ///< a slot is taken when its stamp is the generation
  std::uint32_t generation_ = 0;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
};

class PoseTwistPf {
 public:
  struct State {
    std::vector<double> x, y, theta;           ///< pose in the field
    std::vector<double> cos_theta, sin_theta;  ///< of each heading, kept beside it
    std::vector<double> vx, vy, omega;         ///< twist, body frame
    RecoveryState recovery;
    SelfEstimate estimate;
    bool initialized = false;
  };

  // kld: adapt the particle count by KLD-sampling (PoseTwistPfKld), from p.kld.
  PoseTwistPf(const PoseTwistPfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks, Vec2 bounds,
              bool kld = false);

  // Particles around a known pose, at rest: `particles` of them, or max_particles with KLD.
  void initialize(State& s, const Pose2& pose, TimeNs t, Rng& rng) const;
  void update(State& s, const SensorFrame& frame, Rng& rng);
  // Bins the last KLD resampling occupied (0 without KLD).
  std::size_t occupied_bins() const { return bins_.size(); }

 private:
  // KLD-sampling's resampling of the n weighted particles (weights in scratch_.w); returns the
  // new count.
  std::size_t kld_resample(State& s, std::size_t n, Rng& rng);

  PoseTwistPfParams p_;
  bool kld_ = false;
  double kld_z_ = 0.0;  ///< the normal quantile of p_.kld.quantile
  BinSet bins_;
  SensorModel sensor_model_;
  const LandmarkModel* landmarks_;  ///< the map, shared
  LandmarkFrame frame_;             ///< this filter's view of the current frame
  Vec2 bounds_;
  ParticleScratch scratch_;
};

// The pose + twist particle filter with KLD-sampling.
class PoseTwistPfKld final : public PoseTwistPf {
 public:
  PoseTwistPfKld(const PoseTwistPfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks,
                 Vec2 bounds)
      : PoseTwistPf(p, sensor_model, landmarks, bounds, true) {}
};

}  // namespace wmsim
