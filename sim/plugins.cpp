#include "sim/plugins.hpp"

#include <dlfcn.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <filesystem>

#include "base/errors.hpp"
#include "estimators/opponent_tracker.hpp"
#include "estimators/world_model.hpp"
#include "sim/provenance.hpp"
#include "sim/supervisor.hpp"

namespace wmsim {

namespace {

std::map<std::string, std::string>& variant_plugins() {
  static std::map<std::string, std::string> m;
  return m;
}

std::map<std::string, std::string>& tracker_plugins() {
  static std::map<std::string, std::string> m;
  return m;
}

// Each loaded plugin's identity, taken when it was loaded (the file a run records is the one
// whose code it ran, even if the file is rebuilt while wmsim runs).
std::map<std::string, PluginIdentity>& plugin_identities() {
  static std::map<std::string, PluginIdentity> m;
  return m;
}

void record_identity(const std::string& path, int interface_version) {
  PluginIdentity id;
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  id.path = ec ? path : abs.lexically_normal().string();
  try {
    id.sha256 = sha256_file(path);
  } catch (const std::exception& e) {
    throw PluginError("plugin " + path + ": " + e.what());
  }
  id.interface_version = interface_version;
  plugin_identities()[path] = std::move(id);
}

// A plugin's opponent tracker, as the built-in world models use it: whatever it throws, and any
// track it reports that is not finite, is the plugin's failure (a PluginError naming the plugin,
// the tracker, the robot, the time and the call), never wmsim's.
class GuardedTracker final : public OpponentTracker {
 public:
  GuardedTracker(std::unique_ptr<OpponentTracker> t, std::string where, int site)
      : t_(std::move(t)), where_(std::move(where)), site_(site) {}
  void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings, bool own) override {
    call(t, "look", [&] { t_->look(t, observer, sightings, own); });
  }
  void report(TimeNs now, bool predict, bool with_covariance, std::vector<OpponentTrack>& out) const override {
    call(now, "report", [&] { t_->report(now, predict, with_covariance, out); });
    for (const OpponentTrack& o : out) {
      const ObjectEstimate& e = o.estimate;
      const Covariance& c = e.covariance;
      for (double x : {e.pose.p.x, e.pose.p.y, e.velocity_in_field.x, e.velocity_in_field.y, c.xx, c.xy, c.yy, c.vxvx,
                       c.vxvy, c.vyvy}) {
        if (!std::isfinite(x))
          throw PluginError(at(now, "report (track " + std::to_string(o.id) + ")") + ": not a finite number");
      }
    }
  }
  void add_counters(WorldModelCounters& c) const override { t_->add_counters(c); }

 private:
  std::string at(TimeNs t, const std::string& call) const {
    char time[32];
    std::snprintf(time, sizeof time, "%.3f", to_seconds(t));
    return where_ + ", t = " + time + " s, " + call;
  }
  template <class F>
  void call(TimeNs t, const char* name, F&& f) const {
    const WatchedCall watched(site_, name, t);
    try {
      f();
    } catch (const PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw PluginError(at(t, name) + ": threw " + e.what());
    } catch (...) {
      throw PluginError(at(t, name) + ": threw an unknown exception");
    }
  }

  std::unique_ptr<OpponentTracker> t_;
  std::string where_;
  int site_;
};

class Registry final : public PluginRegistry {
 public:
  explicit Registry(std::string path) : path_(std::move(path)) {}
  void add_world_model(WorldModelRegistration r) override { register_plugin_world_model(path_, std::move(r)); }
  void add_opponent_tracker(OpponentTrackerRegistration r) override {
    if (r.make) {
      r.make = [make = std::move(r.make), name = r.name,
                path = path_](const OpponentTrackerContext& c) -> std::unique_ptr<OpponentTracker> {
        const auto self = static_cast<std::size_t>(c.setup.self);
        const std::string robot =
            self < c.setup.team_names.size() ? c.setup.team_names[self] : std::to_string(c.setup.self);
        std::unique_ptr<OpponentTracker> t;
        const int site = watch_site(path, "opponent tracker " + name, robot);
        try {
          const WatchedCall watched(site, "its factory", 0);
          t = make(c);
        } catch (const std::exception& e) {
          throw PluginError("plugin " + path + ": opponent tracker " + name + ", robot " + robot +
                            ": its factory threw " + e.what());
        }
        if (!t)
          throw PluginError("plugin " + path + ": opponent tracker " + name + ", robot " + robot +
                            ": its factory made nothing (a null pointer)");
        return std::make_unique<GuardedTracker>(
            std::move(t), "plugin " + path + ": opponent tracker " + name + ", robot " + robot, site);
      };
    }
    const std::string name = r.name;
    try {
      register_opponent_tracker(std::move(r));
    } catch (const InputError& e) {
      throw PluginError("plugin " + path_ + ": " + e.what());
    }
    tracker_plugins()[name] = path_;
  }

 private:
  std::string path_;
};

PythonPluginLoader g_python_loader = nullptr;

}  // namespace

