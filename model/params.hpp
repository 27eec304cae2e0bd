#pragma once
// Parameter ("def") structs of the simulated world, its sensors and its network, with the
// defaults of docs/thesis.md. Plain data: every component takes the struct it needs by const reference.
// Units are in each key's doc string. scenarios/ loads, validates and writes them.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "base/reflect.hpp"

namespace wmsim {

// The fixed choices of the scenario, typed: each name is declared once, with its enum.
enum class Dynamics { kinematic, dynamic };
WMSIM_ENUM_NAMES(Dynamics, "kinematic", "dynamic");
enum class Behaviour { roam, play };
WMSIM_ENUM_NAMES(Behaviour, "roam", "play");
enum class BallModel { random_walk, physical };
WMSIM_ENUM_NAMES(BallModel, "random_walk", "physical");
enum class OdometrySource { truth, wheels };
WMSIM_ENUM_NAMES(OdometrySource, "truth", "wheels");
enum class NetworkCondition { good, medium, bad, custom };
WMSIM_ENUM_NAMES(NetworkCondition, "good", "medium", "bad", "custom");
enum class LinkSharing { shared, per_link };
WMSIM_ENUM_NAMES(LinkSharing, "shared", "per_link");
enum class NetworkModel { hidden_markov, trace, ns3 };
WMSIM_ENUM_NAMES(NetworkModel, "hidden_markov", "trace", "ns3");
enum class WifiMode { adhoc, access_point };
WMSIM_ENUM_NAMES(WifiMode, "adhoc", "access_point");
enum class Fading { none, rayleigh };
WMSIM_ENUM_NAMES(Fading, "none", "rayleigh");
enum class TraceUnit { s, ms };
WMSIM_ENUM_NAMES(TraceUnit, "s", "ms");
enum class EventKind { teleport, hide };
WMSIM_ENUM_NAMES(EventKind, "teleport", "hide");

struct FieldParams {
  double length = 9.0;       ///< m, along x (docs/thesis.md §1)
  double width = 6.0;        ///< m, along y
  double wall_margin = 1.0;  ///< m between the field lines and the walls on every side

  double wall_half_x() const { return 0.5 * length + wall_margin; }
  double wall_half_y() const { return 0.5 * width + wall_margin; }

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("length", s.length, "field length along x, m", Range{0.5, 1000.0});
    v("width", s.width, "field width along y, m", Range{0.5, 1000.0});
    v("wall_margin", s.wall_margin, "distance from the field lines out to the walls, m", Range{0.0, 100.0});
  }
};

struct RobotSpec {
  std::string name;  ///< unique; used in every output file
  Pose2 start;       ///< initial pose in the field, m and rad

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("name", s.name, "robot name (letters, digits, '_' or '-')");
    v("start", s.start, "initial pose [x, y, theta] in the field, m, m, rad", Range{-1000.0, 1000.0});
  }
};

// The random target-pose planner of docs/thesis.md §1: drive straight to a random target while rotating.
struct PlannerParams {
  double target_margin = 0.5;        ///< m: targets keep this far inside the walls (beyond the radius)
  double position_tolerance = 0.05;  ///< m: target reached when this close ...
  double heading_tolerance = 0.05;   ///< rad: ... and this well aligned
  double max_leg_time = 15.0;        ///< s: a target not reached by then is replaced
  double escape_distance = 1.5;      ///< m: how far the target drawn after a collision leads away
  // Playing robots (behaviour "play", a realism feature): now and then a robot goes for the ball,
  // lines up behind it and kicks it towards a random point of the field.
  double chase_probability = 0.5;  ///< chance that a new leg goes for the ball
  double kick_speed_min = 2.0;     ///< m/s
  double kick_speed_max = 6.0;     ///< m/s

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("target_margin", s.target_margin, "targets keep this far from the walls, beyond the radius, m",
      Range{0.0, 100.0});
    v("position_tolerance", s.position_tolerance, "distance at which a target counts as reached, m",
      Range::positive(10.0));
    v("heading_tolerance", s.heading_tolerance, "heading error at which a target counts as reached, rad",
      Range::positive(kPi));
    v("max_leg_time", s.max_leg_time, "a target not reached in this time is replaced, s", Range::positive(1e6));
    v("escape_distance", s.escape_distance, "length of the leg drawn after a collision, m", Range::positive(100.0));
    v("chase_probability", s.chase_probability, "behaviour play: chance that a new leg goes for the ball",
      Range::probability());
    v("kick_speed_min", s.kick_speed_min, "behaviour play: slowest kick, m/s", Range::positive(50.0));
    v("kick_speed_max", s.kick_speed_max, "behaviour play: fastest kick, m/s", Range::positive(50.0));
  }
};

