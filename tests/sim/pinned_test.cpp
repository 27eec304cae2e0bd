// Pinned results (as Box2D pins its samples' final states): a short run of every thesis variant,
// every file recorded, hashed with FNV-1a and compared with the value pinned below. Two runs of
// one build agreeing with each other is checked elsewhere (determinism); this notices a change
// that alters any result anywhere, on purpose or not.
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

#include "core/rng.hpp"
#include "core/run_layout.hpp"
#include "eval/sketch.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"
#include "tests/temp_dir.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

// Variant -> FNV-1a of its run's files (name, NUL, bytes, in the order of run_layout::kFiles,
// errors.sketch and provenance.yaml aside: the sketch is checked to be the sketch of errors.bin's samples): the thesis
// scenario, network medium, seed 7, 6 s, record level particles.
const std::map<std::string, std::uint64_t> kPinned = {
    {"O", 0xfee77cf8e4b52809ULL},  {"P", 0x85e233d4497b799eULL},  {"Q", 0xa4306e1169bb88ffULL},
    {"R", 0xbf7e5ff72cdc5c08ULL},  {"RB", 0x39fa420122626e2fULL}, {"S", 0x731b840771a416cdULL},
    {"SB", 0x74a1238bdddea906ULL}, {"SC", 0xb08296015a1ffe83ULL}, {"SD", 0x1c10b80f7d09588cULL},
    {"T", 0xedca16d46f953a35ULL},
};

std::uint64_t hash_run(const fs::path& dir) {
  std::string all;
  for (std::string_view name : run_layout::kFiles) {
    // errors.sketch is checked below; provenance.yaml names the build, which every change of the
    // sources changes (tests/sim/provenance_test.cpp).
    if (name == run_layout::kErrorsSketch || name == run_layout::kProvenance) continue;
    std::ifstream in(dir / name, std::ios::binary);
    if (!in) continue;
    std::ostringstream ss;
    ss << in.rdbuf();
    all += std::string(name) + '\0' + ss.str();
  }
  return fnv1a64(all);
}

TEST(Pinned, EveryVariantsOutputsAreThePinnedOnes) {
  std::string report;
  for (const auto& [variant, pinned] : kPinned) {
    Scenario s = load_default_scenario();
    apply_override(s, "estimators.variant=" + variant);
    apply_override(s, "network.condition=medium");
    s.seed = 7;
    s.duration = 6;
    RunConfig c;
    c.out_dir = (test_support::fresh_test_dir("pinned") / variant).string();
    c.record = RecordLevel::particles;
    run_scenario(s, c);
    const std::uint64_t h = hash_run(c.out_dir);
    const ErrorSketches sketches = read_error_sketches((fs::path(c.out_dir) / run_layout::kErrorsSketch).string());
    const ErrorSketches derived = ErrorSketches::of(read_error_samples((fs::path(c.out_dir) / run_layout::kErrorsBin).string()));
    for (std::size_t i = 0; i < kNumStatistics; ++i) EXPECT_TRUE(sketches.series[i] == derived.series[i]) << variant;
    char line[96];
    std::snprintf(line, sizeof line, "    {\"%s\", 0x%016" PRIx64 "ULL},\n", variant.c_str(), h);
    report += line;
    EXPECT_EQ(h, pinned) << "variant " << variant << "'s outputs changed";
  }
  if (::testing::Test::HasFailure()) {
    ADD_FAILURE() << "The results differ from the pinned ones. If that is the change's purpose, replace kPinned in "
                     "tests/sim/pinned_test.cpp with:\n"
                  << report;
  }
}

}  // namespace
}  // namespace wmsim
