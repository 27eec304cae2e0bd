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
// scenario.yaml, errors.sketch and provenance.yaml aside): the thesis scenario, network medium,
// seed 7, 6 s, record level particles. Every built-in variant is here (checked below).
const std::map<std::string, std::uint64_t> kPinned = {
    {"O", 0x10ed935b7d7b6168ULL},  {"P", 0xcb9fe8ab846802ecULL},   {"Q", 0x2dd37e1fa024f387ULL},
    {"R", 0x927e28bae283db49ULL},  {"RB", 0xfc029c26d55604b8ULL},  {"S", 0x9274bf6be429df15ULL},
    {"SB", 0x2ce354e303267bedULL}, {"SBO", 0x36d16cb444189d24ULL}, {"SC", 0xa4b630c1dacbaad9ULL},
    {"SD", 0x830e1457106a04f0ULL}, {"SI", 0xb62bf668c804c4a8ULL},  {"SR", 0x5d43b705be734963ULL},
    {"SV", 0x2b95cde198624174ULL}, {"SX", 0xaf47100c1fc162dcULL},  {"T", 0xc5f8cd88939f7749ULL},
    {"TE", 0x091e061557c1d376ULL}, {"TK", 0xeca15c1da343d945ULL},  {"U", 0x091d4da01f0554f2ULL},
};

// The same for scenarios/match.yaml (three opponents, tracked), network good.
const std::map<std::string, std::uint64_t> kPinnedMatch = {
    {"O", 0xaf0c9e9ad399b2f0ULL},
    {"T", 0xf349cd9751094d39ULL},
    {"U", 0x2fce71902d1fce6dULL},
};

std::uint64_t hash_run(const fs::path& dir) {
  std::string all;
  for (std::string_view name : run_layout::kFiles) {
    if (name == run_layout::kErrorsSketch || name == run_layout::kProvenance || name == run_layout::kScenario) continue;
    std::ifstream in(dir / name, std::ios::binary);
    if (!in) continue;
    std::ostringstream ss;
    ss << in.rdbuf();
    all += std::string(name) + '\0' + ss.str();
  }
  return fnv1a64(all);
}

// Runs `s` as `variant` and checks its files: the sketch is errors.bin's, scenario.yaml loads back
// into the scenario run and is written the same. Returns the hash of the rest.
std::uint64_t pinned_run(Scenario s, const std::string& variant, const std::string& folder) {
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

void check_pins(const std::map<std::string, std::uint64_t>& pins, const Scenario& base, const std::string& name,
                const std::string& what) {
  std::string report;
  for (const auto& [variant, pinned] : pins) {
    const std::uint64_t h = pinned_run(base, variant, name + "-" + variant);
    char line[96];
    std::snprintf(line, sizeof line, "    {\"%s\", 0x%016" PRIx64 "ULL},\n", variant.c_str(), h);
    report += line;
    EXPECT_EQ(h, pinned) << "variant " << variant << "'s outputs changed (" << what << ")";
  }
  if (::testing::Test::HasFailure()) {
    ADD_FAILURE() << "The results differ from the pinned ones. If that is the change's purpose, replace " << name
                  << " in tests/sim/pinned_test.cpp with:\n"
                  << report;
  }
}

TEST(Pinned, EveryBuiltInVariantsOutputsAreThePinnedOnes) {
  // A new built-in variant must be pinned too.
  for (const std::string& v : variant_names()) EXPECT_EQ(kPinned.count(v), 1u) << "variant " << v << " is not pinned";
  Scenario s = load_default_scenario();
  apply_override(s, "network.condition=medium");
  check_pins(kPinned, s, "kPinned", "the thesis scenario, network medium");
}

TEST(Pinned, AMatchsOutputsAreThePinnedOnes) {
  Scenario s = load_scenario_file(WMSIM_SOURCE_DIR "/scenarios/match.yaml");
  apply_override(s, "network.condition=good");
  check_pins(kPinnedMatch, s, "kPinnedMatch", "scenarios/match.yaml, network good");
}

}  // namespace
}  // namespace wmsim