struct RobotsParams {
  // kinematic (the thesis): robots follow the planner exactly and stop dead on a collision;
  // dynamic (realism): bodies with mass driven by forces within their acceleration limits, so they
  // push each other and the ball physically.
  Dynamics dynamics = Dynamics::kinematic;
  // roam (the thesis): random target poses; play (realism): also chase, dribble and kick the ball.
  Behaviour behaviour = Behaviour::roam;
  double radius = 0.25;                   ///< m (KRI robots are about 50 cm across)
  double mass = 20.0;                     ///< kg
  double max_speed = 2.0;                 ///< m/s
  double max_acceleration = 1.5;          ///< m/s^2
  double max_angular_speed = 3.0;         ///< rad/s (thesis silent)
  double max_angular_acceleration = 6.0;  ///< rad/s^2 (thesis silent)
  PlannerParams planner;
  std::vector<RobotSpec> team = {
      {"alpha", {{-2.0, 0.0}, 0.0}},
      {"beta", {{1.0, 1.5}, -kPi / 2}},
      {"gamma", {{1.0, -1.5}, kPi / 2}},
  };

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("dynamics", s.dynamics,
      "kinematic: follow the planner exactly (thesis); dynamic: bodies with mass driven by forces");
    v("behaviour", s.behaviour, "roam: random target poses (thesis); play: also chase and kick the ball");
    v("radius", s.radius, "robot radius, m", Range{0.01, 5.0});
    v("mass", s.mass, "robot mass, kg", Range{0.01, 1e4});
    v("max_speed", s.max_speed, "speed limit of the planner, m/s", Range::positive(100.0));
    v("max_acceleration", s.max_acceleration, "acceleration limit of the planner, m/s^2", Range::positive(1000.0));
    v("max_angular_speed", s.max_angular_speed, "yaw-rate limit, rad/s", Range::positive(1000.0));
    v("max_angular_acceleration", s.max_angular_acceleration, "yaw-acceleration limit, rad/s^2", Range::positive(1e4));
    v("planner", s.planner, "the random target-pose planner");
    v("team", s.team, "the robots, in order; 1 to 64 of them");
  }

  // The same parameters without a robot: the opponents of a scenario that has none.
  static RobotsParams no_team() {
    RobotsParams p;
    p.team.clear();
    return p;
  }
};

struct BallParams {
  // random_walk (the thesis): velocity increments every period, speed capped;
  // physical (realism): rolls freely, slowed by rolling resistance, bounces, is kicked.
  BallModel model = BallModel::random_walk;
  // Rolling resistance of the physical ball. A ball released from the 1 m test ramp of FIFA's and
  // EN 12234's ball-roll tests leaves it at about 3.4 m/s (sqrt(2 g h / (1 + 2/3)) for a hollow
  // sphere) and must roll 5 to 12 m on artificial turf (EN 12234), 4 to 10 m for FIFA Quality:
  // v^2 / (2 d) gives 0.5 to 1.5 m/s^2 at the ramp's ideal speed, less after its losses; 0.5 m/s^2
  // is a fast pitch or the carpet of indoor robot soccer, within the 0.3-0.6 m/s^2 usually quoted.
  double rolling_deceleration = 0.5;    ///< m/s^2
  double radius = 0.11;                 ///< m (size-5 football)
  double mass = 0.45;                   ///< kg
  double acceleration_variance = 0.16;  ///< (m/s)^2 per s: per-period velocity increment variance / dt
  double max_speed = 2.0;               ///< m/s, applied after each increment
  double restitution = 0.8;             ///< of ball contacts (walls and robots)
  Vec2 start{0.0, 0.0};                 ///< m
  Vec2 start_velocity{0.0, 0.0};        ///< m/s

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("model", s.model, "random_walk (thesis) or physical (rolling resistance, kicks)");
    v("rolling_deceleration", s.rolling_deceleration, "physical ball: deceleration by rolling resistance, m/s^2",
      Range::non_negative(100.0));
    v("radius", s.radius, "ball radius, m", Range{0.01, 5.0});
    v("mass", s.mass, "ball mass, kg", Range{0.001, 1e3});
    v("acceleration_variance", s.acceleration_variance,
      "variance of each velocity increment per second of period, (m/s)^2/s", Range::non_negative(1e3));
    v("max_speed", s.max_speed, "ball speed cap, m/s", Range::positive(100.0));
    v("restitution", s.restitution, "restitution of the ball's contacts", Range{0.0, 1.0});
    v("start", s.start, "initial position [x, y], m", Range{-1000.0, 1000.0});
    v("start_velocity", s.start_velocity, "initial velocity [vx, vy], m/s", Range{-100.0, 100.0});
  }
};

