#pragma once
// One robot's sensors (docs/thesis.md §2), read every period from the ground truth: odometry, compass and
// vision of the landmarks, the ball and the teammates.
//
// Vision is omnidirectional with a range limit. Occlusion rule: an object is visible when the
// straight segment from the observer's centre to the object's centre passes clear of every other
// body (the other robots, the opponents and the ball, as circles). A partly hidden robot or ball whose centre
// can be seen is therefore seen; one whose centre is hidden is not. Landmarks are points and never
// hide anything. A visible object is missed with the configured probability; the rest are
// reported with anisotropic noise (variance along and across the line of sight proportional to
// the distance), landmarks and teammates unlabeled and in random order.

#include <vector>

#include "wmsim/types.hpp"
#include "model/params.hpp"
#include "base/rng.hpp"
#include "physics/world.hpp"

namespace wmsim {

// What the readings of one frame would have been without noise, entry for entry (the same order
// as the frame's vectors). For analysis and recording only: estimators never see it.
struct SensorTruth {
  Pose2 odometry;
  double compass = 0.0;
  std::vector<Vec2> landmarks;
  std::vector<Vec2> teammates;
  std::vector<Vec2> opponents;
  Vec2 ball;
};

// Relative position of `target` seen from `observer`, in the observer's frame.
inline Vec2 relative_position(const Pose2& observer, Vec2 target_in_field) {
  return to_frame(observer, target_in_field);
}

// Objects nobody can see at the moment (scripted "hide" events), indexed like the teams.
struct Hidden {
  std::vector<bool> robots;
  std::vector<bool> opponents;
  bool ball = false;
  bool robot(std::size_t i) const { return i < robots.size() && robots[i]; }
  bool opponent(std::size_t i) const { return i < opponents.size() && opponents[i]; }
};

class RobotSensors {
 public:
  RobotSensors(const Scenario& scenario, RobotId self);

  // Reads all sensors at time t from the true state of every robot, every opponent and the ball.
  // Odometry measures the true displacement since the previous read (sensors.odometry.source =
  // truth) or, with source = wheels, `wheel_displacement`: the motion the wheels were driven
  // through, which slips. Robots are reported by the team colour vision reads (teammates or
  // opponents), which it reads wrong with sensors.vision.team_misread_probability; opponents hide
  // what is behind them like robots do. Reuses the frame's and the truth's storage.
  void read(TimeNs t, const std::vector<BodyState>& robots, const std::vector<BodyState>& opponents,
            const BodyState& ball, const Pose2& wheel_displacement, const Hidden& hidden, SensorFrame& frame,
            SensorTruth& truth);
  void read(TimeNs t, const std::vector<BodyState>& robots, const BodyState& ball, const Pose2& wheel_displacement,
            const Hidden& hidden, SensorFrame& frame, SensorTruth& truth) {
    read(t, robots, {}, ball, wheel_displacement, hidden, frame, truth);
  }
  void read(TimeNs t, const std::vector<BodyState>& robots, const BodyState& ball, const Pose2& wheel_displacement,
            SensorFrame& frame, SensorTruth& truth) {
    read(t, robots, ball, wheel_displacement, Hidden{}, frame, truth);
  }
  void read(TimeNs t, const std::vector<BodyState>& robots, const BodyState& ball, SensorFrame& frame,
            SensorTruth& truth) {
    read(t, robots, ball, Pose2{}, Hidden{}, frame, truth);
  }

  // The robot was carried to `pose` (a kidnapping): odometry, which measures driven motion, does
  // not see the move.
  void carried_to(const Pose2& pose) { previous_pose_ = pose; }

 private:
  // Whether target is in range of eye_ and, with occlusion, not hidden behind a body of `near_`
  // (find_near_bodies sets both for the period).
  bool visible(Vec2 target, int skip_robot, int skip_opponent, bool skip_ball, const BodyState& ball) const;
  // The bodies that can hide anything in range from the eye (within range plus their radius of
  // it), robots first, each team in index order: a period's occlusion tests ask only these.
  void find_near_bodies(Vec2 eye, const std::vector<BodyState>& robots, const std::vector<BodyState>& opponents);
  Vec2 noisy(Vec2 rel);
  // Unlabeled detections in a random order: the scratch lists, shuffled alike, into the outputs.
  void emit_shuffled(const std::vector<Vec2>& measured, const std::vector<Vec2>& true_rel,
                     std::vector<Vec2>& measured_out, std::vector<Vec2>& true_out);

  const Scenario scenario_;  // a copy: the object never depends on the caller keeping its scenario alive
  RobotId self_;
  Rng odometry_rng_, compass_rng_, vision_rng_, outlier_rng_;
  Pose2 previous_pose_;
  bool has_previous_ = false;
  std::vector<std::size_t> order_;  // scratch for shuffling
  std::vector<Vec2> scratch_measured_, scratch_true_, scratch_other_measured_, scratch_other_true_;
  struct NearBody {
    Vec2 p;
    int index;      ///< into its team
    bool opponent;  ///< of the other team
  };
  Vec2 eye_;  ///< this period's own position
  std::vector<NearBody> near_;
};

}  // namespace wmsim
