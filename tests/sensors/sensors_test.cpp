#include "sensors/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim {
namespace {

// A scenario whose robots are placed by hand: observer 0 at the origin facing `heading`.
struct Bench {
  Scenario s;
  std::vector<BodyState> robots;
  BodyState ball;
  SensorFrame frame;
  SensorTruth truth;

  explicit Bench(double heading = 0.3) {
    s.sensors.vision.miss_probability = 0.0;
    robots.resize(3);
    robots[0].pose = {{0, 0}, heading};
    robots[1].pose = {{-3.0, -2.5}, 0};
    robots[2].pose = {{3.5, -2.5}, 0};
    ball.pose = {{1.0, 0.0}, 0};
  }
};

// Sample variance with its 5-sigma bound for Gaussian data: var sqrt(2/(n-1)).
void expect_variance(const std::vector<double>& xs, double expected, const char* what) {
  const double n = static_cast<double>(xs.size());
  double m = 0, v = 0;
  for (double x : xs) m += x;
  m /= n;
  for (double x : xs) v += (x - m) * (x - m);
  v /= n - 1;
  EXPECT_NEAR(v, expected, 5.0 * expected * std::sqrt(2.0 / (n - 1))) << what;
  EXPECT_NEAR(m, 0.0, 5.0 * std::sqrt(expected / n)) << what << " mean";
}

TEST(Sensors, VisionNoiseAlongAndAcrossLineOfSight) {
  for (double d : {0.5, 1.5, 3.0, 3.9}) {
    Bench b;
    const double bearing = 1.1;  // in the field
    b.ball.pose.p = d * Vec2{std::cos(bearing), std::sin(bearing)};
    RobotSensors sensors(b.s, 0);
    const int n = 100000;
    std::vector<double> along, across;
    along.reserve(n);
    across.reserve(n);
    for (int i = 0; i < n; ++i) {
      sensors.read(i, b.robots, b.ball, b.frame, b.truth);
      ASSERT_TRUE(b.frame.ball_seen);
      const Vec2 u = b.truth.ball / norm(b.truth.ball);
      const Vec2 e = b.frame.ball - b.truth.ball;
      along.push_back(dot(e, u));
      across.push_back(cross(u, e));
    }
    EXPECT_NEAR(norm(b.truth.ball), d, 1e-12);
    expect_variance(along, 0.0036 * d, "along");
    expect_variance(across, 0.0009 * d, "across");
  }
}

TEST(Sensors, RelativePositionsAreInTheRobotFrame) {
  Bench b(kPi / 2);  // facing +y
  b.ball.pose.p = {0.0, 2.0};
  RobotSensors sensors(b.s, 0);
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  EXPECT_NEAR(b.truth.ball.x, 2.0, 1e-12);  // straight ahead
  EXPECT_NEAR(b.truth.ball.y, 0.0, 1e-12);
}

TEST(Sensors, RangeLimit) {
  Bench b;
  RobotSensors sensors(b.s, 0);
  b.ball.pose.p = {3.9, 0.0};
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  EXPECT_TRUE(b.frame.ball_seen);
  b.ball.pose.p = {4.1, 0.0};
  sensors.read(1, b.robots, b.ball, b.frame, b.truth);
  EXPECT_FALSE(b.frame.ball_seen);
  // Landmarks: every one reported lies within range.
  for (const Vec2& l : b.truth.landmarks) EXPECT_LE(norm(l), 4.0);
  std::size_t in_range = 0;
  for (const Vec2& l : b.s.sensors.vision.landmarks) in_range += norm(l) <= 4.0;
  EXPECT_EQ(b.truth.landmarks.size(), in_range);
}

TEST(Sensors, TeammateBetweenRobotAndBallHidesIt) {
  Bench b(0.0);
  b.ball.pose.p = {3.0, 0.0};
  b.robots[1].pose.p = {1.5, 0.0};
  RobotSensors sensors(b.s, 0);
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  EXPECT_FALSE(b.frame.ball_seen);
  // The teammate itself is seen, the one behind the ball-side robot is not.
  b.robots[2].pose.p = {3.5, 0.0};
  sensors.read(1, b.robots, b.ball, b.frame, b.truth);
  ASSERT_EQ(b.truth.teammates.size(), 1u);
  EXPECT_NEAR(b.truth.teammates[0].x, 1.5, 1e-12);
}

TEST(Sensors, PartialOcclusionRuleIsTheCentreLine) {
  Bench b;
  const double r = b.s.robots.radius;
  b.ball.pose.p = {3.0, 0.0};
  RobotSensors sensors(b.s, 0);
  // The teammate covers part of the ball (the ball's edge) but not the line to its centre: seen.
  b.robots[1].pose.p = {1.5, r + 0.02};
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  EXPECT_TRUE(b.frame.ball_seen);
  // Now the centre line passes just inside the teammate: hidden.
  b.robots[1].pose.p = {1.5, r - 0.02};
  sensors.read(1, b.robots, b.ball, b.frame, b.truth);
  EXPECT_FALSE(b.frame.ball_seen);
  // Without occlusion it is always seen (the sensors keep their own copy of the scenario).
  b.s.sensors.vision.occlusion = false;
  RobotSensors unoccluded(b.s, 0);
  unoccluded.read(2, b.robots, b.ball, b.frame, b.truth);
  EXPECT_TRUE(b.frame.ball_seen);
}

TEST(Sensors, ABodyAtTheEdgeOfTheRangeStillHidesWhatIsBehindIt) {
  // The ball just inside the range, a teammate just before it and off the line by most of its
  // radius: the teammate's centre is farther from the eye than the range (by 6.5 mm of the at most
  // sqrt(range^2 + r^2) - range, 7.8 mm, a blocker can be), yet it hides the ball. Off the line
  // by more than its radius, it hides nothing.
  Bench b(0.0);
  const double range = b.s.sensors.vision.range, r = b.s.robots.radius;
  b.ball.pose.p = {range - 0.001, 0.0};
  b.robots[1].pose.p = {range - 0.0011, 0.99 * r};
  ASSERT_GT(norm(b.robots[1].pose.p), range);
  RobotSensors sensors(b.s, 0);
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  EXPECT_FALSE(b.frame.ball_seen);
  b.robots[1].pose.p = {range - 0.0011, 1.01 * r};
  sensors.read(1, b.robots, b.ball, b.frame, b.truth);
  EXPECT_TRUE(b.frame.ball_seen);
}

TEST(Sensors, RobotHidesLandmarkAndBallHidesLandmark) {
  Bench b(0.0);
  b.s.sensors.vision.landmarks = {{2.0, 0.0}, {0.0, 2.0}};
  b.robots[1].pose.p = {1.0, 0.0};
  b.ball.pose.p = {0.0, 1.0};
  RobotSensors sensors(b.s, 0);
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  EXPECT_TRUE(b.truth.landmarks.empty());
  b.robots[1].pose.p = {-3.0, -2.5};
  b.ball.pose.p = {3.0, 3.0};
  sensors.read(1, b.robots, b.ball, b.frame, b.truth);
  EXPECT_EQ(b.truth.landmarks.size(), 2u);
}

TEST(Sensors, MissProbabilityMatchesItsSetting) {
  Bench b;
  b.s.sensors.vision.miss_probability = 0.05;
  RobotSensors sensors(b.s, 0);
  const int n = 100000;
  int seen = 0;
  for (int i = 0; i < n; ++i) {
    sensors.read(i, b.robots, b.ball, b.frame, b.truth);
    seen += b.frame.ball_seen;
  }
  const double p = 0.95;
  EXPECT_NEAR(seen, n * p, 5.0 * std::sqrt(n * p * (1 - p)));  // binomial, 5 sigma
}

TEST(Sensors, LandmarksAreUnlabeledAndShuffled) {
  Bench b;
  RobotSensors sensors(b.s, 0);
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  const Vec2 first = b.truth.landmarks.at(0);
  int same_first = 0;
  for (int i = 1; i <= 200; ++i) {
    sensors.read(i, b.robots, b.ball, b.frame, b.truth);
    same_first += b.truth.landmarks.at(0) == first;
    // Measured and true stay paired: each measurement is near its truth.
    for (std::size_t k = 0; k < b.truth.landmarks.size(); ++k)
      EXPECT_LT(norm(b.frame.landmarks[k] - b.truth.landmarks[k]), 0.6);
  }
  EXPECT_LT(same_first, 100);
}

TEST(Sensors, OdometryNoiseVarianceIsProportionalToDisplacement) {
  Bench b(0.0);
  RobotSensors sensors(b.s, 0);
  const double step = 0.06;  // 2 m/s over 30 ms
  const int n = 100000;
  std::vector<double> ex, ey;
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  for (int i = 1; i <= n; ++i) {
    b.robots[0].pose.p.x = std::fmod(i * step, 4.0) - 2.0;  // back and forth along x
    sensors.read(i, b.robots, b.ball, b.frame, b.truth);
    const double d = norm(b.truth.odometry.p);
    if (std::abs(d - step) > 1e-9) continue;  // skip the wrap-around jumps
    ex.push_back(b.frame.odometry.p.x - b.truth.odometry.p.x);
    ey.push_back(b.frame.odometry.p.y - b.truth.odometry.p.y);
  }
  ASSERT_GT(ex.size(), 90000u);
  expect_variance(ex, 0.02 * step, "odometry dx");
  expect_variance(ey, 0.02 * step, "odometry dy");
}

TEST(Sensors, StandingStillGivesExactOdometry) {
  Bench b;
  RobotSensors sensors(b.s, 0);
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  sensors.read(1, b.robots, b.ball, b.frame, b.truth);
  EXPECT_EQ(b.frame.odometry, (Pose2{}));
}

TEST(Sensors, CompassNoiseMatchesItsSetting) {
  Bench b(3.1);  // near the wrap-around
  RobotSensors sensors(b.s, 0);
  const int n = 100000;
  std::vector<double> e;
  for (int i = 0; i < n; ++i) {
    sensors.read(i, b.robots, b.ball, b.frame, b.truth);
    ASSERT_GE(b.frame.compass, -kPi);
    ASSERT_LT(b.frame.compass, kPi);
    e.push_back(wrap_angle(b.frame.compass - b.truth.compass));
  }
  expect_variance(e, 0.05 * 0.05, "compass");
}

// The mismatches a world may have and the estimators do not know of (scenarios/mismatch-*.yaml).
TEST(Sensors, AnOdometryScaleReadsEveryDistanceLongerAndABiasShiftsTheCompass) {
  Bench b(0.0);
  b.s.sensors.odometry.scale = 1.03;
  b.s.sensors.compass.bias = 0.1;
  RobotSensors sensors(b.s, 0);
  const double step = 0.06;
  const int n = 20000;
  double ratio = 0.0, compass = 0.0;
  int k = 0;
  sensors.read(0, b.robots, b.ball, b.frame, b.truth);
  for (int i = 1; i <= n; ++i) {
    b.robots[0].pose.p.x = std::fmod(i * step, 4.0) - 2.0;
    sensors.read(i, b.robots, b.ball, b.frame, b.truth);
    compass += wrap_angle(b.frame.compass - b.truth.compass);
    if (std::abs(norm(b.truth.odometry.p) - step) > 1e-9) continue;
    ratio += b.frame.odometry.p.x / b.truth.odometry.p.x;
    ++k;
  }
  // Each ratio has noise sd sqrt(0.02 x 0.06) / 0.06 = 0.58; the mean of k of them 5 sigma wide.
  EXPECT_NEAR(ratio / k, 1.03, 5.0 * std::sqrt(0.02 * step) / step / std::sqrt(k));
  EXPECT_NEAR(compass / n, 0.1, 5.0 * 0.05 / std::sqrt(n));
}

TEST(Sensors, OutliersComeAtTheirRateWithTheirWidth) {
  for (double p : {0.0, 0.05}) {
    Bench b;
    b.s.sensors.vision.outlier_probability = p;
    b.s.sensors.vision.outlier_scale = 10.0;
    b.ball.pose.p = {2.0, 0.0};
    RobotSensors sensors(b.s, 0);
    const int n = 40000;
    const double sd_across = std::sqrt(0.0009 * 2.0);
    int wide = 0;
    for (int i = 0; i < n; ++i) {
      sensors.read(i, b.robots, b.ball, b.frame, b.truth);
      const Vec2 u = b.truth.ball / norm(b.truth.ball);
      // Beyond 4 of the usual sds across: an inlier almost never (6e-5), an outlier 69 % of times.
      wide += std::abs(cross(u, b.frame.ball - b.truth.ball)) > 4.0 * sd_across;
    }
    const double expected = p * 0.69 + (1.0 - p) * 6.3e-5;
    EXPECT_NEAR(static_cast<double>(wide) / n, expected, 5.0 * std::sqrt(expected / n) + 1e-4) << p;
  }
}

TEST(Sensors, StreamsArePerRobotAndDeterministic) {
  Bench b;
  RobotSensors a0(b.s, 0), again(b.s, 0);
  SensorFrame f2;
  SensorTruth t2;
  for (int i = 0; i < 50; ++i) {
    a0.read(i, b.robots, b.ball, b.frame, b.truth);
    again.read(i, b.robots, b.ball, f2, t2);
    ASSERT_EQ(b.frame.ball, f2.ball);
    ASSERT_EQ(b.frame.compass, f2.compass);
  }
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

TEST(Sensors, WheelOdometryMeasuresTheWheelsNotTheTruth) {
  Scenario s;
  s.sensors.odometry.source = OdometrySource::wheels;
  s.sensors.odometry.variance_per_metre = 0.0;
  s.sensors.odometry.variance_per_radian = 0.0;
  std::vector<BodyState> robots(3);
  robots[1].pose.p = {2, 2};
  robots[2].pose.p = {-2, 2};
  BodyState ball;
  ball.pose.p = {1, -1};
  RobotSensors sensors(s, 0);
  SensorFrame f;
  SensorTruth t;
  sensors.read(0, robots, ball, Pose2{}, f, t);
  robots[0].pose.p = {0.05, 0.0};  // pushed 5 cm while the wheels stood still
  sensors.read(1, robots, ball, Pose2{}, f, t);
  EXPECT_EQ(f.odometry, (Pose2{}));
  EXPECT_NEAR(t.odometry.p.x, 0.05, 1e-12);  // the true_* columns keep the truth
  s.sensors.odometry.source = OdometrySource::truth;
  RobotSensors true_odometry(s, 0);
  true_odometry.read(1, robots, ball, Pose2{}, f, t);
  robots[0].pose.p = {0.10, 0.0};
  true_odometry.read(2, robots, ball, Pose2{{0.3, 0.0}, 0.0}, f, t);
  EXPECT_NEAR(f.odometry.p.x, 0.05, 1e-12);
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

// Two opponents: one in plain view, one behind the first.
struct OpponentBench : Bench {
  std::vector<BodyState> opponents;
  OpponentBench() {
    s.opponents.team = {{"o1", {{2.0, 1.0}, 0}}, {"o2", {{4.0, 2.0}, 0}}};
    robots[2].pose.p = {1.0, -2.0};  // both teammates in range
    opponents.resize(2);
    opponents[0].pose = {{1.5, 0.75}, 0};  // in front of the second as seen from the origin
    opponents[1].pose = {{3.0, 1.5}, 0};
  }
  void read(RobotSensors& sensors, TimeNs t = 0) {
    sensors.read(t, robots, opponents, ball, Pose2{}, Hidden{}, frame, truth);
  }
};

TEST(Sensors, OpponentsAreSeenUnlabeledAndHideWhatIsBehindThem) {
  OpponentBench b;
  RobotSensors sensors(b.s, 0);
  b.read(sensors);
  ASSERT_EQ(b.frame.opponents.size(), 1u);  // the second is hidden behind the first
  EXPECT_NEAR(norm(b.truth.opponents[0] - relative_position(b.robots[0].pose, b.opponents[0].pose.p)), 0.0, 1e-12);
  EXPECT_EQ(b.frame.teammates.size(), 2u);
  // An opponent between the observer and the ball hides the ball.
  b.ball.pose.p = {3.0, 1.5};
  b.opponents[1].pose.p = {-3.0, 2.0};
  b.read(sensors, 1);
  EXPECT_FALSE(b.frame.ball_seen);
  EXPECT_EQ(b.frame.opponents.size(), 2u);
}

TEST(Sensors, TeamColourMisreadsSwapTheLists) {
  OpponentBench b;
  b.opponents[1].pose.p = {-3.0, 2.0};  // both opponents in view
  b.s.sensors.vision.team_misread_probability = 1.0;
  RobotSensors always(b.s, 0);
  b.read(always);
  EXPECT_EQ(b.frame.teammates.size(), 2u);  // the two opponents, read as teammates
  EXPECT_EQ(b.frame.opponents.size(), 2u);  // the two teammates, read as opponents
  for (const Vec2& t : b.truth.opponents) {
    bool teammate = false;
    for (int j = 1; j < 3; ++j)
      teammate |= norm(t - relative_position(b.robots[0].pose, b.robots[static_cast<std::size_t>(j)].pose.p)) < 1e-12;
    EXPECT_TRUE(teammate);
  }
  // At 0.25, about a quarter of 4 x 20000 sightings change lists (5-sigma bound of a binomial).
  b.s.sensors.vision.team_misread_probability = 0.25;
  RobotSensors sometimes(b.s, 0);
  const int n = 20000;
  double swapped = 0;
  for (int i = 0; i < n; ++i) {
    b.read(sometimes, i);
    for (const Vec2& t : b.truth.opponents) {
      for (int j = 1; j < 3; ++j)
        swapped += norm(t - relative_position(b.robots[0].pose, b.robots[static_cast<std::size_t>(j)].pose.p)) < 1e-12;
    }
    for (const Vec2& t : b.truth.teammates) {
      for (const BodyState& o : b.opponents) swapped += norm(t - relative_position(b.robots[0].pose, o.pose.p)) < 1e-12;
    }
  }
  const double trials = 4.0 * n;
  EXPECT_NEAR(swapped / trials, 0.25, 5.0 * std::sqrt(0.25 * 0.75 / trials));
}

}  // namespace
}  // namespace wmsim
