#pragma once
// Loading, overriding, validating and writing scenarios. The YAML loader walks the visit() lists
// of model/params.hpp, so every parameter can be set from a file and an unknown key is an error.
// Every problem is a wmsim::InputError whose one-line message names the file, the line and column,
// the key path, the bad value and what is allowed.

#include <string>
#include <string_view>
#include <vector>

#include "model/params.hpp"

namespace wmsim {

// The scenario in a YAML file. Keys left out keep their defaults (the thesis world), except that
// those of an `opponents` section take the values of the file's robots (their team excepted).
Scenario load_scenario_file(const std::string& path);
// The scenario in YAML text; `source` names it in error messages.
Scenario load_scenario_text(const std::string& text, const std::string& source);
// The shipped default, scenarios/thesis.yaml, built into the program.
Scenario load_default_scenario();
const std::string& default_scenario_text();

// A key path in its canonical form: robots.team[1].name and robots.team.1.name are both
// "robots.team.1.name".
std::string canonical_key_path(std::string_view key);

// The value at a key path of the resolved scenario, as YAML text (a scalar as written in
// scenario.yaml, a list or map in flow style); an unknown key is an InputError.
std::string scenario_value_yaml(const Scenario& s, std::string_view key);
// The same for several keys, from one writing of the scenario.
std::vector<std::string> scenario_values_yaml(const Scenario& s, const std::vector<std::string>& keys);

// Applies one `key.path=value` override (value in YAML; list entries by index: robots.team.1.name).
// A plugin parameter it sets records `origin` as where it was given (default "--set KEY=VALUE"),
// for the plugin's refusals.
void apply_override(Scenario& s, std::string_view assignment, std::string_view origin = {});

// Checks what single keys cannot: relations between values (the period a multiple of the physics
// step, latency mean above its minimum, robot names unique across both teams, bodies of either
// team inside the walls and apart).
// `source` prefixes the message.
void validate_scenario(const Scenario& s, const std::string& source);

// The fully resolved scenario as YAML, every key written, with its documentation as comments;
// without opponents, no opponents section. Loading it gives back the same scenario.
std::string scenario_to_yaml(const Scenario& s);

}  // namespace wmsim
