#pragma once
// wmsim's world-model interface: what one robot's world model is given and what it answers.
// The ten thesis variants are built on it (estimators/world_model.hpp) and so is every plugin
// (docs/plugins.md): a C++ shared library loaded with --plugin PATH.so registers its world models
// here, and they become variant names like the built-in ones.
//
// Frames and units: the field frame is the scenario's (origin at the centre spot, x along the
// length, angles counter-clockwise from x); a robot frame has its origin at the robot's centre,
// x forward. Lengths in m, angles in rad, velocities in m/s and rad/s, times as integer
// nanoseconds of simulated time (base/time.hpp). Names say their frame: *_in_field,
// *_in_robot, *_in_observer.
//
// A world model is called, for its robot, in this order within each period of setup.period_s:
// the messages that arrived since the previous period (on_message, in arrival order), then the
// own sensor frame (on_sensor_frame, which fills the broadcast), then report(). Calls come from one
// thread. The world model must be deterministic given setup.seed: draw only from random streams
// seeded from it.

#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <string>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "model/messages.hpp"
#include "base/time.hpp"

namespace wmsim {

// Raised when the interface changes incompatibly; a plugin built against another version is
// refused when it is loaded.
inline constexpr int kWorldModelInterfaceVersion = 4;

// What a robot knows before the match.
struct WorldModelSetup {
  RobotId self = 0;
  int n_robots = 1;
  std::vector<std::string> team_names;     ///< indexed by RobotId (empty when built in code)
  std::vector<Vec2> landmarks;             ///< the map, field frame, m
  Pose2 initial_pose;                      ///< own start pose, field frame
  double robot_radius = 0.25;              ///< m
  double ball_radius = 0.11;               ///< m
  double period_s = 0.03;                  ///< s between sensor frames
  Vec2 field_half_extent_lines{4.5, 3.0};  ///< m, half the field inside its lines along x and y
  Vec2 field_half_extent_walls{5.5, 4.0};  ///< m, half the walled area along x and y
  std::uint64_t seed = 1;                  ///< master seed: the model's random streams derive from it
};

// An estimate's covariance (field frame): position, heading, velocity, yaw rate. Only the blocks
// the estimate has are meaningful (a ball has no heading).
struct Covariance {
  double xx = 0, xy = 0, yy = 0;        ///< m^2
  double theta = 0;                     ///< rad^2
  double vxvx = 0, vxvy = 0, vyvy = 0;  ///< (m/s)^2
  double omega = 0;                     ///< (rad/s)^2
};

// One tracked object as reported.
struct ObjectEstimate {
  Pose2 pose;              ///< field frame; the ball's theta is 0
  Vec2 velocity_in_field;  ///< m/s
  double omega = 0.0;      ///< rad/s; 0 for the ball
  TimeNs data_t = 0;       ///< stamp of the newest data behind the estimate
  bool valid = false;      ///< false until there is any data
  bool has_covariance = false;
  Covariance covariance;  ///< when has_covariance
};

// One tracked opponent: its track id, the same while the track lives and never reused by the
// tracker, and its estimate (position and velocity with their covariance; no heading: theta 0).
struct OpponentTrack {
  std::uint64_t id = 0;
  ObjectEstimate estimate;
};

struct Report {
  ObjectEstimate self;
  std::vector<ObjectEstimate> teammates;  ///< indexed by RobotId; the own slot is not valid
  ObjectEstimate ball;
  std::vector<OpponentTrack> opponents;  ///< the opponents as a set: every track the model reports
  // Set by wmsim before report(): false when nothing uses the covariances, so a model may skip
  // computing them. Every run scores them (consistency.csv), so wmsim sets it true; a caller of
  // its own (a benchmark) may not.
  bool want_covariance = true;
};

// One particle of one of the world model's particle clouds, for recording (particles.csv) and the
// replay.
struct ParticleSample {
  static constexpr int kSelf = -1;  ///< `filter` of the own localization's particles
  static constexpr int kBall = -2;  ///< `filter` of the ball's
  int filter = kSelf;               ///< kSelf, kBall, or the RobotId of the teammate the cloud tracks
  double x = 0.0, y = 0.0;          ///< field frame, m
  double weight = 0.0;              ///< normalized within its cloud (the clouds sum to one each)
};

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
  std::uint64_t sightings_assigned = 0;     ///< teammate sightings given to an identity
  std::uint64_t sightings_unassigned = 0;   ///< beyond the gate, surplus, or nobody to give them to
  std::uint64_t opponent_sightings = 0;     ///< opponent sightings taken in (own and teammates')
  std::uint64_t opponent_late = 0;          ///< of those, older than the track they updated (retrodicted)
  std::uint64_t opponent_late_dropped = 0;  ///< older than the tracker's lag limit
  std::uint64_t opponent_tracks_born = 0;   ///< tentative tracks started
  std::uint64_t opponent_tracks_confirmed = 0;
};

// One robot's world model.
class WorldModelInterface {
 public:
  virtual ~WorldModelInterface() = default;

  // The own sensor frame (frame.robot == setup.self, stamps strictly increasing): odometry in the
  // robot frame of the previous period, the compass, and the unlabeled, shuffled vision
  // detections in the robot frame. Fills `broadcast` (sender and stamp are set by wmsim: the
  // model fills pose, twist, the ball sighting and, if it likes, the payload).
  virtual void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) = 0;
  // A teammate's broadcast, when the network delivers it (late, out of order, or never).
  virtual void on_message(const TeammateMessage& message) = 0;
  // Every object's estimate at `now`: the own pose and twist, each teammate's (out.teammates has
  // one slot per robot; the own slot stays invalid) and the ball's, each with an optional
  // covariance.
  virtual void report(TimeNs now, Report& out) = 0;
  // The particles of its particle clouds, if any (record level particles and the replay).
  virtual void particles(std::vector<ParticleSample>& out) const { out.clear(); }
  virtual WorldModelCounters counters() const { return {}; }
};

