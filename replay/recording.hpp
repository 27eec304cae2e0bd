#pragma once
// A recorded run as the replay reads it (DESIGN.md "Files of a run"): truth.csv is required;
// estimates.csv, sensors.csv, messages.csv and particles.csv are drawn when present. Every table is
// checked on loading; problems are InputErrors naming the file, the line and the bad cell.
//
// Objects are numbered like the scenario: robots 0 .. n-1 in team order, then the ball (n). The
// opponents (scenario.opponents, none in the thesis world) are not objects: their truth and each
// observer's opponent tracks are held apart (Recording::opponent_truth, opponent_tracks), so that
// everything indexed by object reads as it does for a run without opponents.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/geometry.hpp"
#include "base/reflect.hpp"
#include "model/params.hpp"

namespace wmsim::replay {

// Poses of one object over time, sorted by time.
class PoseTrack {
 public:
  struct Sample {
    double t;
    Pose2 pose;
  };
  void add(double t, Pose2 pose) { samples_.push_back({t, pose}); }
  void sort();  // stable, by time
  bool empty() const { return samples_.empty(); }
  double t_first() const { return samples_.front().t; }
  double t_last() const { return samples_.back().t; }
  std::size_t size() const { return samples_.size(); }
  const std::vector<Sample>& samples() const { return samples_; }

  // The pose at t, linear between the samples around it (the heading along the shorter way).
  // Outside the samples: false, unless t lies within `hold_s` of them, where the nearest one holds.
  bool at(double t, double hold_s, Pose2* pose) const;

 private:
  std::vector<Sample> samples_;
};

// Position covariances of one estimated object over time (estimates.csv's cov_xx, cov_xy, cov_yy),
// sorted by time; the replay draws them as 2-sigma ellipses.
class CovarianceTrack {
 public:
  struct Sample {
    double t;
    double xx, xy, yy;  ///< m^2, field frame
  };
  void add(const Sample& s) { samples_.push_back(s); }
  void sort();
  bool empty() const { return samples_.empty(); }
  const std::vector<Sample>& samples() const { return samples_; }
  // The latest sample at or before t, no older than max_age_s.
  const Sample* at(double t, double max_age_s) const;

 private:
  std::vector<Sample> samples_;
};

enum class DetectionKind { landmark, ball, teammate, opponent };

struct Detection {
  double t;
  DetectionKind kind;
  Vec2 measured_in_robot;  ///< m, in the observing robot's frame
};

// One opponent track in one report of an observer's world model (an estimates.csv row whose object
// is `opponent:<id>`, run_layout::kOpponentTrackPrefix).
struct RecordedOpponentTrack {
  int id;             ///< the track's id: stable while the track lives, never reused by the observer
  Vec2 p;             ///< m, field frame
  Vec2 v;             ///< m/s; NaN where the row has none
  double xx, xy, yy;  ///< position covariance, m^2; NaN where the row has none
};

// One report of an observer's opponent tracks: tracks [begin, end) of Recording::opponent_tracks,
// in id order. There is a report at every time the observer has any row in estimates.csv, so a
// report with no tracks (begin == end) says that it tracked no opponent then.
struct OpponentReport {
  double t;
  std::size_t begin;
  std::size_t end;
};

// The network's state when a message was sent (messages.csv network_state): trace when the run
// replayed a measured trace, ns3 when ns-3 simulated the WiFi; neither has a hidden state.
// Its names in messages.csv (enum_name, enum_from_name): good, bad, trace, ns3.
enum class SentState : unsigned char { good, bad, trace, ns3 };

}  // namespace wmsim::replay

namespace wmsim {
WMSIM_ENUM_NAMES(replay::SentState, "good", "bad", "trace", "ns3");
}  // namespace wmsim

namespace wmsim::replay {

struct MessageRow {
  double sent_t;
  int sender;
  int receiver;
  SentState state;
  bool delivered;
  double latency_s;  ///< NaN when lost
};

// One particle filter's cloud at one time: particles [begin, end) of Recording::particles.
struct ParticleCloud {
  double t;
  std::size_t begin;
  std::size_t end;
};

struct Particle {
  float x, y;    ///< m, in the field
  float weight;  ///< as recorded
};

struct Recording {
  std::vector<std::string> robots;  ///< team order
  int ball() const { return static_cast<int>(robots.size()); }
  int objects() const { return static_cast<int>(robots.size()) + 1; }

  double t_begin = 0.0;  ///< first and last truth time, s
  double t_end = 0.0;

  std::vector<PoseTrack> truth;  ///< per object

  std::vector<std::string> opponents;     ///< scenario.opponents' team order; empty without opponents
  std::vector<PoseTrack> opponent_truth;  ///< per opponent (truth.csv rows naming it)

  bool has_estimates = false;
  std::vector<PoseTrack> estimates;  ///< [observer * objects() + object]
  const PoseTrack& estimate(int observer, int object) const { return estimates[observer * objects() + object]; }
  bool has_covariances = false;              ///< estimates.csv has the covariance columns
  std::vector<CovarianceTrack> covariances;  ///< [observer * objects() + object]
  const CovarianceTrack& covariance(int observer, int object) const {
    return covariances[observer * objects() + object];
  }

  // Opponent tracks (read with the estimates): has_opponent_tracks when estimates.csv has any.
  bool has_opponent_tracks = false;
  std::vector<RecordedOpponentTrack> opponent_tracks;
  std::vector<std::vector<OpponentReport>> opponent_reports;  ///< per observer, sorted by time

  bool has_sensors = false;
  std::vector<std::vector<Detection>> vision;  ///< per robot, sorted by time

  bool has_messages = false;
  std::vector<MessageRow> messages;  ///< sorted by sent time
  double max_latency_s = 0.0;
  // Per receiver: the indices into messages of those sent to it, in the same order
  // (index_messages; what inbox_at reads).
  std::vector<std::vector<std::uint32_t>> messages_to;

  bool has_particles = false;
  std::vector<Particle> particles;
  std::vector<std::vector<ParticleCloud>> clouds;  ///< [observer * objects() + object], sorted by time
  const std::vector<ParticleCloud>& clouds_of(int observer, int object) const {
    return clouds[observer * objects() + object];
  }
};

// Fills recording.messages_to from recording.messages (sorted by sent time) for its robots.
void index_messages(Recording& recording);

// Reads the recordings in run_dir for the scenario's team.
// Every file a run's record level writes is there: truth.csv (level errors) with estimates.csv
// and errors.csv, sensors.csv (level full) with messages.csv and the other way round; else an
// InputError naming the missing file. What render and export check before reading a run.
void require_whole_run(const std::string& run_dir);

Recording read_recording(const std::string& run_dir, const Scenario& scenario);

// The detections of the robot's latest sensor frame at or before t, no older than max_age_s:
// [*begin, *end) of recording.vision[robot]; false when there is none.
bool latest_detections(const Recording& recording, int robot, double t, double max_age_s, std::size_t* begin,
                       std::size_t* end);

// The observer's latest opponent report at or before t, no older than max_age_s; nullptr when none
// (no estimates, or none of the observer's then).
const OpponentReport* latest_opponent_report(const Recording& recording, int observer, double t, double max_age_s);

// The latest cloud of a filter at or before t, no older than max_age_s; nullptr when none.
const ParticleCloud* latest_cloud(const Recording& recording, int observer, int object, double t, double max_age_s);

}  // namespace wmsim::replay
