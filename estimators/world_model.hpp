#pragma once
// The world model of one robot (SPEC §4): its own localization, the ball, and its teammates, from
// its own sensor frames and its teammates' messages; reported every period, time-compensated to
// the report time where its variant does it. A variant (SPEC §5) is a preset of components, and
// EstimatorParams may override single components and every filter parameter.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/estimator_params.hpp"
#include "core/geometry.hpp"
#include "core/messages.hpp"
#include "core/time.hpp"

namespace wmsim {

// What a robot knows before the match.
struct WorldModelSetup {
  RobotId self = 0;
  int n_robots = 1;
  std::vector<Vec2> landmarks;         ///< the map, field frame, m
  Pose2 initial_pose;                  ///< own start pose, field frame
  double robot_radius = 0.25;          ///< m
  double ball_radius = 0.11;           ///< m
  double period_s = 0.03;              ///< s between sensor frames
  Vec2 field_half_extent_walls{5.5, 4.0};  ///< m, half the walled area along x and y
  std::uint64_t seed = 1;              ///< master seed: the filters' streams derive from it
};

// One tracked object as reported.
struct ObjectEstimate {
  Pose2 pose;               ///< field frame; the ball's theta is 0
  Vec2 velocity_in_field;   ///< m/s
  double omega = 0.0;       ///< rad/s; 0 for the ball
  TimeNs data_t = 0;        ///< stamp of the newest data behind the estimate
  bool valid = false;       ///< false until there is any data
};

struct Report {
  ObjectEstimate self;
  std::vector<ObjectEstimate> teammates;  ///< indexed by RobotId; the own slot is not valid
  ObjectEstimate ball;
};

// The components of a world model, by their registered names (estimators/components.hpp).
struct Components {
  std::string localization;
  std::string ball;
  std::string teammates;
  bool time_compensation = true;

  friend bool operator==(const Components&, const Components&) = default;
};

// The preset of a variant (core/variants.hpp); InputError naming estimators.variant and the
// variants there are for any other name.
Components make_components(std::string_view variant);
// The preset of params.variant with params' component overrides applied; InputError naming the
// key, the bad value and the registered names for a component that is not registered.
Components resolve_components(const EstimatorParams& params);

// What one robot's world model allocates, by the keys that set it, for the run's memory estimate:
// every particle array with its resampling scratch, and every out-of-sequence history slot
// (which holds a whole cloud). An upper bound of the steady state, in bytes; the keys read as
// "estimators.teammate_pf.particles" etc.
struct MemoryCost {
  std::string keys;  ///< the scenario keys whose values drive the cost
  double bytes = 0;
};
std::vector<MemoryCost> world_model_memory(const EstimatorParams& params, int n_robots);

// Throws InputError naming the key (path + ".pose_pf.particles", ...), the bad value and what is
// allowed, for anything the world model cannot run with.
void validate(const EstimatorParams& params, std::string_view path = "estimators");

struct WorldModelCounters {
  std::uint64_t frames = 0;
  std::uint64_t messages = 0;
  std::uint64_t messages_ignored = 0;        ///< from itself or an unknown sender
  std::uint64_t ball_used = 0;               ///< ball data taken in by the ball estimator
  std::uint64_t ball_stale_ignored = 0;      ///< basic filters: ball data not newer than that held
  std::uint64_t ball_late_inserted = 0;      ///< OOSM: inserted before newer data (or merged)
  std::uint64_t ball_late_dropped = 0;       ///< OOSM: older than the history
  std::uint64_t ball_replayed = 0;           ///< OOSM: stored measurements re-applied
  std::uint64_t teammate_stale_ignored = 0;  ///< raw: a message not newer than the one held
  std::uint64_t teammate_late_inserted = 0;  ///< vision-corrected: as for the ball
  std::uint64_t teammate_late_dropped = 0;
  std::uint64_t teammate_replayed = 0;
  std::uint64_t sightings_assigned = 0;      ///< teammate sightings given to an identity
  std::uint64_t sightings_unassigned = 0;    ///< beyond the gate, surplus, or nobody to give them to
};

// One particle of one of the world model's particle clouds, for recording (particles.csv).
struct ParticleSample {
  static constexpr int kSelf = -1;  ///< `filter` of the own localization's particles
  static constexpr int kBall = -2;  ///< `filter` of the ball's
  int filter = kSelf;  ///< kSelf, kBall, or the RobotId of the teammate the cloud tracks
  double x = 0.0, y = 0.0;  ///< field frame, m
  double weight = 0.0;      ///< normalized within its cloud (the clouds sum to one each)
};

class WorldModel {
 public:
  // Validates params (InputError) and the setup (InputError for n_robots < 1, self out of range,
  // a period or radius that is not positive).
  WorldModel(const EstimatorParams& params, const WorldModelSetup& setup);
  ~WorldModel();
  WorldModel(WorldModel&&) noexcept;
  WorldModel& operator=(WorldModel&&) noexcept;

  // Own sensor data (frame.robot == self, stamps strictly increasing; std::logic_error otherwise):
  // localize, track the ball, correct teammates; fills `broadcast` with the own pose and twist and
  // the ball sighting, stamped frame.t.
  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast);
  // A teammate's message, whenever it arrives.
  void on_message(const TeammateMessage& message);
  // Every object's estimate at `now` (time-compensated where the variant does it). `out` keeps
  // its capacity between calls.
  void report(TimeNs now, Report& out) const;

  // Replaces `out` (keeping its capacity) by the current particles of every particle filter of
  // the variant: the own localization (pose PF or pose + twist PF), the ball (PF or OOSM-PF: the
  // cloud after the newest measurement) and each teammate's vision-corrected PF, in that order,
  // each only once it has started. Filters resample at every update, so the stored particles
  // are equally weighted: weight 1 / n. Components that are not particle filters (odometry,
  // raw, Kalman) contribute nothing, so the naive variant O gives an empty list.
  void particles(std::vector<ParticleSample>& out) const;

  WorldModelCounters counters() const;
  RobotId self() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmsim
