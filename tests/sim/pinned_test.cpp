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
    {"O", 0xb1735d1b7ac2ea47ULL},  {"P", 0xc29e7d605ec9d743ULL},   {"Q", 0x6cdf28eee8dbad8dULL},
    {"R", 0x15bc085e1f35d7edULL},  {"RB", 0xce255dc1e64091eeULL},  {"S", 0x8fe10989f069cbb1ULL},
    {"SB", 0xf0fdf9b60eab171dULL}, {"SBO", 0x5cfb8a0b747d59e0ULL}, {"SC", 0xa1050c6c52518106ULL},
    {"SD", 0xc78bcee118ece3feULL}, {"SI", 0xc1a75627df52a142ULL},  {"SR", 0xf7ec0dfa9e5febecULL},
    {"SV", 0x4dc0d19b86527408ULL}, {"SX", 0x8ec0675e0d204180ULL},  {"T", 0x633be752502bbaceULL},
    {"TE", 0x775ac2756d500e46ULL}, {"TK", 0xab21230199807730ULL},  {"U", 0xa9df1bc48ef6dfc1ULL},
    {"UK", 0x10f7f2abea482187ULL},
};

// Variant -> FNV-1a of its run's nees.csv, the same runs.
const std::map<std::string, std::uint64_t> kPinnedNees = {
    {"O", 0x0b148ff7792bdde7ULL},  {"P", 0xbc929f1a985c25d6ULL},   {"Q", 0x9cf8d0725431f2c9ULL},
    {"R", 0x82db52118dfdff8cULL},  {"RB", 0x7e979629a082162fULL},  {"S", 0xd9f806424457e9aeULL},
    {"SB", 0xe3ae24779a09c420ULL}, {"SBO", 0xe901768845685051ULL}, {"SC", 0x81cc23a8aa23c258ULL},
    {"SD", 0x95268e2ee6d20bb5ULL}, {"SI", 0x403a1c20bc39f2dbULL},  {"SR", 0xdd6416ac51fe9c32ULL},
    {"SV", 0x349d00ecf1b1b3afULL}, {"SX", 0x54e5cd6801c0ef25ULL},  {"T", 0xf56713f27039d4b4ULL},
    {"TE", 0x55cd4d5ecc92b749ULL}, {"TK", 0x64c27acd2e7ec7d6ULL},  {"U", 0xb611e225b657fb99ULL},
    {"UK", 0xcf9eb6fbfccb2e53ULL},
};

// The same for scenarios/match.yaml (three opponents, tracked), network good.
const std::map<std::string, std::uint64_t> kPinnedMatch = {
    {"O", 0x6bc20a6f24e45fbaULL},
    {"T", 0xeaedd2d018802edcULL},
    {"U", 0x3a7d6d8b201abfc6ULL},
    {"UK", 0x706c6736a27b942eULL},
};

// Its nees.csv.
const std::map<std::string, std::uint64_t> kPinnedMatchNees = {
    {"O", 0xed5b587e5da9f211ULL},
    {"T", 0x45e368048179343cULL},
    {"U", 0xfd84775eb3ccacc6ULL},
    {"UK", 0xcfebb54e8274313aULL},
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
