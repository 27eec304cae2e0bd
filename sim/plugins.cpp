#include "sim/plugins.hpp"

#include <dlfcn.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <filesystem>

#include "base/errors.hpp"
#include "estimators/components.hpp"
#include "estimators/world_model.hpp"
#include "model/variants.hpp"
#include "sim/provenance.hpp"
#include "sim/supervisor.hpp"

namespace wmsim {

namespace {

// What each plugin registered: the whole world models by variant name, and every other name it
// registered (a component or a variant line) with its role and its check of plugins.NAME.
std::map<std::string, std::string>& variant_plugins() {
  static std::map<std::string, std::string> m;
  return m;
}

struct Owned {
  std::string role;  ///< PluginUse::role
  std::string plugin;
  PluginParamCheck check;
};
std::map<std::string, Owned>& owned_names() {
  static std::map<std::string, Owned> m;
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

// Where a plugin's component runs, for its messages: the plugin, the component, the robot.
struct Site {
  std::string where;  ///< "plugin P: ball tracker NAME, robot R"
  int site = -1;      ///< its watch site (sim/supervisor.hpp)

  std::string at(TimeNs t, const std::string& call) const {
    char time[32];
    std::snprintf(time, sizeof time, "%.3f", to_seconds(t));
    return where + ", t = " + time + " s, " + call;
  }
  // Runs a call of the component: whatever it throws is the plugin's failure.
  template <class F>
  void call(TimeNs t, const char* name, F&& f) const {
    const WatchedCall watched(site, name, t);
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
  template <class... D>
  void finite(TimeNs t, const std::string& what, D... values) const {
    for (double x : {values...}) {
      if (!std::isfinite(x)) throw PluginError(at(t, what) + ": not a finite number");
    }
  }
  void finite(TimeNs t, const std::string& what, const Covariance& c) const {
    finite(t, what + " covariance", c.xx, c.xy, c.yy, c.theta, c.xtheta, c.ytheta, c.vxvx, c.vxvy, c.vyvy, c.omega);
  }
  void finite(TimeNs t, const std::string& what, const ObjectEstimate& e) const {
    if (!e.valid) return;
    finite(t, what, e.pose.p.x, e.pose.p.y, e.pose.theta, e.velocity_in_field.x, e.velocity_in_field.y, e.omega);
    if (e.has_covariance) finite(t, what, e.covariance);
  }
};

// A plugin's components, as the built-in world models use them: whatever they throw, and any
// estimate they give that is not finite, is the plugin's failure (a PluginError naming the
// plugin, the component, the robot, the time and the call), never wmsim's.
class GuardedLocalizer final : public Localizer {
 public:
  GuardedLocalizer(std::unique_ptr<Localizer> c, Site s) : c_(std::move(c)), s_(std::move(s)) {}
  void update(const SensorFrame& frame, bool first, double dt, TimeNs start) override {
    s_.call(frame.t, "update", [&] { c_->update(frame, first, dt, start); });
    const SelfEstimate* e = nullptr;
    s_.call(frame.t, "estimate", [&] { e = &c_->estimate(); });
    s_.finite(frame.t, "estimate", e->pose.p.x, e->pose.p.y, e->pose.theta, e->twist.v.x, e->twist.v.y, e->twist.omega);
    t_ = frame.t;
  }
  const SelfEstimate& estimate() const override { return c_->estimate(); }
  Covariance covariance() const override {
    Covariance c;
    s_.call(t_, "covariance", [&] { c = c_->covariance(); });
    s_.finite(t_, "covariance", c);
    return c;
  }
  void particles(std::vector<ParticleSample>& out) const override {
    s_.call(t_, "particles", [&] { c_->particles(out); });
  }
  void add_counters(Counters& out) const override { c_->add_counters(out); }

 private:
  std::unique_ptr<Localizer> c_;
  Site s_;
  TimeNs t_ = 0;
};

class GuardedBall final : public BallTracker {
 public:
  GuardedBall(std::unique_ptr<BallTracker> c, Site s) : c_(std::move(c)), s_(std::move(s)) {}
  void take(TimeNs t, const Pose2& observer, bool seen, Vec2 ball) override {
    s_.call(t, "take", [&] { c_->take(t, observer, seen, ball); });
    t_ = std::max(t_, t);
  }
  void message(const TeammateMessage& m) override {
    s_.call(m.stamp, "message", [&] { c_->message(m); });
  }
  bool wants_occluders() const override {
    bool wants = false;
    s_.call(t_, "wants_occluders", [&] { wants = c_->wants_occluders(); });
    return wants;
  }
  void occluders(const std::vector<Vec2>& robots) override {
    s_.call(t_, "occluders", [&] { c_->occluders(robots); });
  }
  bool full_covariance(std::array<double, 16>& P) const override {
    bool has = false;
    s_.call(t_, "full_covariance", [&] { has = c_->full_covariance(P); });
    if (has) {
      for (double x : P) s_.finite(t_, "full_covariance", x);
    }
    return has;
  }
  double process_noise() const override {
    double q = 0.0;
    s_.call(t_, "process_noise", [&] { q = c_->process_noise(); });
    s_.finite(t_, "process_noise", q);
    return q;
  }
  bool fuses_beliefs() const override {
    bool fuses = false;
    s_.call(t_, "fuses_beliefs", [&] { fuses = c_->fuses_beliefs(); });
    return fuses;
  }
  ObjectEstimate estimate(bool with_covariance) const override {
    ObjectEstimate e;
    s_.call(t_, "estimate", [&] { e = c_->estimate(with_covariance); });
    s_.finite(t_, "estimate", e);
    return e;
  }
  void particles(std::vector<ParticleSample>& out) const override {
    s_.call(t_, "particles", [&] { c_->particles(out); });
  }
  void add_counters(Counters& out) const override { c_->add_counters(out); }

 private:
  std::unique_ptr<BallTracker> c_;
  Site s_;
  TimeNs t_ = 0;  ///< newest data time given, for the messages
};

class GuardedTeammates final : public TeammateTracker {
 public:
  GuardedTeammates(std::unique_ptr<TeammateTracker> c, Site s) : c_(std::move(c)), s_(std::move(s)) {}
  void message(const TeammateMessage& m) override {
    s_.call(m.stamp, "message", [&] { c_->message(m); });
  }
  void sightings(const SensorFrame& frame, const Pose2& self) override {
    s_.call(frame.t, "sightings", [&] { c_->sightings(frame, self); });
    t_ = frame.t;
  }
  bool estimate(RobotId j, Pose2& pose, Twist2& twist, TimeNs& t, Covariance* covariance) const override {
    bool valid = false;
    s_.call(t_, "estimate", [&] { valid = c_->estimate(j, pose, twist, t, covariance); });
    if (valid) {
      const std::string what = "estimate (teammate " + std::to_string(j) + ")";
      s_.finite(t_, what, pose.p.x, pose.p.y, pose.theta, twist.v.x, twist.v.y, twist.omega);
      if (covariance) s_.finite(t_, what, *covariance);
    }
    return valid;
  }
  void particles(std::vector<ParticleSample>& out) const override {
    s_.call(t_, "particles", [&] { c_->particles(out); });
  }
  void add_counters(Counters& out) const override { c_->add_counters(out); }

 private:
  std::unique_ptr<TeammateTracker> c_;
  Site s_;
  TimeNs t_ = 0;
};

class GuardedOpponents final : public OpponentTracker {
 public:
  GuardedOpponents(std::unique_ptr<OpponentTracker> c, Site s) : c_(std::move(c)), s_(std::move(s)) {}
  void look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings, bool own) override {
    s_.call(t, "look", [&] { c_->look(t, observer, sightings, own); });
  }
  void report(TimeNs now, bool predict, bool with_covariance, std::vector<OpponentTrack>& out) const override {
    s_.call(now, "report", [&] { c_->report(now, predict, with_covariance, out); });
    for (const OpponentTrack& o : out) s_.finite(now, "report (track " + std::to_string(o.id) + ")", o.estimate);
  }
  void add_counters(Counters& out) const override { c_->add_counters(out); }

 private:
  std::unique_ptr<OpponentTracker> c_;
  Site s_;
};

template <class Interface>
struct Guarded;
template <>
struct Guarded<Localizer> {
  using type = GuardedLocalizer;
  static constexpr const char* role = "localizer";
  static constexpr const char* kind = "localizer";
};
template <>
struct Guarded<BallTracker> {
  using type = GuardedBall;
  static constexpr const char* role = "ball_tracker";
  static constexpr const char* kind = "ball tracker";
};
template <>
struct Guarded<TeammateTracker> {
  using type = GuardedTeammates;
  static constexpr const char* role = "teammate_tracker";
  static constexpr const char* kind = "teammate tracker";
};
template <>
struct Guarded<OpponentTracker> {
  using type = GuardedOpponents;
  static constexpr const char* role = "opponent_tracker";
  static constexpr const char* kind = "opponent tracker";
};

// Every name a plugin registers addresses its plugins.NAME section: one owner each, and no
// built-in's name of any kind (so no name means two things), nor "preset".
void claim(const std::string& path, const std::string& name, const char* role, const PluginParamCheck& check) {
  if (name == "preset" || find_component(localizers(), name) || find_component(ball_trackers(), name) ||
      find_component(teammate_trackers(), name) || find_component(opponent_trackers(), name) ||
      (find_variant(name) && owned_names().find(name) == owned_names().end())) {
    throw PluginError("plugin " + path + ": " + name + " is the name of a built-in" +
                      (name == "preset" ? " choice" : " variant or component") + "; give it another");
  }
  const auto it = owned_names().find(name);
  if (it != owned_names().end()) {
    throw PluginError("plugin " + path + ": " + name + " is registered already (a " + it->second.role + " of plugin " +
                      it->second.plugin + ")");
  }
  owned_names()[name] = {role, path, check};
}

class Registry final : public PluginRegistry {
 public:
  explicit Registry(std::string path) : path_(std::move(path)) {}
  void add(WorldModelRegistration r) override { register_plugin_world_model(path_, std::move(r)); }
  void add(LocalizerRegistration r) override { add_component(std::move(r)); }
  void add(BallTrackerRegistration r) override { add_component(std::move(r)); }
  void add(TeammateTrackerRegistration r) override { add_component(std::move(r)); }
  void add(OpponentTrackerRegistration r) override { add_component(std::move(r)); }
  void add(VariantRegistration r) override {
    claim(path_, r.name, "variant", {});
    try {
      register_variant_line(r);
    } catch (const InputError& e) {
      owned_names().erase(r.name);
      throw PluginError("plugin " + path_ + ": " + e.what());
    }
  }

 private:
  template <class Interface>
  void add_component(Registration<Interface, ComponentSetup> r) {
    using G = Guarded<Interface>;
    if (!r.make) throw PluginError("plugin " + path_ + ": " + G::kind + " " + r.name + ": no factory");
    claim(path_, r.name, G::role, r.check_params);
    ComponentEntry<Interface> entry(
        r.name, r.description,
        [make = std::move(r.make), name = r.name, path = path_](const ComponentContext& c,
                                                                Rng& rng) -> std::unique_ptr<Interface> {
          const auto self = static_cast<std::size_t>(c.setup.self);
          const std::string robot =
              self < c.setup.team_names.size() ? c.setup.team_names[self] : std::to_string(c.setup.self);
          const std::string where = "plugin " + path + ": " + G::kind + " " + name + ", robot " + robot;
          Site site{where, watch_site(path, std::string(G::kind) + " " + name, robot)};
          std::unique_ptr<Interface> made;
          site.call(0, "its factory", [&] { made = make(c.for_plugin(name, rng)); });
          if (!made) throw PluginError(where + ": its factory made nothing (a null pointer)");
          return std::make_unique<typename G::type>(std::move(made), std::move(site));
        },
        r.check_params);
    try {
      register_component(std::move(entry));
    } catch (const InputError& e) {
      owned_names().erase(r.name);
      throw PluginError("plugin " + path_ + ": " + e.what());
    }
  }

  std::string path_;
};

PythonPluginLoader g_python_loader = nullptr;

}  // namespace

void set_python_plugin_loader(PythonPluginLoader loader) { g_python_loader = loader; }

void register_plugin_world_model(const std::string& path, WorldModelRegistration r) {
  const std::string name = r.name;
  claim(path, name, "world_model", r.check_params);
  try {
    register_world_model(std::move(r));
  } catch (const InputError& e) {
    owned_names().erase(name);
    throw PluginError("plugin " + path + ": " + e.what());
  }
  variant_plugins()[name] = path;
}

namespace {
void load_plugin_once(const std::string& path);
}  // namespace

void load_plugin(const std::string& path) {
  static std::set<std::string> loaded;
  // A plugin whose loading failed part-way may have registered some names: loading it again would
  // fail on those instead of saying what went wrong, so the first failure is said again.
  static std::map<std::string, std::string> failed;
  if (loaded.count(path)) return;
  if (const auto f = failed.find(path); f != failed.end()) throw PluginError(f->second);
  try {
    load_plugin_once(path);
  } catch (const PluginError& e) {
    failed.emplace(path, e.what());
    throw;
  }
  loaded.insert(path);
}

namespace {

void load_plugin_once(const std::string& path) {
  if (path.size() > 3 && path.compare(path.size() - 3, 3, ".py") == 0) {
    if (!g_python_loader) {
      throw PluginError("plugin " + path +
                        ": this program cannot load Python plugins (a wmsim built with WMSIM_PYTHON=OFF, or a "
                        "program that embeds no Python); load it in a wmsim built with Python or the wmsim module");
    }
    // Hashed before it is run: the module file its variants' runs record.
    record_identity(path, kWorldModelInterfaceVersion);
    g_python_loader(path);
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
  // The library stays loaded for the process's life.
}

}  // namespace

std::string plugin_of(const std::string& variant) {
  const auto it = variant_plugins().find(variant);
  return it == variant_plugins().end() ? std::string() : it->second;
}

std::string registered_by(const std::string& name) {
  const auto it = owned_names().find(name);
  return it == owned_names().end() ? std::string() : it->second.plugin;
}

std::vector<PluginUse> plugins_used(const Scenario& s) {
  std::vector<PluginUse> out;
  const auto use = [&](const std::string& name, const char* role) {
    const auto it = owned_names().find(name);
    if (it != owned_names().end() && it->second.role == role) out.push_back({role, name, it->second.plugin});
  };
  const EstimatorParams& e = s.estimators;
  use(e.variant, "world_model");
  use(e.variant, "variant");
  if (has_components(e.variant)) {
    const Components c = resolve_components(e);
    use(c.localization, "localizer");
    use(c.ball, "ball_tracker");
    use(c.teammates, "teammate_tracker");
  }
  use(e.opponents, "opponent_tracker");
  return out;
}

void check_plugin_params(const Scenario& s) {
  // A name the run uses without a section of its own is checked with an empty one: a plugin that
  // needs a parameter says so as bad input, before the run.
  for (const PluginUse& u : plugins_used(s)) {
    if (s.plugins.count(u.name)) continue;
    const auto owner = owned_names().find(u.name);
    if (owner == owned_names().end() || !owner->second.check) continue;
    try {
      owner->second.check(PluginParams{});
    } catch (const PluginParamError& e) {
      throw InputError("plugins." + u.name + "." + e.key() + ": (not given) is refused by plugin " + u.plugin + ": " +
                       e.what());
    } catch (const std::exception& e) {
      throw PluginError("plugin " + u.plugin + ": " + u.name + ", check_params: threw " + e.what());
    }
  }
  for (const auto& [name, params] : s.plugins) {
    const auto owner = owned_names().find(name);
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
    if (owner == owned_names().end()) {
      std::vector<std::string> names;
      for (const auto& [n, o] : owned_names()) names.push_back(n);
      throw InputError(where(first) + ": no plugin loaded registers a variant or component " + name +
                       (names.empty() ? std::string("; no plugin is loaded (give it with --plugin PATH)")
                                      : "; the loaded plugins register " + Choices(std::move(names)).describe()));
    }
    const std::string& plugin = owner->second.plugin;
    const PluginParamCheck& check = owner->second.check;
    if (!check) {
      if (params.empty()) continue;
      throw InputError(where(first) + ": " + params.begin()->second + " is refused: " + name + " of plugin " + plugin +
                       " takes no parameters");
    }
    try {
      check(params);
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
      : m_(std::move(m)),
        o_(std::move(o)),
        site_{"plugin " + o_.plugin + ": variant " + o_.variant + ", robot " + o_.robot,
              watch_site(o_.plugin, "variant " + o_.variant, o_.robot)} {}

  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) override {
    call(frame.t, "on_sensor_frame", [&] { m_->on_sensor_frame(frame, broadcast); });
    site_.finite(frame.t, "on_sensor_frame (the broadcast)", broadcast.pose.p.x, broadcast.pose.p.y,
                 broadcast.pose.theta, broadcast.twist.v.x, broadcast.twist.v.y, broadcast.twist.omega);
  }
  void on_message(const TeammateMessage& message) override {
    call(message.stamp, "on_message", [&] { m_->on_message(message); });
  }
  void report(TimeNs now, bool with_covariance, Report& out) override {
    call(now, "report", [&] { m_->report(now, with_covariance, out); });
    check(now, "self", out.self);
    for (std::size_t j = 0; j < out.teammates.size(); ++j)
      check(now, "teammate " + std::to_string(j), out.teammates[j]);
    check(now, "ball", out.ball);
    for (const OpponentTrack& o : out.opponents) check(now, "opponent track " + std::to_string(o.id), o.estimate);
  }
  void particles(std::vector<ParticleSample>& out) const override {
    call(0, "particles", [&] { m_->particles(out); });
  }
  void add_counters(Counters& out) const override { m_->add_counters(out); }

 private:
  std::string where(TimeNs t, const std::string& call) const { return site_.at(t, call); }

  // Site::call, with the wall-clock budget of one call and a Python answer's errors as they are.
  template <class F>
  void call(TimeNs t, const char* name, F&& f) const {
    const WatchedCall watched(site_.site, name, t);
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

  void check(TimeNs t, const std::string& object, const ObjectEstimate& e) const {
    if (!e.valid) return;
    const std::string what = "report (" + object + ")";
    site_.finite(t, what, e.pose.p.x, e.pose.p.y, e.pose.theta, e.velocity_in_field.x, e.velocity_in_field.y, e.omega);
    if (std::abs(e.pose.p.x) > o_.field_half_extent_walls.x + 100.0 ||
        std::abs(e.pose.p.y) > o_.field_half_extent_walls.y + 100.0) {
      char b[96];
      std::snprintf(b, sizeof b, ": the estimate [%g, %g] is more than 100 m outside the walls", e.pose.p.x,
                    e.pose.p.y);
      throw PluginError(where(t, what) + b);
    }
    if (e.has_covariance) site_.finite(t, what, e.covariance);
  }

  std::unique_ptr<WorldModelInterface> m_;
  PluginGuardOptions o_;
  Site site_;
};

}  // namespace

std::unique_ptr<WorldModelInterface> guard_plugin_model(std::unique_ptr<WorldModelInterface> model,
                                                        PluginGuardOptions options) {
  return std::make_unique<GuardedModel>(std::move(model), std::move(options));
}

}  // namespace wmsim