void set_python_plugin_loader(PythonPluginLoader loader) { g_python_loader = loader; }

void register_plugin_world_model(const std::string& path, WorldModelRegistration r) {
  const std::string name = r.name;
  try {
    register_world_model(std::move(r));
  } catch (const InputError& e) {
    throw PluginError("plugin " + path + ": " + e.what());
  }
  variant_plugins()[name] = path;
}

void load_plugin(const std::string& path) {
  static std::set<std::string> loaded;
  if (loaded.count(path)) return;
  if (path.size() > 3 && path.compare(path.size() - 3, 3, ".py") == 0) {
    if (!g_python_loader) {
      throw PluginError("plugin " + path +
                        ": this program cannot load Python plugins (a wmsim built with WMSIM_PYTHON=OFF, or a "
                        "program that embeds no Python); load it in a wmsim built with Python or the wmsim module");
    }
    // Hashed before it is run: the module file its variants' runs record.
    record_identity(path, kWorldModelInterfaceVersion);
    g_python_loader(path);
    loaded.insert(path);
    return;
  }
  // A path without a slash would be searched for in the system's library folders: name it as given.
  const std::string open_path = path.find('/') == std::string::npos ? "./" + path : path;
  void* lib = ::dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* why = ::dlerror();
    throw PluginError("plugin " + path + ": cannot be loaded (" + std::string(why ? why : "unknown reason") + ")");
  }
  auto version = reinterpret_cast<wmsim_plugin_version_fn>(::dlsym(lib, "wmsim_plugin_interface_version"));
  auto reg = reinterpret_cast<wmsim_plugin_register_fn>(::dlsym(lib, "wmsim_plugin_register"));
  if (!version || !reg) {
    throw PluginError("plugin " + path + ": not a wmsim plugin (no " +
                      std::string(!version ? "wmsim_plugin_interface_version" : "wmsim_plugin_register") +
                      "; define both with WMSIM_PLUGIN from wmsim/world_model.hpp)");
  }
  const int v = version();
  if (v != kWorldModelInterfaceVersion) {
    throw PluginError("plugin " + path + ": built for interface version " + std::to_string(v) + ", this wmsim has " +
                      std::to_string(kWorldModelInterfaceVersion) + "; rebuild it against this wmsim's headers");
  }
  record_identity(path, v);
  Registry registry(path);
  try {
    reg(&registry);
  } catch (const PluginError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError("plugin " + path + ": its registration threw: " + e.what());
  } catch (...) {
    throw PluginError("plugin " + path + ": its registration threw an unknown exception");
  }
  loaded.insert(path);  // the library stays loaded for the process's life
}

std::string plugin_of(const std::string& variant) {
  const auto it = variant_plugins().find(variant);
  return it == variant_plugins().end() ? std::string() : it->second;
}

std::string plugin_of_opponent_tracker(const std::string& tracker) {
  const auto it = tracker_plugins().find(tracker);
  return it == tracker_plugins().end() ? std::string() : it->second;
}

void check_plugin_params(const Scenario& s) {
  for (const auto& [name, params] : s.plugins) {
    const std::string model_plugin = plugin_of(name), tracker_plugin = plugin_of_opponent_tracker(name);
    const std::string& plugin = !model_plugin.empty() ? model_plugin : tracker_plugin;
    const std::string section = "plugins." + name;
    // Where a key was given: its file:line:col or its --set option; the section's first key's for
    // a key it does not give.
    const auto where = [&](const std::string& key) {
      auto it = s.plugin_param_sources.find(section + "." + key);
      if (it == s.plugin_param_sources.end()) it = s.plugin_param_sources.lower_bound(section + ".");
      const bool ours = it != s.plugin_param_sources.end() && it->first.rfind(section + ".", 0) == 0;
      return (ours ? it->second + ": " : std::string()) + section + (key.empty() ? "" : "." + key);
    };
    const std::string first = params.empty() ? std::string() : params.begin()->first;
    if (plugin.empty()) {
      std::vector<std::string> names;
      for (const auto& [v, p] : variant_plugins()) names.push_back(v);
      for (const auto& [t, p] : tracker_plugins()) names.push_back(t);
      throw InputError(where(first) + ": no plugin loaded registers a variant or opponent tracker " + name +
                       (names.empty() ? std::string("; no plugin is loaded (give it with --plugin PATH)")
                                      : "; the loaded plugins register " + Choices(std::move(names)).describe()));
    }
    const PluginParamCheck* check = nullptr;
    if (!model_plugin.empty()) {
      if (const WorldModelRegistration* r = find_world_model(name)) check = &r->check_params;
    } else if (const OpponentTrackerRegistration* r = find_opponent_tracker(name)) {
      check = &r->check_params;
    }
    if (!check || !*check) {
      if (params.empty()) continue;
      throw InputError(where(first) + ": " + params.begin()->second + " is refused: " + name + " of plugin " + plugin +
                       " takes no parameters");
    }
    try {
      (*check)(params);
    } catch (const PluginParamError& e) {
      const auto it = params.find(e.key());
      throw InputError(where(e.key()) + ": " + (it == params.end() ? std::string("(not given)") : it->second) +
                       " is refused by plugin " + plugin + ": " + e.what());
    } catch (const std::exception& e) {
      throw PluginError("plugin " + plugin + ": " + name + ", check_params: threw " + e.what());
    } catch (...) {
      throw PluginError("plugin " + plugin + ": " + name + ", check_params: threw an unknown exception");
    }
  }
}

