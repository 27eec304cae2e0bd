#pragma once
// C++ world-model plugins (wmsim/world_model.hpp): loading a shared library with --plugin, and
// the guard that makes a plugin's failure the plugin's, never a crash of wmsim nor a result that
// looks finished.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/params.hpp"
#include "eval/provenance.hpp"
#include "wmsim/world_model.hpp"

namespace wmsim {

// A plugin failed: it could not be loaded, or a call of its world model threw, returned a
// non-finite estimate or one far outside the walls, or overran its wall-clock budget. The
// message is one line naming the plugin and, for a call, the variant, the robot, the simulated
// time and the call. The command line exits with status 1.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A plugin's answer that breaks the interface (a Python report that is not a dict, an unknown key,
// a missing velocity): thrown by the bridge inside a call, reported by the guard as
// "plugin P: variant V, robot R, t = T s, CALL: its answer ...: <what>".
class PluginAnswerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads the plugin at `path`: a Python module if it ends in .py (sim/python_plugins.hpp), else a
// shared library, and registers its world models as variants. For a library: PluginError
// when it cannot be loaded, lacks wmsim_plugin_interface_version or wmsim_plugin_register, was
// built for another interface version, or its registration throws; loading one path twice is a
// no-op.
void load_plugin(const std::string& path);

// Python plugins need a Python: the wmsim program embeds one and the wmsim Python module runs in
// one; each sets the loader (sim/python_plugins.hpp) before loading plugins. Without it a .py
// plugin is refused with a PluginError.
using PythonPluginLoader = void (*)(const std::string& path);
void set_python_plugin_loader(PythonPluginLoader loader);

// Registers a world model of the plugin at `path` (the C++ and the Python loaders use it):
// PluginError naming the plugin if the name is taken or not allowed.
void register_plugin_world_model(const std::string& path, WorldModelRegistration registration);

// Each plugins.NAME section of the scenario, checked by the plugin that registers NAME (a variant
// or a component) with its check_params: a NAME no loaded plugin registers, a section for
// one that takes no parameters, or a value the plugin refuses is an InputError naming where it
// was given (file:line:col, or the --set option), the key and value, and the plugin's reason;
// anything else the check throws is a PluginError.
void check_plugin_params(const Scenario& scenario);

// The plugin that registered `variant` as a whole world model, or "" for any other.
std::string plugin_of(const std::string& variant);

// The plugin that registered `name` (a variant or a component), or "" for a built-in.
std::string registered_by(const std::string& name);

// A plugin's part in a run: a whole world model (role world_model, named by its variant), a
// variant line (variant), or a component the run's estimators.* name (localizer, ball_tracker,
// teammate_tracker, opponent_tracker).
struct PluginUse {
  std::string role;
  std::string name;
  std::string plugin;  ///< the path it was loaded from
};
// What the plugins contribute to a run of `scenario`, in that order.
std::vector<PluginUse> plugins_used(const Scenario& scenario);
// The identity of the plugin loaded from `path` (its absolute path, the SHA-256 of its file when
// it was loaded, its interface version; role and name empty), or nullptr if none was.
const PluginIdentity* loaded_plugin_identity(const std::string& path);

struct PluginGuardOptions {
  std::string plugin;  ///< the library's path, for messages
  std::string variant;
  std::string robot;             ///< the robot's name
  double call_budget_s = 10.0;   ///< wall-clock limit of one call
  Vec2 field_half_extent_walls;  ///< estimates beyond these + 100 m are refused
};

// Wraps a plugin's world model: every call is timed and its exceptions caught, every report
// checked, and any failure thrown as a PluginError.
std::unique_ptr<WorldModelInterface> guard_plugin_model(std::unique_ptr<WorldModelInterface> model,
                                                        PluginGuardOptions options);

}  // namespace wmsim
