// A plugin that registers a ball tracker under a built-in component's name, after a component of
// its own: its loading fails, and fails the same way when tried again.
#include <memory>

#include "wmsim/world_model.hpp"

namespace {

using namespace wmsim;

class Nothing final : public BallTracker {
 public:
  void take(TimeNs, const Pose2&, bool, Vec2) override {}
  ObjectEstimate estimate(bool) const override { return {}; }
};

void register_all(PluginRegistry& r) {
  r.add(BallTrackerRegistration{"first_of_bad_name", "registered before the failure",
                                [](const ComponentSetup&) { return std::make_unique<Nothing>(); }});
  r.add(BallTrackerRegistration{"kf", "a built-in's name",
                                [](const ComponentSetup&) { return std::make_unique<Nothing>(); }});
}

}  // namespace

WMSIM_PLUGIN(register_all)