struct OdometryParams {
  // truth (the thesis): the true displacement plus noise; wheels (realism): the displacement the
  // wheels were commanded to make, so a push or a blocked robot makes odometry lie (slip).
  OdometrySource source = OdometrySource::truth;
  double variance_per_metre = 0.02;   ///< m^2 per m of true displacement, on each axis (docs/thesis.md §2)
  double variance_per_radian = 0.02;  ///< rad^2 per rad of true rotation (thesis silent: the same factor)
  // The factor the translation reads: 1.03 reads every distance 3 % too long (a wheel radius off
  // by 3 %), a bias no noise model of the estimators knows (scenarios/mismatch-odometry-scale.yaml).
  double scale = 1.0;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("source", s.source, "truth: the true displacement (thesis); wheels: the commanded wheel motion, which slips");
    v("scale", s.scale, "factor on the translation odometry reads (1: none; 1.03: 3 % too long)", Range{0.5, 2.0});
    v("variance_per_metre", s.variance_per_metre, "noise variance of dx and dy per metre of true displacement, m^2/m",
      Range::non_negative(10.0));
    v("variance_per_radian", s.variance_per_radian, "noise variance of dtheta per radian of true rotation, rad^2/rad",
      Range::non_negative(10.0));
  }
};

struct CompassParams {
  double sigma = 0.05;  ///< rad (thesis silent)
  double bias = 0.0;    ///< rad added to every reading (a magnetometer mounted askew, a local field)

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("sigma", s.sigma, "standard deviation of the heading reading, rad", Range::non_negative(kPi));
    v("bias", s.bias, "constant error added to every heading reading, rad", Range{-kPi, kPi});
  }
};

struct VisionParams {
  double range = 4.0;                     ///< m
  double miss_probability = 0.05;         ///< chance that a visible object is not detected
  double variance_along = 0.0036;         ///< m^2 per m of distance, along the line of sight
  double variance_across = 0.0009;        ///< m^2 per m of distance, across it
  bool occlusion = true;                  ///< bodies hide what is behind them
  double team_misread_probability = 0.0;  ///< chance that a seen robot's team colour is read wrong
  // Heavy tails: a detection is an outlier with this probability, its noise's standard deviation
  // then outlier_scale times the usual (a contaminated Gaussian: glare, a wrong blob).
  double outlier_probability = 0.0;
  double outlier_scale = 10.0;
  std::vector<Vec2> landmarks = {
      // The four field corners, the ends of the halfway line, where the centre circle (r = 1 m)
      // meets the halfway line, and the corners of the two penalty areas (1 m deep, 4 m wide),
      // on the 9 m x 6 m field.
      {-4.5, -3.0}, {-4.5, 3.0}, {4.5, -3.0},  {4.5, 3.0},  {0.0, -3.0}, {0.0, 3.0}, {0.0, -1.0}, {0.0, 1.0},
      {-4.5, -2.0}, {-4.5, 2.0}, {-3.5, -2.0}, {-3.5, 2.0}, {4.5, -2.0}, {4.5, 2.0}, {3.5, -2.0}, {3.5, 2.0},
  };

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("range", s.range, "vision range, m", Range::positive(100.0));
    v("miss_probability", s.miss_probability, "probability that a visible object is missed", Range::probability());
    v("variance_along", s.variance_along, "noise variance along the line of sight per metre of distance, m^2/m",
      Range::non_negative(10.0));
    v("variance_across", s.variance_across, "noise variance across the line of sight per metre of distance, m^2/m",
      Range::non_negative(10.0));
    v("occlusion", s.occlusion, "robots and the ball hide what is behind them");
    v("team_misread_probability", s.team_misread_probability,
      "probability that vision reads a robot's team colour wrong", Range::probability());
    v("outlier_probability", s.outlier_probability,
      "probability that a detection is an outlier, its noise outlier_scale times wider", Range::probability());
    v("outlier_scale", s.outlier_scale, "factor on an outlier's noise standard deviation", Range{1.0, 1000.0});
    v("landmarks", s.landmarks, "static landmark points [x, y] in the field, m", Range{-1000.0, 1000.0});
  }
};

