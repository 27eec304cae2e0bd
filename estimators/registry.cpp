// The registry of the world model's components: one line per component. A variant
// (model/variants.hpp) and the estimators.* keys name them.
#include "estimators/builtin_components.hpp"

namespace wmsim {

const std::vector<ComponentEntry<Localizer>>& localizers() {
  static const std::vector<ComponentEntry<Localizer>> r = {
      builtin::kNaiveLocalizer,          builtin::kPosePfLocalizer,       builtin::kPoseTwistPfLocalizer,
      builtin::kPoseTwistPfKldLocalizer, builtin::kPoseTwistEkfLocalizer,
  };
  return r;
}

const std::vector<ComponentEntry<BallTracker>>& ball_trackers() {
  static const std::vector<ComponentEntry<BallTracker>> r = {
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

const std::vector<ComponentEntry<TeammateTracker>>& teammate_trackers() {
  static const std::vector<ComponentEntry<TeammateTracker>> r = {
      builtin::kRawTeammates,
      builtin::kVisionPfTeammates,
  };
  return r;
}

}  // namespace wmsim
