#pragma once
// What flows between components as plain data: one robot's sensor readings of one period, and the
// message a world model broadcasts to its teammates. Estimators see only these, never the truth.

#include <array>
#include <cstdint>
#include <vector>

#include "base/geometry.hpp"
#include "base/time.hpp"

namespace wmsim {

using RobotId = int;  ///< index into the scenario's team, 0-based

// One robot's readings of one period, all taken at time t.
struct SensorFrame {
  TimeNs t = 0;
  RobotId robot = 0;
  // Odometry: the pose displacement since the previous period, in the robot frame at the
  // previous period (dx, dy, dtheta).
  Pose2 odometry;
  double compass = 0.0;  ///< absolute heading, rad
  // Vision, in the robot frame, unlabeled and in random order.
  std::vector<Vec2> landmarks;
  // Robots, as vision reads their team colour: the own team's and the other team's (vision reads a
  // colour wrong with sensors.vision.team_misread_probability).
  std::vector<Vec2> teammates;
  std::vector<Vec2> opponents;
  bool ball_seen = false;
  Vec2 ball;  ///< relative ball position, valid when ball_seen
};

// A world model's own ball estimate with its covariance, state order (x, vx, y, vy) in the field,
// at its data time t: what trackers that fuse estimates instead of sightings take from a teammate
// (covariance intersection, estimators/ball_fusion.cpp).
struct BallBelief {
  bool valid = false;
  TimeNs t = 0;
  std::array<double, 4> x{};   ///< m, m/s
  std::array<double, 16> P{};  ///< row-major 4 x 4
};

// A world model's broadcast: its own motion and, when it saw the ball, its sighting, all as they
// were at the sensor timestamp `stamp`; its ball estimate; and its opponent sightings.
struct TeammateMessage {
  RobotId sender = 0;
  TimeNs stamp = 0;
  Pose2 pose;    ///< sender's estimate of its own pose in the field
  Twist2 twist;  ///< sender's estimate of its own twist (body frame)
  bool ball_seen = false;
  Vec2 ball;                    ///< sender's relative ball sighting (its own robot frame), when ball_seen
  BallBelief ball_belief;       ///< sender's ball estimate (built-in world models fill it)
  std::vector<Vec2> opponents;  ///< sender's opponent sightings (its own robot frame), as its frame had them
};

}  // namespace wmsim