struct SensorsParams {
  OdometryParams odometry;
  CompassParams compass;
  VisionParams vision;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("odometry", s.odometry, "odometry: displacement since the previous period");
    v("compass", s.compass, "compass: absolute heading");
    v("vision", s.vision, "vision of landmarks, ball and teammates");
  }
};

// One hidden state of the network: shifted-gamma latency and a loss probability (docs/thesis.md §3).
struct LinkStateParams {
  double latency_min = 0.020;   ///< s, the shift of the gamma
  double latency_mean = 0.035;  ///< s
  double latency_sd = 0.010;    ///< s
  double loss = 0.05;           ///< probability that a message is lost

  // The gamma part needs a positive mean: shape and scale divide by mean - min (docs/thesis.md §3). The one
  // relation between the keys that their ranges cannot state; checked by the scenario loader and
  // the network alike.
  bool latency_mean_exceeds_min() const { return latency_mean > latency_min; }
  double gamma_shape() const {
    const double m = (latency_mean - latency_min) / latency_sd;
    return m * m;
  }
  double gamma_scale() const { return latency_sd * latency_sd / (latency_mean - latency_min); }

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("latency_min", s.latency_min, "minimum latency (gamma shift), s", Range::non_negative(1e3));
    v("latency_mean", s.latency_mean, "mean latency, s; must exceed latency_min", Range::positive(1e3));
    v("latency_sd", s.latency_sd, "standard deviation of latency, s", Range::positive(1e3));
    v("loss", s.loss, "loss probability", Range::probability());
  }
};

// A measured trace replayed as the network (network.model: trace; comms/trace.hpp, docs/network.md):
// one row per measured message, its latency or its loss.
struct TraceParams {
  // The CSV file: a path relative to the scenario file's folder (to the working folder for --set),
  // written made absolute.
  std::string file;
  TraceUnit unit = TraceUnit::s;  ///< of the file's latency and send_time columns

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("file", s.file, "CSV of measured messages: latency (empty or lost: lost), optional send_time and link");
    v("unit", s.unit, "unit of the file's latency and send_time columns: s or ms");
  }
};

// Stations that load the WiFi channel under network.model ns3: a crowded venue.
struct BackgroundParams {
  int stations = 0;       ///< how many; on a circle around the field, `distance` outside its walls' corners
  double rate = 100.0;    ///< broadcasts per second of each, Poisson
  int bytes = 1000;       ///< UDP payload of each broadcast
  double distance = 2.0;  ///< m

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("stations", s.stations, "background stations loading the channel", Range{0.0, 500.0});
    v("rate", s.rate, "broadcasts per second of each background station (Poisson)", Range::positive(1e5));
    v("bytes", s.bytes, "UDP payload of each background broadcast, bytes", Range{8.0, 65000.0});
    v("distance", s.distance, "how far outside the walls' corners the stations stand, m", Range::non_negative(1e4));
  }
};

