// World models that misbehave on purpose, for the end-to-end tests of plugin failures, and one
// that behaves: each variant's name says what it does.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <thread>

#include "wmsim/world_model.hpp"

namespace {

using namespace wmsim;

enum class Fault {
  none,
  throws,
  nan,
  far,
  slow,
  crash,
  hang,
  exit0,
  terminate,
  overflow,
  hang_report,
  seen_ball_only,
  tunable
};

// Recurses until the stack is gone (the volatile buffer keeps every frame).
int overflow(int depth) {
  if (depth < 0) return 0;  // never: the stack ends first
  volatile char frame[4096];
  frame[0] = static_cast<char>(depth);
  return overflow(depth + 1) + frame[0];
}

// Dead reckoning from odometry; the ball at its last own sighting. After 1 s of simulated time,
// the fault.
class Faulty final : public WorldModelInterface {
 public:
  Faulty(const WorldModelContext& c, Fault f)
      : pose_(c.setup.initial_pose),
        fault_(f),
        n_(c.setup.n_robots),
        // Tunable: its own parameter, plugins.Tunable.offset (m added to its own x).
        offset_(f == Fault::tunable ? param_number(c.params, "offset", 0.0) : 0.0) {}
  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) override {
    pose_ = compose(pose_, frame.odometry);
    t_ = frame.t;
    seen_now_ = frame.ball_seen;
    if (frame.ball_seen) {
      ball_ = to_parent(pose_, frame.ball);
      seen_ = true;
    }
    if (t_ > kNsPerSecond) {
      if (fault_ == Fault::throws) throw std::runtime_error("the filter diverged (on purpose)");
      if (fault_ == Fault::slow) std::this_thread::sleep_for(std::chrono::milliseconds(1000));
      if (fault_ == Fault::crash) std::raise(SIGSEGV);
      if (fault_ == Fault::hang) {
        std::atomic<unsigned> spin{0};
        for (;;) spin.fetch_add(1, std::memory_order_relaxed);
      }
      if (fault_ == Fault::exit0) std::exit(0);
      if (fault_ == Fault::terminate) std::terminate();
      if (fault_ == Fault::overflow) seen_ = overflow(0) != 0;
    }
    broadcast.pose = pose_;
  }
  void on_message(const TeammateMessage&) override {}
  void report(TimeNs, bool, Report& out) override {
    if (t_ > kNsPerSecond && fault_ == Fault::hang_report) {
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    out.self = {};
    out.self.pose = pose_;
    out.self.pose.p.x += offset_;
    out.self.valid = true;
    out.self.data_t = t_;
    out.teammates.assign(static_cast<std::size_t>(n_), ObjectEstimate{});
    out.ball = {};
    // SeenBallOnly: the ball only while it is in sight, an easier score on fewer report times.
    out.ball.valid = fault_ == Fault::seen_ball_only ? seen_now_ : seen_;
    out.ball.pose.p = ball_;
    if (t_ > kNsPerSecond && fault_ == Fault::nan) out.self.pose.p.x = std::numeric_limits<double>::quiet_NaN();
    if (t_ > kNsPerSecond && fault_ == Fault::far) out.ball.pose.p = {500.0, 0.0};
  }

 private:
  Pose2 pose_;
  Vec2 ball_;
  bool seen_ = false, seen_now_ = false;
  TimeNs t_ = 0;
  Fault fault_;
  int n_;
  double offset_;
};

// An opponent tracker for the built-in world models: the own newest look's sightings, each a track
// numbered by its place in the look.
class LastSightings final : public OpponentTracker {
 public:
  explicit LastSightings(bool throws = false, bool hangs = false) : throws_(throws), hangs_(hangs) {}
  void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings, bool own) override {
    if (throws_ && t > kNsPerSecond) throw std::runtime_error("lost track of its tracks (on purpose)");
    while (hangs_ && t > kNsPerSecond) std::this_thread::sleep_for(std::chrono::seconds(1));
    if (!own) return;
    t_ = t;
    last_.clear();
    for (const Vec2& s : sightings) last_.push_back(to_parent(observer, s));
  }
  void report(TimeNs, bool, bool, std::vector<OpponentTrack>& out) const override {
    out.clear();
    for (std::size_t i = 0; i < last_.size(); ++i) {
      OpponentTrack o;
      o.id = i + 1;
      o.estimate.valid = true;
      o.estimate.data_t = t_;
      o.estimate.pose.p = last_[i];
      out.push_back(o);
    }
  }

 private:
  bool throws_, hangs_;
  TimeNs t_ = 0;
  std::vector<Vec2> last_;
};

// A ball tracker: the ball where the newest sighting put it, no velocity; with a fault after 1 s.
enum class BallFault { none, throws, nan };
class LastBall final : public BallTracker {
 public:
  explicit LastBall(BallFault f) : fault_(f) {}
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball) override {
    if (fault_ == BallFault::throws && t > kNsPerSecond) throw std::runtime_error("lost the ball (on purpose)");
    if (!seen || t < e_.data_t) return;
    e_.valid = true;
    e_.data_t = t;
    e_.pose.p = to_parent(observer, ball);
    if (fault_ == BallFault::nan && t > kNsPerSecond) e_.pose.p.x = std::numeric_limits<double>::quiet_NaN();
    ++taken_;
  }
  ObjectEstimate estimate(bool) const override { return e_; }
  void add_counters(Counters& c) const override { add_count(c, "last_ball_taken", taken_); }

 private:
  BallFault fault_;
  ObjectEstimate e_;
  std::uint64_t taken_ = 0;
};

