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
        offset_(f == Fault::tunable ? param_number(c.plugin_params(), "offset", 0.0) : 0.0) {}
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
  void report(TimeNs, Report& out) override {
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

void register_all(PluginRegistry& r) {
  r.add_opponent_tracker({"LastSightings", "test plugin: the newest own sightings",
                          [](const OpponentTrackerContext&) { return std::make_unique<LastSightings>(); }});
  r.add_world_model({"NullFactory", "test plugin: its factory makes nothing",
                     [](const WorldModelContext&) -> std::unique_ptr<WorldModelInterface> { return nullptr; }});
  r.add_world_model({"FactoryThrows", "test plugin: its factory throws",
                     [](const WorldModelContext&) -> std::unique_ptr<WorldModelInterface> {
                       throw std::runtime_error("no map for this field (on purpose)");
                     }});
  r.add_opponent_tracker({"HangingTracker", "test plugin: its look never returns after 1 s",
                          [](const OpponentTrackerContext&) { return std::make_unique<LastSightings>(false, true); }});
  r.add_opponent_tracker({"ThrowingTracker", "test plugin: throws after 1 s",
                          [](const OpponentTrackerContext&) { return std::make_unique<LastSightings>(true); }});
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
  r.add_world_model({"Tunable", "test plugin: dead reckoning, its x moved by plugins.Tunable.offset (0 to 5 m)",
                     [](const WorldModelContext& c) { return std::make_unique<Faulty>(c, Fault::tunable); },
                     [](const PluginParams& p) {
                       param_keys(p, {"offset"});
                       param_number(p, "offset", 0.0, 0.0, 5.0);
                     }});
  for (const auto& [name, fault] : faults) {
    const Fault f = fault;
    r.add_world_model({name, std::string("test plugin: ") + name,
                       [f](const WorldModelContext& c) { return std::make_unique<Faulty>(c, f); }});
  }
}

}  // namespace

WMSIM_PLUGIN(register_all)