const PluginIdentity* loaded_plugin_identity(const std::string& path) {
  if (path.empty()) return nullptr;
  const auto it = plugin_identities().find(path);
  return it == plugin_identities().end() ? nullptr : &it->second;
}

namespace {

class GuardedModel final : public WorldModelInterface {
 public:
  GuardedModel(std::unique_ptr<WorldModelInterface> m, PluginGuardOptions o)
      : m_(std::move(m)), o_(std::move(o)), site_(watch_site(o_.plugin, "variant " + o_.variant, o_.robot)) {}

  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) override {
    call(frame.t, "on_sensor_frame", [&] { m_->on_sensor_frame(frame, broadcast); });
    check_finite(frame.t, "on_sensor_frame (the broadcast)", broadcast.pose.p.x, broadcast.pose.p.y,
                 broadcast.pose.theta, broadcast.twist.v.x, broadcast.twist.v.y, broadcast.twist.omega);
  }
  void on_message(const TeammateMessage& message) override {
    call(message.stamp, "on_message", [&] { m_->on_message(message); });
  }
  void report(TimeNs now, Report& out) override {
    call(now, "report", [&] { m_->report(now, out); });
    check(now, "self", out.self);
    for (std::size_t j = 0; j < out.teammates.size(); ++j)
      check(now, "teammate " + std::to_string(j), out.teammates[j]);
    check(now, "ball", out.ball);
    for (const OpponentTrack& o : out.opponents) check(now, "opponent track " + std::to_string(o.id), o.estimate);
  }
  void particles(std::vector<ParticleSample>& out) const override {
    call(0, "particles", [&] { m_->particles(out); });
  }
  WorldModelCounters counters() const override { return m_->counters(); }

 private:
  std::string where(TimeNs t, const std::string& call) const {
    char time[32];
    std::snprintf(time, sizeof time, "%.3f", to_seconds(t));
    return "plugin " + o_.plugin + ": variant " + o_.variant + ", robot " + o_.robot + ", t = " + time + " s, " + call;
  }

  template <class F>
  void call(TimeNs t, const char* name, F&& f) const {
    const WatchedCall watched(site_, name, t);
    const auto start = std::chrono::steady_clock::now();  // wall time: never enters a result
    try {
      f();
    } catch (const PluginAnswerError& e) {
      throw PluginError(where(t, name) + ": " + e.what());
    } catch (const std::exception& e) {
      throw PluginError(where(t, name) + ": threw " + e.what());
    } catch (...) {
      throw PluginError(where(t, name) + ": threw an unknown exception");
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (took > o_.call_budget_s) {
      char b[96];
      std::snprintf(b, sizeof b, ": took %.3f s, more than the budget of %g s (--plugin-budget)", took,
                    o_.call_budget_s);
      throw PluginError(where(t, name) + b);
    }
  }

  template <class... D>
  void check_finite(TimeNs t, const std::string& what, D... values) const {
    for (double x : {values...}) {
      if (!std::isfinite(x)) throw PluginError(where(t, what) + ": not a finite number");
    }
  }

  void check(TimeNs t, const std::string& object, const ObjectEstimate& e) const {
    if (!e.valid) return;
    const std::string what = "report (" + object + ")";
    check_finite(t, what, e.pose.p.x, e.pose.p.y, e.pose.theta, e.velocity_in_field.x, e.velocity_in_field.y, e.omega);
    if (std::abs(e.pose.p.x) > o_.field_half_extent_walls.x + 100.0 ||
        std::abs(e.pose.p.y) > o_.field_half_extent_walls.y + 100.0) {
      char b[96];
      std::snprintf(b, sizeof b, ": the estimate [%g, %g] is more than 100 m outside the walls", e.pose.p.x,
                    e.pose.p.y);
      throw PluginError(where(t, what) + b);
    }
    if (e.has_covariance) {
      const Covariance& c = e.covariance;
      check_finite(t, what + " covariance", c.xx, c.xy, c.yy, c.theta, c.vxvx, c.vxvy, c.vyvy, c.omega);
    }
  }

  std::unique_ptr<WorldModelInterface> m_;
  PluginGuardOptions o_;
  int site_;
};

}  // namespace

std::unique_ptr<WorldModelInterface> guard_plugin_model(std::unique_ptr<WorldModelInterface> model,
                                                        PluginGuardOptions options) {
  return std::make_unique<GuardedModel>(std::move(model), std::move(options));
}

}  // namespace wmsim
