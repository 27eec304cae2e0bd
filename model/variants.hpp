#pragma once
// The world-model variants: each a named preset of components (docs/thesis.md §5), in the thesis's order.
// This table is the one place a variant is defined; the scenario's allowed `estimators.variant`
// values, the sweep's default list and order, and the command line's help all derive from it.
// The component names are those of the estimators' registry (estimators/registry.cpp).

#include <string>
#include <string_view>
#include <vector>

namespace wmsim {

// Said after the list of variant names when a name is none of them.
inline constexpr const char* kPluginVariantHint = " (a plugin's variant needs its plugin: --plugin PATH.so or PATH.py)";

struct VariantPreset {
  std::string name;               ///< letters, digits or '_': it names run folders
  std::string localization;       ///< own localization (a registered localizer)
  std::string ball;               ///< ball tracker
  std::string teammates;          ///< teammate tracker
  bool time_compensation = true;  ///< every estimate predicted to the report time
  std::string description;        ///< one line
  bool builtin = true;            ///< false: registered at run time (a plugin's)
  // The ball estimate respects the walls (estimators.ball_walls, estimators/ball_walls.hpp): off
  // in the thesis's variants, on in those beyond it.
  bool ball_walls = false;
  bool thesis = true;  ///< one of the thesis's ten: the sweep's default grid
};

// The variants known now: the thesis's first (O, P, Q, R, RB, S, SB, SC, SD, T), then the
// built-in ones beyond it (docs/results.md, "Beyond the thesis"), then the plugins'.
const std::vector<VariantPreset>& variant_presets();
// The preset of `name`, or nullptr.
const VariantPreset* find_variant(std::string_view name);
// The names, in the table's order.
std::vector<std::string> variant_names();
// The thesis's variants' names, in its order: the sweep's default grid.
std::vector<std::string> thesis_variant_names();
// Sort rank of a variant name: its place among the built-in variants; every other name ranks
// after them (callers break ties by name), so the order does not depend on what is registered.
int variant_rank(std::string_view name);
// Whether `s` is a non-empty word of letters, digits or '_': the parts of a run folder's name
// (VARIANT-NETWORK-SEED), so a variant's and a network's names.
bool is_name_part(std::string_view s);

// Adds a variant after the known ones; InputError for a name that is taken or not letters,
// digits or '_'.
void register_variant(VariantPreset preset);

}  // namespace wmsim
