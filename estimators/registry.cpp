// The registry of the world model's components: one line per built-in component, then the
// plugins'. A variant (model/variants.hpp) and the estimators.* keys name them.
#include "base/errors.hpp"
#include "estimators/builtin_components.hpp"
#include "model/variants.hpp"

namespace wmsim {

// Each defined in the file of its kind.
namespace builtin {
// estimators/localizers.cpp
extern const BuiltinComponent<Localizer> kNaiveLocalizer, kPosePfLocalizer, kPoseTwistPfLocalizer,
    kPoseTwistPfKldLocalizer, kPoseTwistEkfLocalizer;
// estimators/ball_trackers.cpp
extern const BuiltinComponent<BallTracker> kRawBall, kKfBall, kPfBall, kOosmPfBall, kOosmPfOptionalBall, kOosmKfBall,
    kOosmKfCombinedBall, kOosmPfOcclusionBall, kOosmKfVisionBall, kOosmKfRetrodictionBall, kOosmImmBall;
// estimators/ball_fusion.cpp
extern const BuiltinComponent<BallTracker> kCiBall;
// estimators/teammate_trackers.cpp
extern const BuiltinComponent<TeammateTracker> kRawTeammates, kVisionPfTeammates, kVisionKfTeammates;
// estimators/opponent_tracker.cpp
extern const BuiltinComponent<OpponentTracker> kGnnOpponents, kNoOpponents;
}  // namespace builtin

namespace {

std::vector<ComponentEntry<Localizer>>& localizer_registry() {
  static std::vector<ComponentEntry<Localizer>> r = {
      builtin::kNaiveLocalizer,          builtin::kPosePfLocalizer,       builtin::kPoseTwistPfLocalizer,
      builtin::kPoseTwistPfKldLocalizer, builtin::kPoseTwistEkfLocalizer,
  };
  return r;
}

std::vector<ComponentEntry<BallTracker>>& ball_registry() {
  static std::vector<ComponentEntry<BallTracker>> r = {
      builtin::kRawBall,
      builtin::kKfBall,
      builtin::kPfBall,
      builtin::kOosmPfBall,
      builtin::kOosmPfOptionalBall,
      builtin::kOosmKfBall,
      builtin::kOosmKfCombinedBall,
      // Beyond the thesis (docs/results.md).
      builtin::kOosmKfVisionBall,
      builtin::kOosmKfRetrodictionBall,
      builtin::kOosmImmBall,
      builtin::kOosmPfOcclusionBall,
      builtin::kCiBall,
  };
  return r;
}

std::vector<ComponentEntry<TeammateTracker>>& teammate_registry() {
  static std::vector<ComponentEntry<TeammateTracker>> r = {
      builtin::kRawTeammates,
      builtin::kVisionPfTeammates,
      builtin::kVisionKfTeammates,
  };
  return r;
}

std::vector<ComponentEntry<OpponentTracker>>& opponent_registry() {
  static std::vector<ComponentEntry<OpponentTracker>> r = {
      builtin::kGnnOpponents,
      builtin::kNoOpponents,
  };
  return r;
}

template <class Interface>
void add(std::vector<ComponentEntry<Interface>>& registry, ComponentEntry<Interface> entry, const char* kind) {
  if (!is_name_part(entry.name) || entry.name.size() > 32) {
    throw InputError(std::string(kind) + " '" + entry.name + "': not allowed; allowed: 1 to 32 letters, digits or '_'");
  }
  if (find_component(registry, entry.name)) {
    throw InputError(std::string(kind) + " '" + entry.name + "' is registered already");
  }
  if (!entry.make) throw InputError(std::string(kind) + " " + entry.name + ": no factory");
  registry.push_back(std::move(entry));
}

}  // namespace

const std::vector<ComponentEntry<Localizer>>& localizers() { return localizer_registry(); }
const std::vector<ComponentEntry<BallTracker>>& ball_trackers() { return ball_registry(); }
const std::vector<ComponentEntry<TeammateTracker>>& teammate_trackers() { return teammate_registry(); }
const std::vector<ComponentEntry<OpponentTracker>>& opponent_trackers() { return opponent_registry(); }

void register_component(ComponentEntry<Localizer> e) { add(localizer_registry(), std::move(e), "localizer"); }
void register_component(ComponentEntry<BallTracker> e) { add(ball_registry(), std::move(e), "ball tracker"); }
void register_component(ComponentEntry<TeammateTracker> e) {
  add(teammate_registry(), std::move(e), "teammate tracker");
}
void register_component(ComponentEntry<OpponentTracker> e) {
  add(opponent_registry(), std::move(e), "opponent tracker");
}

}  // namespace wmsim