// The 802.11n WiFi of network.model ns3 (comms/ns3_network.hpp, docs/network.md).
struct Ns3Params {
  WifiMode mode = WifiMode::adhoc;
  Vec2 access_point{0.0, -4.0};     ///< m, field frame: mode access_point (default: the thesis world's side wall)
  double tx_power = 16.0206;        ///< dBm (ns-3's default)
  double path_loss_exponent = 3.0;  ///< log-distance path loss
  double reference_loss = 40.046;   ///< dB at 1 m: free space at 2.412 GHz, the channel the stations use
  Fading fading = Fading::none;     ///< rayleigh: Nakagami m = 1 on top of the path loss
  double antenna_height = 0.5;      ///< m, of every station
  double jitter = 0.001;            ///< s: a message leaves within this long after its period tick
  double timeout = 1.0;             ///< s: a message not delivered by then is lost
  BackgroundParams background;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("mode", s.mode, "adhoc: stations talk directly; access_point: through one access point");
    v("access_point", s.access_point, "mode access_point: its position [x, y] in the field frame, m", Range{-1e4, 1e4});
    v("tx_power", s.tx_power, "transmit power of every station, dBm", Range{-50.0, 50.0});
    v("path_loss_exponent", s.path_loss_exponent, "log-distance path loss exponent", Range{1.0, 8.0});
    v("reference_loss", s.reference_loss, "path loss at 1 m, dB", Range{0.0, 200.0});
    v("fading", s.fading, "none, or rayleigh: Nakagami m = 1 fading on top of the path loss");
    v("antenna_height", s.antenna_height, "height of every antenna, m", Range{0.0, 100.0});
    v("jitter", s.jitter, "a message leaves within this long after its period tick, s", Range{0.0, 1.0});
    v("timeout", s.timeout, "a message not delivered this long after it was sent is lost, s", Range{0.01, 100.0});
    v("background", s.background, "stations loading the channel");
  }
};

struct NetworkParams {
  // hidden_markov: the thesis's two-state chain below; trace: replay the measured messages of
  // `trace`; ns3: an 802.11n WiFi simulated by ns-3 (`ns3`). The chain's keys are unused by the
  // other two.
  NetworkModel model = NetworkModel::hidden_markov;
  NetworkCondition condition = NetworkCondition::good;  ///< stationary good fraction 0.8 / 0.5 / 0.2, or good_fraction
  double good_fraction = 0.8;                           ///< used when condition is custom
  double mean_bad_dwell = 1.0;                          ///< s: mean time in the bad state (thesis silent)
  LinkSharing links = LinkSharing::shared;  ///< shared: one state for all links; per_link: one per ordered pair
  LinkStateParams good;
  LinkStateParams bad{0.150, 0.300, 0.100, 0.65};
  TraceParams trace;  ///< model trace only; written only then
  Ns3Params ns3;      ///< model ns3 only; written only then

  // The stationary fraction of time in the good state that `condition` stands for.
  double stationary_good_fraction() const {
    switch (condition) {
      case NetworkCondition::good:
        return 0.8;
      case NetworkCondition::medium:
        return 0.5;
      case NetworkCondition::bad:
        return 0.2;
      case NetworkCondition::custom:
        break;
    }
    return good_fraction;
  }

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("model", s.model,
      "hidden_markov: the two-state chain (thesis); trace: measured messages (network.trace); ns3: WiFi in ns-3");
    v("condition", s.condition,
      "network condition: good 80 %, medium 50 %, bad 20 % of time in the good state, or custom (good_fraction)");
    v("good_fraction", s.good_fraction, "stationary fraction of time in the good state when condition is custom",
      Range::probability());
    v("mean_bad_dwell", s.mean_bad_dwell, "mean time spent in the bad state, s", Range{1e-3, 1e6});
    v("links", s.links, "one hidden state shared by all links, or one per link");
    v("good", s.good, "the good state");
    v("bad", s.bad, "the bad state");
    v("trace", s.trace, "model trace: the measured messages to replay");
    v("ns3", s.ns3, "model ns3: the 802.11n WiFi simulated by ns-3");
  }
};

