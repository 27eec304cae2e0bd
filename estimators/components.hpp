#pragma once
// The registry that makes the parts of a world model (wmsim/components.hpp) by name
// (docs/thesis.md §4, §5). A variant (model/variants.hpp) names one localizer, one ball
// tracker and one teammate tracker; `estimators.localization`, `.ball` and `.teammates` override
// single choices by these names. Adding a ball filter is one new file with its class and its
// BuiltinComponent, plus its declaration and one line in ball_trackers() (estimators/registry.cpp);
// a plugin's is one file with its registration (examples/cpp-plugin).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "wmsim/types.hpp"
#include "base/rng.hpp"
#include "estimators/ball_walls.hpp"
#include "estimators/landmark_model.hpp"
#include "estimators/odometry_localizer.hpp"
#include "estimators/sensor_model.hpp"
#include "wmsim/components.hpp"
#include "wmsim/world_model.hpp"

namespace wmsim {

// What every component of one robot's world model is built from.
struct ComponentContext {
  const EstimatorParams& params;
  const WorldModelSetup& setup;
  const SensorModel& sensor_model;
  const LandmarkModel& landmarks;  ///< the map, shared by the localizers of one world model
  Vec2 robot_bounds;               ///< m: half extents a robot's centre stays within
  Vec2 ball_bounds;                ///< m: the same for the ball's centre
  bool ball_walls = false;         ///< the ball's predictions respect the walls (estimators/ball_walls.hpp)

  // The walls as the ball filters take them.
  BallWalls walls() const { return {ball_walls, ball_bounds, params.ball_wall_restitution}; }

  // What a plugin's component `name` is made from: its plugins.NAME section and a seed drawn from
  // the world model's stream for it.
  ComponentSetup for_plugin(const std::string& name, Rng& rng) const {
    return {setup, params.sensor_model, params.plugin_params_of(name), rng.next_u64(), robot_bounds, ball_bounds};
  }

  // The context of one robot's world model: the bounds are the setup's walls less the robot's and
  // the ball's radius.
  static ComponentContext of(const EstimatorParams& params, const WorldModelSetup& setup,
                             const SensorModel& sensor_model, const LandmarkModel& landmarks, bool ball_walls = false) {
    const Vec2 w = setup.field_half_extent_walls;
    return {params,
            setup,
            sensor_model,
            landmarks,
            {w.x - setup.robot_radius, w.y - setup.robot_radius},
            {w.x - setup.ball_radius, w.y - setup.ball_radius},
            ball_walls};
  }
};

// A built-in component, as each is defined in the file of its kind: its name (as estimators.*
// keys give it), what it is, how to make it (with the world model's random stream for it) and
// what it allocates (sim/memory.cpp). Constant data, so the registry may copy it at any time.
template <class Interface>
struct BuiltinComponent {
  std::string_view name;
  std::string_view description;
  std::unique_ptr<Interface> (*make)(const ComponentContext& context, Rng& rng);
  // Bytes of one robot's component, for a team of n_robots; keys: the scenario keys behind it.
  double (*memory)(const EstimatorParams& params, int n_robots);
  std::string_view memory_keys;
};

// A registered component, built-in or a plugin's.
template <class Interface>
struct ComponentEntry {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Interface>(const ComponentContext& context, Rng& rng)> make;
  // Bytes of one robot's component; null for a plugin's, whose allocations wmsim does not know.
  double (*memory)(const EstimatorParams& params, int n_robots) = nullptr;
  std::string memory_keys;
  PluginParamCheck check_params = {};  ///< a plugin's check of its plugins.NAME section

  ComponentEntry(const BuiltinComponent<Interface>& b)  // NOLINT: a built-in is an entry
      : name(b.name), description(b.description), make(b.make), memory(b.memory), memory_keys(b.memory_keys) {}
  ComponentEntry(std::string n, std::string d, decltype(make) m, PluginParamCheck check = {})
      : name(std::move(n)), description(std::move(d)), make(std::move(m)), check_params(std::move(check)) {}
};

const std::vector<ComponentEntry<Localizer>>& localizers();
const std::vector<ComponentEntry<BallTracker>>& ball_trackers();
const std::vector<ComponentEntry<TeammateTracker>>& teammate_trackers();
const std::vector<ComponentEntry<OpponentTracker>>& opponent_trackers();  ///< gnn and none, then the plugins'

// Adds a plugin's component after the built-ins; InputError for a name that is taken or not 1 to
// 32 letters, digits or '_', or a missing factory.
void register_component(ComponentEntry<Localizer> entry);
void register_component(ComponentEntry<BallTracker> entry);
void register_component(ComponentEntry<TeammateTracker> entry);
void register_component(ComponentEntry<OpponentTracker> entry);

// The names of a registry's components, in its order.
template <class Interface>
std::vector<std::string> component_names(const std::vector<ComponentEntry<Interface>>& registry) {
  std::vector<std::string> names;
  for (const auto& e : registry) names.emplace_back(e.name);
  return names;
}

template <class Interface>
const ComponentEntry<Interface>* find_component(const std::vector<ComponentEntry<Interface>>& registry,
                                                std::string_view name) {
  for (const auto& e : registry)
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace wmsim
