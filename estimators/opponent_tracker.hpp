#pragma once
// The built-in opponent tracker gnn: the opponents as a set of tracks, each a constant-velocity
// Kalman filter (the ball's, estimators/ball_kf.hpp, with the vision noise of each sighting along
// and across its line of sight plus the observer's pose error), from the looks of every robot of
// the team.
//
// A look (one observer's sightings at one time) is assigned to the tracks by global nearest
// neighbour: the assignment of sightings to tracks of least total squared Mahalanobis distance
// (the Hungarian algorithm), a pair counting only within the gate. A look older than a track
// (a teammate's, through the network) is gated against the track retrodicted to the look's time
// and applied by Bar-Shalom's one-step retrodiction (estimators/ball_retrodiction.hpp), so a late
// sighting refines the present estimate instead of being dropped or replayed.
//
// Track management (M-of-N confirmation): a sighting no track takes starts a tentative track; it is
// confirmed when M of its first N looks in view hit it and deleted when they do not, or when no
// look hits it for `tentative_coast`. A confirmed track is deleted after `delete_misses`
// consecutive looks that had it in view (within the assumed vision range and field of view, not
// hidden behind another track, and known to within `miss_sigma`: an uncertain track may be
// anywhere) without a hit, or after `max_coast` without any update (it left every robot's view),
// or when it comes closer than a robot radius to an older track (two tracks of one opponent).
// Only confirmed tracks are reported.
// Ids count up from 1 and are never reused.
//
// Why this and not JPDA or a PHD filter: the opponents are few (three in a match), seen one at a
// time per look with small noise (a few cm at 2 m), and hard to confuse except when they touch;
// the hard assignment costs a few microseconds a look, and its ids are what a robot's behaviour
// needs. docs/opponents.md measures it on scenarios/match.yaml.

#include <cstdint>
#include <memory>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/assignment.hpp"
#include "estimators/ball_retrodiction.hpp"
#include "estimators/sensor_model.hpp"
#include "wmsim/components.hpp"

namespace wmsim {

class GnnOpponentTracker final : public OpponentTracker {
 public:
  GnnOpponentTracker(const OpponentTrackerParams& p, const SensorModelParams& sensor_model, double robot_radius);

  void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings_in_observer, bool own) override;
  void report(TimeNs now, bool predict, bool with_covariance, std::vector<OpponentTrack>& out) const override;
  void add_counters(Counters& c) const override;

  // Every track, tentative ones too (tests).
  struct Track {
    std::uint64_t id = 0;
    BallRetrodiction::State filter;
    TimeNs born = 0;
    TimeNs last_update = 0;  ///< newest stamp of a sighting it took
    int looks = 0;           ///< looks in view while tentative
    int hits = 0;            ///< of those, hits
    int misses = 0;          ///< consecutive looks in view without a hit
    bool confirmed = false;
    bool moved = true;  ///< took a sighting or was born since the last merge check (manage)
    // The last gating prediction (predicted_at and certain at gated_t), kept while the filter is
    // unchanged: the looks of one period by several teammates mostly share their time. A look
    // gates with it, and a track it leaves without a sighting is judged missed with it.
    bool gated_valid = false;
    bool gated_sure = false;
    TimeNs gated_t = 0;
    Vec2 gated_p;
    Eigen::Matrix2d gated_P = Eigen::Matrix2d::Zero();
  };
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  // A track's position and its covariance predicted (or retrodicted) to t, for gating.
  void predicted_at(const Track& k, TimeNs t, Vec2& p, Eigen::Matrix2d& P) const;
  // Whether p is in the observer's view and not hidden behind another track; (cos_t, sin_t) are
  // the cosine and sine of -observer.theta, taken once per look.
  bool in_view(const Pose2& observer, double cos_t, double sin_t, Vec2 p, std::size_t skip) const;
  // The assignment of the gated cost_ (tracks x sightings) into track_to_sighting_.
  void assign(int n_tracks, int n_sightings);
  // Whether a position covariance is tight enough for a miss to count (miss_sigma).
  bool certain(const Eigen::Matrix2d& P) const;
  void manage(TimeNs t);

  OpponentTrackerParams p_;
  SensorModel sensor_model_;
  double robot_radius_;
  TimeNs max_coast_ns_, tentative_coast_ns_, max_lag_ns_;  ///< p_'s durations, in ns
  BallRetrodiction filter_;
  std::vector<Track> tracks_;
  std::uint64_t next_id_ = 1;
  TimeNs newest_ = 0;  ///< newest own look
  bool has_own_ = false;
  // Scratch, kept between looks.
  std::vector<BallKf::VisionMeasurement> measurements_;
  // Every track's filtered position as it is now, kept beside the tracks: a contiguous list the
  // occlusion loop (in_view) reads instead of the tracks' filter states.
  std::vector<Vec2> current_;
  // manage's scratch: the confirmed tracks that moved, in list order, and whether each track is merged.
  std::vector<std::size_t> merge_moved_;
  std::vector<char> merged_;
  std::vector<double> cost_;
  std::vector<int> track_to_sighting_;
  std::vector<int> gated_per_sighting_;
  std::vector<char> taken_;
  AssignmentSolver solver_;
  struct {
    std::uint64_t opponent_sightings = 0, opponent_late = 0, opponent_late_dropped = 0, opponent_tracks_born = 0,
                  opponent_tracks_confirmed = 0;
  } counters_;
};

}  // namespace wmsim