// A scripted fault, for reliability studies: at time t, teleport a robot or the ball (a kidnapped
// robot, a ball moved by hand), or hide an object from every robot's vision for a while.
struct EventSpec {
  double t = 0.0;  ///< s of simulated time
  EventKind kind = EventKind::teleport;
  std::string object;     ///< a robot's name or ball
  Pose2 to;               ///< teleport: the new pose (the ball's theta is ignored), m and rad
  double duration = 0.0;  ///< hide: for how long, s

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("t", s.t, "when, s of simulated time", Range::non_negative(1e6));
    v("kind", s.kind, "teleport: move the object to `to`, at rest; hide: nobody sees it for `duration`");
    v("object", s.object, "a robot's name or ball");
    v("to", s.to, "teleport: the new pose [x, y, theta], m, m, rad", Range{-1000.0, 1000.0});
    v("duration", s.duration, "hide: how long, s", Range::non_negative(1e6));
  }
};

// How the opponents' tracks are scored as a set (eval/gospa.hpp): GOSPA's cut-off c and order p,
// which OSPA takes too; the replay marks an opponent no track comes within c of. GOSPA's alpha is
// 2, the one value for which it splits into localization, missed and false parts.
struct GospaParams {
  double cutoff = 1.0;  ///< m: c, the distance past which a track counts as missing its target
  double order = 2.0;   ///< p

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("cutoff", s.cutoff, "GOSPA's and OSPA's cut-off c, m", Range{0.0, 100.0, true, false});
    v("order", s.order, "GOSPA's and OSPA's order p", Range{1.0, 100.0});
  }
};

struct EvaluationParams {
  double inertia_ratio = 0.4;  ///< I/M in units of r^2 for pose and twist distances (docs/thesis.md §6)
  GospaParams gospa;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("inertia_ratio", s.inertia_ratio, "I/M of the robot in units of radius^2, for pose and twist errors",
      Range{0.0, 10.0});
    v("gospa", s.gospa, "how the opponents' tracks are scored as a set (GOSPA, OSPA)");
  }
};

// A whole scenario: everything one run depends on besides the record level and the output folder.
struct Scenario {
  std::uint64_t seed = 1;       ///< master seed: every random stream derives from it
  double duration = 180.0;      ///< s of simulated time (the thesis's 3-minute runs)
  double period = 0.03;         ///< s: sensors, world models and reports (docs/thesis.md §1)
  double physics_step = 0.005;  ///< s: Box2D step; the period must be a whole multiple of it
  FieldParams field;
  RobotsParams robots;
  // The opposing team: bodies on the field like the robots, moved by the same planner with their
  // own parameters, but with no world model and no messages. None in the thesis world.
  RobotsParams opponents = RobotsParams::no_team();
  BallParams ball;
  SensorsParams sensors;
  NetworkParams network;
  EstimatorParams estimators;
  EvaluationParams evaluation;
  std::vector<EventSpec> events;  ///< scripted faults, none in the thesis world
  // Each plugin's own parameters: plugins.NAME.KEY, NAME a variant or opponent tracker a plugin
  // registers (checked by the plugin, sim/plugins.hpp); none in the thesis world, and a scenario
  // without any is written without the section.
  std::map<std::string, PluginParams> plugins;
  // Where each plugins.NAME.KEY was given ("file:line:col"), for the plugin's refusals; not part
  // of the scenario's text.
  std::map<std::string, std::string> plugin_param_sources;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v("seed", s.seed, "master seed of every random stream", Range{0.0, 18446744073709551615.0});
    v("duration", s.duration, "simulated time of the run, s", Range{0.0, 1e6, true, false});
    v("period", s.period, "period of sensors, world models and reports, s", Range{1e-4, 10.0});
    v("physics_step", s.physics_step, "physics time step, s; divides the period", Range{1e-5, 0.1});
    v("field", s.field, "the field and its walls");
    v("robots", s.robots, "the team and its motion");
    v("opponents", s.opponents, "the opposing team: no world model, no messages; keys left out take robots' values");
    v("ball", s.ball, "the ball");
    v("sensors", s.sensors, "each robot's sensors");
    v("network", s.network, "the network between teammates");
    v("estimators", s.estimators, "each robot's world model");
    v("evaluation", s.evaluation, "how estimates are scored");
    v("events", s.events, "scripted faults: teleports and hidden objects");
    v("plugins", s.plugins, "each plugin's own parameters, by the variant or tracker name it registers");
  }
};

}  // namespace wmsim