// The opponents' tracker of the built-in world models, a component of their registry
// (estimators.opponents names it): it keeps the opponents as a set of tracks from unlabeled
// sightings of robots in the other team's colour, the own and the teammates'. A plugin may bring
// its own (PluginRegistry::add_opponent_tracker); a plugin's whole world model reports its
// opponents in Report::opponents itself.
class OpponentTracker {
 public:
  virtual ~OpponentTracker() = default;
  // One look by one observer at time t: its estimated pose (field frame) and the opponents it saw
  // (its robot frame; possibly none: a look that saw nothing is evidence too). `own`: the robot's
  // own look, stamps increasing; otherwise a teammate's, which may be late and out of order.
  virtual void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings_in_observer, bool own) = 0;
  // The tracks to report at `now`: predicted from their data time to now if `predict`, with their
  // covariances if `with_covariance`. `out` keeps its capacity between calls.
  virtual void report(TimeNs now, bool predict, bool with_covariance, std::vector<OpponentTrack>& out) const = 0;
  virtual void add_counters(WorldModelCounters&) const {}
};

// A plugin's check of its own parameters (the scenario's plugins.NAME section, a key -> YAML text
// map, PluginParams of model/estimator_params.hpp), called before any run starts: it throws
// PluginParamError for a value it refuses, which wmsim reports as bad input (exit 2) naming the
// file, line and column where the value was given, the value and the plugin's reason.
class PluginParamError : public std::runtime_error {
 public:
  PluginParamError(std::string key, const std::string& why) : std::runtime_error(why), key_(std::move(key)) {}
  const std::string& key() const { return key_; }  ///< the refused key of the section

 private:
  std::string key_;
};
using PluginParamCheck = std::function<void(const PluginParams&)>;

// The number under `key` of a plugin's section, or `fallback` when the section has none;
// PluginParamError when the value is not a finite number or lies outside [lo, hi].
inline double param_number(const PluginParams& params, const std::string& key, double fallback,
                           double lo = -1.7976931348623157e308, double hi = 1.7976931348623157e308) {
  const auto it = params.find(key);
  if (it == params.end()) return fallback;
  // The whole text, read as the scenario's numbers are (from_chars: no locale, no leading '+').
  const std::string& text = it->second;
  double x = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !(x == x) || x - x != 0) {
    throw PluginParamError(key, key + " must be a number");
  }
  if (x < lo || x > hi) {
    char range[80];
    std::snprintf(range, sizeof range, " must be from %g to %g", lo, hi);
    throw PluginParamError(key, key + range);
  }
  return x;
}

// Refuses every key of `params` that `known` does not list.
inline void param_keys(const PluginParams& params, std::initializer_list<const char*> known) {
  for (const auto& [key, value] : params) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok |= key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) throw PluginParamError(key, "unknown parameter " + key + "; allowed: " + (list.empty() ? "none" : list));
  }
}

// What an opponent tracker is made from: the robot's setup and the scenario's estimators.*; its
// own parameters, if a plugin's, are params.plugin_params_of(its name).
struct OpponentTrackerContext {
  const WorldModelSetup& setup;
  const EstimatorParams& params;
};

using OpponentTrackerFactory = std::function<std::unique_ptr<OpponentTracker>(const OpponentTrackerContext&)>;

// An opponent tracker offered under a name for estimators.opponents (letters, digits or '_').
struct OpponentTrackerRegistration {
  std::string name;
  std::string description;  ///< one line
  OpponentTrackerFactory make;
  // The check of its plugins.NAME section; empty: it takes no parameters (a section is refused).
  PluginParamCheck check_params = {};
};

// What a world model is made from: the robot's setup, the scenario's estimators.* parameters
// (the assumed sensor model among them), and the variant name it was asked for.
struct WorldModelContext {
  const WorldModelSetup& setup;
  const EstimatorParams& params;
  const std::string& variant;
  // The plugin's own parameters: the scenario's plugins.VARIANT section (empty without one),
  // already accepted by the registration's check_params.
  const PluginParams& plugin_params() const { return params.plugin_params_of(variant); }
};

using WorldModelFactory = std::function<std::unique_ptr<WorldModelInterface>(const WorldModelContext&)>;

// A world model offered under a variant name (letters, digits or '_', at most 32).
struct WorldModelRegistration {
  std::string name;
  std::string description;  ///< one line, for `wmsim variants`
  WorldModelFactory make;
  // The check of its plugins.NAME section; empty: it takes no parameters (a section is refused).
  PluginParamCheck check_params = {};
};

// What a plugin's entry point registers its world models with.
class PluginRegistry {
 public:
  virtual ~PluginRegistry() = default;
  virtual void add_world_model(WorldModelRegistration registration) = 0;
  virtual void add_opponent_tracker(OpponentTrackerRegistration registration) = 0;
};

}  // namespace wmsim

// A plugin defines both entry points, most simply with WMSIM_PLUGIN(fn), fn being
// void fn(wmsim::PluginRegistry&).
extern "C" {
using wmsim_plugin_version_fn = int (*)();
using wmsim_plugin_register_fn = void (*)(wmsim::PluginRegistry*);
}

#define WMSIM_PLUGIN(register_function)                                                                    \
  extern "C" __attribute__((visibility("default"))) int wmsim_plugin_interface_version() {                 \
    return wmsim::kWorldModelInterfaceVersion;                                                             \
  }                                                                                                        \
  extern "C" __attribute__((visibility("default"))) void wmsim_plugin_register(wmsim::PluginRegistry* r) { \
    register_function(*r);                                                                                 \
  }
