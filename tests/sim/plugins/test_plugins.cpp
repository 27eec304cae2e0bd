// World models that misbehave on purpose, for the end-to-end tests of plugin failures, and one
// that behaves: each variant's name says what it does.
#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <stdexcept>
#include <thread>

#include "wmsim/world_model.hpp"

namespace {

using namespace wmsim;

enum class Fault { none, throws, nan, far, slow, crash };

// Dead reckoning from odometry; the ball at its last own sighting. After 1 s of simulated time,
// the fault.
class Faulty final : public WorldModelInterface {
 public:
  Faulty(const WorldModelContext& c, Fault f) : pose_(c.setup.initial_pose), fault_(f), n_(c.setup.n_robots) {}
  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) override {
    pose_ = compose(pose_, frame.odometry);
    t_ = frame.t;
    if (frame.ball_seen) {
      ball_ = to_parent(pose_, frame.ball);
      seen_ = true;
    }
    if (t_ > kNsPerSecond) {
      if (fault_ == Fault::throws) throw std::runtime_error("the filter diverged (on purpose)");
      if (fault_ == Fault::slow) std::this_thread::sleep_for(std::chrono::milliseconds(1000));
      if (fault_ == Fault::crash) std::raise(SIGSEGV);
    }
    broadcast.pose = pose_;
  }
  void on_message(const TeammateMessage&) override {}
  void report(TimeNs, Report& out) override {
    out.self = {};
    out.self.pose = pose_;
    out.self.valid = true;
    out.self.data_t = t_;
    out.teammates.assign(static_cast<std::size_t>(n_), ObjectEstimate{});
    out.ball = {};
    out.ball.valid = seen_;
    out.ball.pose.p = ball_;
    if (t_ > kNsPerSecond && fault_ == Fault::nan) out.self.pose.p.x = std::numeric_limits<double>::quiet_NaN();
    if (t_ > kNsPerSecond && fault_ == Fault::far) out.ball.pose.p = {500.0, 0.0};
  }

 private:
  Pose2 pose_;
  Vec2 ball_;
  bool seen_ = false;
  TimeNs t_ = 0;
  Fault fault_;
  int n_;
};

// An opponent tracker for the built-in world models: the own newest look's sightings, each a track
// numbered by its place in the look.
class LastSightings final : public OpponentTracker {
 public:
  explicit LastSightings(bool throws = false) : throws_(throws) {}
  void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings, bool own) override {
    if (throws_ && t > kNsPerSecond) throw std::runtime_error("lost track of its tracks (on purpose)");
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
  bool throws_;
  TimeNs t_ = 0;
  std::vector<Vec2> last_;
};

void register_all(PluginRegistry& r) {
  r.add_opponent_tracker({"LastSightings", "test plugin: the newest own sightings",
                          [](const OpponentTrackerContext&) { return std::make_unique<LastSightings>(); }});
  r.add_opponent_tracker({"ThrowingTracker", "test plugin: throws after 1 s",
                          [](const OpponentTrackerContext&) { return std::make_unique<LastSightings>(true); }});
  const std::pair<const char*, Fault> faults[] = {{"DeadReckoning", Fault::none}, {"Throws", Fault::throws},
                                                  {"NaN", Fault::nan},           {"Far", Fault::far},
                                                  {"Slow", Fault::slow},         {"Crash", Fault::crash}};
  for (const auto& [name, fault] : faults) {
    const Fault f = fault;
    r.add_world_model({name, std::string("test plugin: ") + name,
                       [f](const WorldModelContext& c) { return std::make_unique<Faulty>(c, f); }});
  }
}

}  // namespace

WMSIM_PLUGIN(register_all)
