// libFuzzer harness: the scenario loader must refuse any input with an InputError, never crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "base/errors.hpp"
#include "scenarios/scenario_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wmsim::Scenario s = wmsim::load_scenario_text(text, "fuzz.yaml");
    // What loads must write out and load back to the same scenario.
    const std::string yaml = wmsim::scenario_to_yaml(s);
    if (wmsim::scenario_to_yaml(wmsim::load_scenario_text(yaml, "again.yaml")) != yaml) std::abort();
  } catch (const wmsim::InputError&) {
  }
  return 0;
}
