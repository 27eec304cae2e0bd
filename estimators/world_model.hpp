#pragma once
// The world model of one robot (docs/thesis.md §4): its own localization, the ball, and its teammates, from
// its own sensor frames and its teammates' messages; reported every period, time-compensated to
// the report time where its variant does it. A variant (docs/thesis.md §5) is a preset of components, and
// EstimatorParams may override single components and every filter parameter.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "model/estimator_params.hpp"
#include "base/geometry.hpp"
#include "wmsim/types.hpp"
#include "wmsim/world_model.hpp"

namespace wmsim {

// The components of a world model, by their registered names (estimators/components.hpp).
struct Components {
  std::string localization;
  std::string ball;
  std::string teammates;
  bool time_compensation = true;
  bool ball_walls = false;        ///< the ball's predictions respect the walls
  std::string opponents = "gnn";  ///< a registered opponent tracker (estimators/registry.cpp)

  friend bool operator==(const Components&, const Components&) = default;
};

// The preset of a variant (model/variants.hpp); InputError naming estimators.variant and the
// variants there are for any other name.
Components make_components(std::string_view variant);
// The preset of params.variant with params' component overrides applied; InputError naming the
// key, the bad value and the registered names for a component that is not registered.
Components resolve_components(const EstimatorParams& params);

// What one robot's world model allocates, by the keys that set it, for the run's memory estimate:
// every particle array with its resampling scratch, and every out-of-sequence history slot
// (which holds a whole cloud). An upper bound of the steady state, in bytes; the keys read as
// "estimators.teammate_pf.particles" etc.
struct MemoryCost {
  std::string keys;  ///< the scenario keys whose values drive the cost
  double bytes = 0;
};
std::vector<MemoryCost> world_model_memory(const EstimatorParams& params, int n_robots);

// Throws InputError naming the key (path + ".pose_pf.particles", ...), the bad value and what is
// allowed, for anything the world model cannot run with.
void validate(const EstimatorParams& params, std::string_view path = "estimators");

// A registered world model: how to make it from the scenario's estimators.* and the robot's setup.
struct WorldModelEntry {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<WorldModelInterface>(const EstimatorParams&, const WorldModelSetup&)> make;
  PluginParamCheck check_params = {};  ///< a plugin's check of its plugins.NAME section
};

// The registry of world models by variant name, built-in and from plugins alike: every built-in
// variant (model/variants.hpp) is registered as a WorldModel of its components; a plugin's
// registration adds its name to the variants, its factory given a WorldModelContext (whose
// make_variant builds any registered variant). InputError for a name taken or not allowed.
void register_world_model(WorldModelRegistration registration);
// A variant line (wmsim/world_model.hpp): a new variant composed of registered components, made
// as the built-in WorldModel. InputError for a name taken or not allowed, a `like` that is no
// built-in variant, or a component that is not registered.
void register_variant_line(const VariantRegistration& line);
// The world model of variant `name` (built-in or a plugin's), or nullptr.
const WorldModelEntry* find_world_model(std::string_view name);
// The world model of params.variant for one robot; InputError for an unknown variant.
std::unique_ptr<WorldModelInterface> make_world_model(const EstimatorParams& params, const WorldModelSetup& setup);
// Whether the variant is a composition of registered components (the built-ins) rather than a
// whole world model of a plugin's.
bool has_components(std::string_view variant);

// The built-in world model: a localizer, a ball tracker and a teammate tracker composed from the
// registry (estimators/components.hpp) as its variant names them.
class WorldModel final : public WorldModelInterface {
 public:
  // Validates params (InputError) and the setup (InputError for n_robots < 1, self out of range,
  // a period or radius that is not positive).
  WorldModel(const EstimatorParams& params, const WorldModelSetup& setup);
  ~WorldModel();
  WorldModel(WorldModel&&) noexcept;
  WorldModel& operator=(WorldModel&&) noexcept;

  // Own sensor data (frame.robot == self, stamps strictly increasing; std::logic_error otherwise):
  // localize, track the ball, correct teammates; fills `broadcast` with the own pose and twist and
  // the ball sighting, stamped frame.t.
  void on_sensor_frame(const SensorFrame& frame, TeammateMessage& broadcast) override;
  // A teammate's message, whenever it arrives.
  void on_message(const TeammateMessage& message) override;
  // Every object's estimate at `now` (time-compensated where the variant does it). `out` keeps
  // its capacity between calls.
  void report(TimeNs now, bool with_covariance, Report& out) override;

  // Replaces `out` (keeping its capacity) by the current particles of every particle filter of
  // the variant: the own localization (pose PF or pose + twist PF), the ball (PF or OOSM-PF: the
  // cloud after the newest measurement) and each teammate's vision-corrected PF, in that order,
  // each only once it has started. Filters resample at every update, so the stored particles
  // are equally weighted: weight 1 / n. Components that are not particle filters (odometry,
  // raw, Kalman) contribute nothing, so the naive variant O gives an empty list.
  void particles(std::vector<ParticleSample>& out) const override;

  void add_counters(Counters& out) const override;
  RobotId self() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmsim
