// Pinned results (as Box2D pins its samples' final states): a short run of every built-in
// variant, and a match, every file recorded, hashed with FNV-1a and compared with the value pinned
// below. Two runs of one build agreeing with each other is checked elsewhere (determinism); this
// notices a change that alters any result anywhere, on purpose or not.
//
// scenario.yaml is left out of the hash (a new scenario key or a changed description would re-pin
// every variant): it is checked instead to load back into the scenario that was run, written the
// same. provenance.yaml names the build, which every change of the sources changes
// (tests/sim/provenance_test.cpp); errors.sketch is checked to be the sketch of errors.bin.
//
// If a change is meant to alter results, run this test, check that the new numbers are what the
// change intends (docs/results.md regenerated, the reason in the commit message), and replace the
// pinned values with the ones the failure message prints.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "base/rng.hpp"
#include "model/variants.hpp"
#include "model/run_layout.hpp"
#include "eval/sketch.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

// Variant -> FNV-1a of its run's files (name, NUL, bytes, in the order of run_layout::kFiles;
// scenario.yaml, errors.sketch, provenance.yaml and nees.csv aside: nees.csv has pins of its own
// below, so a change of the NEES series leaves these standing): the thesis scenario, network medium,
// seed 7, 6 s, record level particles. Every built-in variant is here (checked below).
const std::map<std::string, std::uint64_t> kPinned = {
    {"O", 0x11631a3b5581f6b2ULL},  {"P", 0x1d62bdeffe4c058cULL},   {"Q", 0x0b02fc95c3b921a4ULL},
    {"R", 0x1b56cf39de596210ULL},  {"RB", 0x2fb4d38846bf89fdULL},  {"S", 0xcf83600b8e25ac66ULL},
    {"SB", 0x35a61b968cf43781ULL}, {"SBO", 0x127a145c24317607ULL}, {"SC", 0xa31fd3ab71a34df7ULL},
    {"SD", 0xd917cde2ea10b071ULL}, {"SI", 0x3cdd19e430e5f594ULL},  {"SR", 0x4dac7ddf92c6d4c3ULL},
    {"SV", 0x16fdf0afaeb001f9ULL}, {"SX", 0xacd96e5a4933b04dULL},  {"T", 0xa22a576faf2a1df7ULL},
    {"TE", 0xc24cb4dff7ec973bULL}, {"TK", 0x959f4136a82051c5ULL},  {"U", 0xb3f3b6feb8185d02ULL},
};

// Variant -> FNV-1a of its run's nees.csv, the same runs.
const std::map<std::string, std::uint64_t> kPinnedNees = {
    {"O", 0x0b148ff7792bdde7ULL},  {"P", 0xb65f724e3778e239ULL},   {"Q", 0xa07a77b43e3a92baULL},
    {"R", 0xdc791f0087919892ULL},  {"RB", 0x4989b7afc01d5ed2ULL},  {"S", 0xccc65ec0a6c836a8ULL},
    {"SB", 0x28af0fa2cabf40cdULL}, {"SBO", 0xfa4264178dda84daULL}, {"SC", 0x381e238490e1e057ULL},
    {"SD", 0xfa9dd4006f65157cULL}, {"SI", 0x3193664a4a273de1ULL},  {"SR", 0xa7ab3996d802744dULL},
    {"SV", 0x2f90ce76b6caaedcULL}, {"SX", 0xfbab20e931ec68e8ULL},  {"T", 0x818220d29dbf3b6bULL},
    {"TE", 0x7abd4684a437fdcaULL}, {"TK", 0x2ae3424c6943e915ULL},  {"U", 0x271736fbf5893fd1ULL},
};

// The same for scenarios/match.yaml (three opponents, tracked), network good.
const std::map<std::string, std::uint64_t> kPinnedMatch = {
    {"O", 0x0b41cd0439356804ULL},
    {"T", 0xdaa4421a5fc21ba1ULL},
    {"U", 0xffca99795318ada7ULL},
};

// Its nees.csv.
const std::map<std::string, std::uint64_t> kPinnedMatchNees = {
    {"O", 0xed5b587e5da9f211ULL},
    {"T", 0x34b78b76bbe204ddULL},
    {"U", 0x4d01a12246505277ULL},
};

// The hash of the run's files as kPinned takes them, and that of its nees.csv.
std::pair<std::uint64_t, std::uint64_t> hash_run(const fs::path& dir) {
  std::string all, nees;
  for (std::string_view name : run_layout::kFiles) {
    if (name == run_layout::kErrorsSketch || name == run_layout::kProvenance || name == run_layout::kScenario) continue;
    std::ifstream in(dir / name, std::ios::binary);
    if (!in) continue;
    std::ostringstream ss;
    ss << in.rdbuf();
    (name == run_layout::kNeesSeries ? nees : all) += std::string(name) + '\0' + ss.str();
  }
  return {fnv1a64(all), fnv1a64(nees)};
}

