#pragma once
// wmsim's world-model interface: what one robot's world model is given and what it answers, and
// what a plugin registers. The built-in variants are built on it (estimators/world_model.hpp) and
// so is every plugin (docs/plugins.md): a C++ shared library loaded with --plugin PATH.so registers
// whole world models, single components (wmsim/components.hpp) and variants composed of them, and
// they are chosen by name like the built-in ones. The public headers (wmsim/) include nothing of
// wmsim's internals; a plugin links nothing of wmsim: what it uses of the built-ins, wmsim builds
// for it (WorldModelContext::make_variant, a variant line).
//
// A world model is called, for its robot, in this order within each period of setup.period_s:
// the messages that arrived since the previous period (on_message, in arrival order), then the
// own sensor frame (on_sensor_frame, which fills the broadcast), then report(). A world model is
// never called from two threads at once; a built-in one's calls may come from different threads
// one after the other (`run --threads`), a plugin's all come from one. The world model must be
// deterministic given setup.seed: draw only from random streams seeded from it, and share no
// mutable state with the other robots' models.

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "wmsim/components.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

// Raised whenever a public header (wmsim/) changes: a plugin built against another version is
// refused when it is loaded. tests/interface_test.py holds it to the headers' text
// (wmsim/interface.sha256); its history is in docs/plugins.md.
inline constexpr int kWorldModelInterfaceVersion = 6;

struct Report {
  ObjectEstimate self;
  std::vector<ObjectEstimate> teammates;  ///< indexed by RobotId; the own slot is not valid
  ObjectEstimate ball;
  std::vector<OpponentTrack> opponents;  ///< the opponents as a set: every track the model reports
};

// One robot's world model.
class WorldModelInterface {
 public:
  virtual ~WorldModelInterface() = default;

  // The own sensor frame (frame.robot == setup.self, stamps strictly increasing): odometry in the
  // robot frame of the previous period, the compass, and the unlabeled, shuffled vision
  // detections in the robot frame. Fills `broadcast` (sender and stamp are set by wmsim: the
  // model fills pose, twist, the ball sighting and, if it likes, the rest).
  virtual void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) = 0;
  // A teammate's broadcast, when the network delivers it (late, out of order, or never).
  virtual void on_message(const TeammateMessage& message) = 0;
  // Every object's estimate at `now`: the own pose and twist, each teammate's (out.teammates has
  // one slot per robot; the own slot stays invalid), the ball's and the opponents', each with its
  // covariance if `with_covariance` (every run of wmsim asks for them: consistency.csv scores
  // them; a caller of its own, a benchmark, may not). `out` keeps its capacity between calls.
  virtual void report(TimeNs now, bool with_covariance, Report& out) = 0;
  // The particles of its particle clouds, if any (record level particles and the replay).
  virtual void particles(std::vector<ParticleSample>& out) const { out.clear(); }
  // Appends its counts (Counter): the built-in world models count frames, messages, late data...
  virtual void add_counters(Counters&) const {}
};

// A plugin's check of its own parameters (the scenario's plugins.NAME section, a key -> YAML text
// map, PluginParams of wmsim/types.hpp), called before any run starts, with an empty section when
// the scenario has none for a name the run uses: it throws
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

// What a plugin's whole world model is made from. The references are valid during the factory
// call only: a model copies what it keeps.
struct WorldModelContext {
  const WorldModelSetup& setup;
  const AssumedSensorModel& sensor_model;  ///< the scenario's estimators.sensor_model
  const PluginParams& params;              ///< its plugins.VARIANT section, accepted by its check_params
  const std::string& variant;              ///< the name it was asked for
  // The world model of another registered variant (built-in or a plugin's) for the same robot,
  // with the scenario's estimators.* parameters: a plugin that refines a built-in wraps it. It may
  // be kept and called later; asked for the plugin's own variant, it refuses (InputError).
  std::function<std::unique_ptr<WorldModelInterface>(const std::string& variant)> make_variant;
};

// One thing a plugin offers under a name (1 to 32 letters, digits or '_'): a whole world model
// (a variant), or a component for estimators.localization, .ball, .teammates or .opponents.
template <class Interface, class Context>
struct Registration {
  std::string name;
  std::string description;  ///< one line, for `wmsim variants` and `wmsim components`
  std::function<std::unique_ptr<Interface>(const Context&)> make;
  // The check of its plugins.NAME section; empty: it takes no parameters (a section is refused).
  PluginParamCheck check_params = {};
};

using WorldModelRegistration = Registration<WorldModelInterface, WorldModelContext>;
using LocalizerRegistration = Registration<Localizer, ComponentSetup>;
using BallTrackerRegistration = Registration<BallTracker, ComponentSetup>;
using TeammateTrackerRegistration = Registration<TeammateTracker, ComponentSetup>;
using OpponentTrackerRegistration = Registration<OpponentTracker, ComponentSetup>;

// A variant line: a variant composed of registered components (built-in or a plugin's), those of
// variant `like` except the ones it names. Its time compensation and walls are `like`'s.
struct VariantRegistration {
  std::string name;
  std::string description;                                   ///< one line
  std::string like = "T";                                    ///< a built-in variant
  std::string localization = {}, ball = {}, teammates = {};  ///< empty: as `like` has it
};

// What a plugin's entry point registers with.
class PluginRegistry {
 public:
  virtual ~PluginRegistry() = default;
  virtual void add(WorldModelRegistration registration) = 0;
  virtual void add(LocalizerRegistration registration) = 0;
  virtual void add(BallTrackerRegistration registration) = 0;
  virtual void add(TeammateTrackerRegistration registration) = 0;
  virtual void add(OpponentTrackerRegistration registration) = 0;
  virtual void add(VariantRegistration registration) = 0;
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