// A localizer: odometry only, with a jitter on x drawn from its own seed (so that a run shows
// whether the seed is its own and the same on every run).
class Odometry final : public Localizer {
 public:
  explicit Odometry(const ComponentSetup& c) : start_(c.setup.initial_pose), jitter_(1e-9 * (c.seed % 1000)) {}
  void update(const SensorFrame& frame, bool first, double, TimeNs start) override {
    if (first) e_ = {start_, {}, start};
    e_.pose = compose(e_.pose, frame.odometry);
    e_.pose.p.x += jitter_;
    e_.t = frame.t;
  }
  const SelfEstimate& estimate() const override { return e_; }
  Covariance covariance() const override { return {0.01, 0.0, 0.01, 0.01, 0.01, 0.0, 0.01, 0.01}; }

 private:
  Pose2 start_;
  double jitter_;
  SelfEstimate e_;
};

void register_all(PluginRegistry& r) {
  r.add(OpponentTrackerRegistration{"LastSightings", "test plugin: the newest own sightings",
                                    [](const ComponentSetup&) { return std::make_unique<LastSightings>(); }});
  r.add(
      WorldModelRegistration{"NullFactory", "test plugin: its factory makes nothing",
                             [](const WorldModelContext&) -> std::unique_ptr<WorldModelInterface> { return nullptr; }});
  r.add(WorldModelRegistration{"FactoryThrows", "test plugin: its factory throws",
                               [](const WorldModelContext&) -> std::unique_ptr<WorldModelInterface> {
                                 throw std::runtime_error("no map for this field (on purpose)");
                               }});
  r.add(
      OpponentTrackerRegistration{"HangingTracker", "test plugin: its look never returns after 1 s",
                                  [](const ComponentSetup&) { return std::make_unique<LastSightings>(false, true); }});
  r.add(OpponentTrackerRegistration{"ThrowingTracker", "test plugin: throws after 1 s",
                                    [](const ComponentSetup&) { return std::make_unique<LastSightings>(true); }});
  // Single components, composed with the built-ins by variant lines.
  r.add(BallTrackerRegistration{"last_sighting", "test plugin: the ball at the newest sighting, no velocity",
                                [](const ComponentSetup&) { return std::make_unique<LastBall>(BallFault::none); }});
  r.add(BallTrackerRegistration{"throwing_ball", "test plugin: a ball tracker that throws after 1 s",
                                [](const ComponentSetup&) { return std::make_unique<LastBall>(BallFault::throws); }});
  r.add(BallTrackerRegistration{"nan_ball", "test plugin: a ball tracker whose estimate is NaN after 1 s",
                                [](const ComponentSetup&) { return std::make_unique<LastBall>(BallFault::nan); }});
  r.add(LocalizerRegistration{"dead_reckoning", "test plugin: odometry only, its own seed's jitter on x",
                              [](const ComponentSetup& c) { return std::make_unique<Odometry>(c); }});
  r.add(VariantRegistration{"TLast", "test plugin: T with the ball at its newest sighting", "T", "", "last_sighting"});
  r.add(VariantRegistration{"TThrows", "test plugin: T with a ball tracker that throws", "T", "", "throwing_ball"});
  r.add(VariantRegistration{"TNaN", "test plugin: T with a NaN ball", "T", "", "nan_ball"});
  r.add(VariantRegistration{"OdoT", "test plugin: T with the plugin's own odometry", "T", "dead_reckoning"});
  // A component that needs a parameter: its check refuses an empty section.
  r.add(BallTrackerRegistration{"needs_gain", "test plugin: the newest sighting; plugins.needs_gain.gain required",
                                [](const ComponentSetup&) { return std::make_unique<LastBall>(BallFault::none); },
                                [](const PluginParams& p) {
                                  param_keys(p, {"gain"});
                                  if (!p.count("gain")) throw PluginParamError("gain", "gain must be given");
                                  param_number(p, "gain", 1.0, 0.0, 10.0);
                                }});
  r.add(VariantRegistration{"TNeedsGain", "test plugin: T with needs_gain", "T", "", "needs_gain"});
  const std::pair<const char*, Fault> faults[] = {{"DeadReckoning", Fault::none},
                                                  {"Throws", Fault::throws},
                                                  {"NaN", Fault::nan},
                                                  {"Far", Fault::far},
                                                  {"Slow", Fault::slow},
                                                  {"Crash", Fault::crash},
                                                  {"Hang", Fault::hang},
                                                  {"ExitZero", Fault::exit0},
                                                  {"Terminate", Fault::terminate},
                                                  {"Overflow", Fault::overflow},
                                                  {"HangInReport", Fault::hang_report},
                                                  {"SeenBallOnly", Fault::seen_ball_only}};
  r.add(WorldModelRegistration{"Tunable",
                               "test plugin: dead reckoning, its x moved by plugins.Tunable.offset (0 to 5 m)",
                               [](const WorldModelContext& c) { return std::make_unique<Faulty>(c, Fault::tunable); },
                               [](const PluginParams& p) {
                                 param_keys(p, {"offset"});
                                 param_number(p, "offset", 0.0, 0.0, 5.0);
                               }});
  for (const auto& [name, fault] : faults) {
    const Fault f = fault;
    r.add(WorldModelRegistration{name, std::string("test plugin: ") + name,
                                 [f](const WorldModelContext& c) { return std::make_unique<Faulty>(c, f); }});
  }
}

}  // namespace

WMSIM_PLUGIN(register_all)