// Runs `s` as `variant` and checks its files: the sketch is errors.bin's, scenario.yaml loads back
// into the scenario run and is written the same. Returns the hashes of the rest (hash_run).
std::pair<std::uint64_t, std::uint64_t> pinned_run(Scenario s, const std::string& variant, const std::string& folder) {
  apply_override(s, "estimators.variant=" + variant);
  s.seed = 7;
  s.duration = 6;
  RunConfig c;
  c.out_dir = (test_support::fresh_test_dir("pinned") / folder).string();
  c.record = RecordLevel::particles;
  run_scenario(s, c);
  const fs::path dir(c.out_dir);
  const ErrorSketches sketches = read_error_sketches((dir / run_layout::kErrorsSketch).string());
  const ErrorSketches derived = ErrorSketches::of(read_error_samples((dir / run_layout::kErrorsBin).string()));
  for (std::size_t i = 0; i < kNumStatistics; ++i) EXPECT_TRUE(sketches.series[i] == derived.series[i]) << variant;
  std::ifstream in(dir / run_layout::kScenario, std::ios::binary);
  std::ostringstream written;
  written << in.rdbuf();
  EXPECT_EQ(written.str(), scenario_to_yaml(s)) << folder << ": scenario.yaml is not the scenario run";
  EXPECT_EQ(scenario_to_yaml(load_scenario_file((dir / run_layout::kScenario).string())), written.str())
      << folder << ": scenario.yaml does not load back into itself";
  return hash_run(dir);
}

// Runs every variant of `pins` and checks its files against `pins` and its nees.csv against
// `nees_pins` (names `name` and `nees_name` in the message that says how to update them).
void check_pins(const std::map<std::string, std::uint64_t>& pins, const std::map<std::string, std::uint64_t>& nees_pins,
                const Scenario& base, const std::string& name, const std::string& nees_name, const std::string& what) {
  std::string report, nees_report;
  bool files_differ = false, nees_differ = false;
  for (const auto& [variant, pinned] : pins) {
    const auto [h, nees] = pinned_run(base, variant, name + "-" + variant);
    char line[96];
    std::snprintf(line, sizeof line, "    {\"%s\", 0x%016" PRIx64 "ULL},\n", variant.c_str(), h);
    report += line;
    std::snprintf(line, sizeof line, "    {\"%s\", 0x%016" PRIx64 "ULL},\n", variant.c_str(), nees);
    nees_report += line;
    EXPECT_EQ(h, pinned) << "variant " << variant << "'s outputs changed (" << what << ")";
    const auto n = nees_pins.find(variant);
    EXPECT_TRUE(n != nees_pins.end() && n->second == nees)
        << "variant " << variant << "'s nees.csv changed (" << what << ")";
    files_differ |= h != pinned;
    nees_differ |= n == nees_pins.end() || n->second != nees;
  }
  if (files_differ) {
    ADD_FAILURE() << "The results differ from the pinned ones. If that is the change's purpose, replace " << name
                  << " in tests/sim/pinned_test.cpp with:\n"
                  << report;
  }
  if (nees_differ) {
    ADD_FAILURE() << "The NEES series differ from the pinned ones. If that is the change's purpose, replace "
                  << nees_name << " in tests/sim/pinned_test.cpp with:\n"
                  << nees_report;
  }
}

TEST(Pinned, EveryBuiltInVariantsOutputsAreThePinnedOnes) {
  // A new built-in variant must be pinned too.
  for (const std::string& v : variant_names()) EXPECT_EQ(kPinned.count(v), 1u) << "variant " << v << " is not pinned";
  Scenario s = load_default_scenario();
  apply_override(s, "network.condition=medium");
  check_pins(kPinned, kPinnedNees, s, "kPinned", "kPinnedNees", "the thesis scenario, network medium");
}

TEST(Pinned, AMatchsOutputsAreThePinnedOnes) {
  Scenario s = load_scenario_file(WMSIM_SOURCE_DIR "/scenarios/match.yaml");
  apply_override(s, "network.condition=good");
  check_pins(kPinnedMatch, kPinnedMatchNees, s, "kPinnedMatch", "kPinnedMatchNees",
             "scenarios/match.yaml, network good");
}

}  // namespace
}  // namespace wmsim
