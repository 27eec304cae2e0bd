// A plugin built for another interface version.
#include "wmsim/world_model.hpp"

extern "C" __attribute__((visibility("default"))) int wmsim_plugin_interface_version() {
  return wmsim::kWorldModelInterfaceVersion + 1;
}
extern "C" __attribute__((visibility("default"))) void wmsim_plugin_register(wmsim::PluginRegistry*) {}
