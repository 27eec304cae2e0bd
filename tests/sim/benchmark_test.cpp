// `wmsim benchmark` end to end: the list, a scorecard whose numbers are the runs' own, its bytes
// the same on a second benchmark, an entry whose plugin fails listed as failed while the others
// are scored, and entries refused when named twice.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/sim/cli_support.hpp"

namespace wmsim::test {
namespace {

namespace fs = std::filesystem;

const char* const kSuite =
    "name: small\nversion: 1\nworlds:\n  - {name: thesis, why: the thesis world}\n"
    "  - {name: match, why: opponents}\nnetworks: [medium]\nseeds: [1, 6]\nduration: 4\n"
    "margin: 0.02\nalpha: 0.05\nmin_coverage: 0.9\nmax_cpu_s: 60\n";

fs::path suite_file(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path p = dir / "small.yaml";
  std::ofstream(p) << kSuite;
  return p;
}

// The median of the per-run medians of (variant, world, target) from the runs' summary.csv.
double median_of_runs(const fs::path& out, const std::string& world, const std::string& variant,
                      const std::string& kind, const std::string& quantity) {
  std::vector<double> v;
  for (int seed = 1; seed <= 6; ++seed) {
    std::ifstream in(out / "runs" / ("scenario=" + world) / (variant + "-medium-" + std::to_string(seed)) /
                     "summary.csv");
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::size_t a = 0;
      for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
      f.push_back(line.substr(a));
      if (f.size() > 7 && f[2] == kind && f[3] == quantity) v.push_back(std::stod(f[7]));
    }
  }
  EXPECT_EQ(v.size(), 6u);
  std::sort(v.begin(), v.end());
  return 0.5 * (v[2] + v[3]);
}

TEST(Benchmark, ListPrintsTheShippedSuite) {
  const CliResult r = wmsim("benchmark --list");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("wmsim-bench ", 0), 0u) << r.out;
  for (const char* w : {"thesis:", "realism-all:", "team5-per-link:", "match:", "mismatch-"})
    EXPECT_NE(r.out.find(w), std::string::npos) << w;
  EXPECT_NE(r.out.find("evaluation seeds: 1..20"), std::string::npos) << r.out;
}

TEST(Benchmark, TheScorecardHoldsTheRunsNumbersAndIsTheSameTwice) {
  const fs::path dir = fresh_dir("benchmark_scorecard");
  const fs::path suite = suite_file(dir);
  const std::string args = "benchmark --suite " + suite.string() + " --variants T --reference U --jobs 2 --out ";
  const CliResult r = wmsim(args + (dir / "a").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(dir / "a" / "scorecard.md"), json = slurp(dir / "a" / "scorecard.json");
  EXPECT_NE(json.find("\"schema\": \"wmsim-scorecard 1\""), std::string::npos);
  // T's median own-pose error on the thesis world is the median of its six runs' medians.
  const double m = median_of_runs(dir / "a", "thesis", "T", "self", "pose");
  char want[64];
  std::snprintf(want, sizeof want, "| medium | self pose (m-equiv.) | 6 | %.4f [", m);
  EXPECT_NE(md.find(want), std::string::npos) << want << "\n" << md;
  EXPECT_TRUE(fs::exists(dir / "a" / "figures" / "benchmark-ratios.png"));
  EXPECT_TRUE(fs::exists(dir / "a" / "figures" / "benchmark-cost.png"));
  EXPECT_NE(slurp(dir / "a" / "cost.md").find("| T | thesis | 6 | "), std::string::npos);
  // The match world scores the opponents; the thesis world has none to score.
  EXPECT_NE(md.find("opponents gospa"), std::string::npos);
  EXPECT_NE(md.find("| T | "), std::string::npos);
  // The JSON validates against its schema (docs/benchmark/scorecard.schema.json).
  const std::string check = std::string("python3 -c 'import json, sys, jsonschema; ") +
                            "s = json.load(open(sys.argv[1])); jsonschema.Draft202012Validator.check_schema(s); " +
                            "jsonschema.validate(json.load(open(sys.argv[2])), s, " +
                            "cls=jsonschema.Draft202012Validator)' " + WMSIM_SOURCE_DIR +
                            "/docs/benchmark/scorecard.schema.json " + (dir / "a" / "scorecard.json").string();
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
  // A second benchmark into another folder: the same bytes.
  const CliResult again = wmsim(args + (dir / "b").string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(dir / "b" / "scorecard.json"), json);
  // The folder names differ only in the worlds' paths, which the scorecard does not print.
  EXPECT_EQ(slurp(dir / "b" / "scorecard.md"), md);
  // Resumed: nothing runs again, the scorecard is rewritten the same.
  const CliResult resumed = wmsim(args + (dir / "a").string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("(24 done before, 0 run now"), std::string::npos) << resumed.out;
  EXPECT_EQ(slurp(dir / "a" / "scorecard.json"), json);
}

TEST(Benchmark, AFailingPluginEntryIsListedAsFailedAndTheOthersAreScored) {
  const fs::path dir = fresh_dir("benchmark_failing");
  const fs::path suite = suite_file(dir);
  const CliResult r =
      wmsim("benchmark --suite " + suite.string() + " --plugin " + TEST_PLUGIN +
            " --plugin-budget 4 --variants TThrows,T --reference U --jobs 2 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1) << r.err;
  const std::string md = slurp(dir / "out" / "scorecard.md");
  const std::size_t failed = md.find("| TThrows | - |");
  ASSERT_NE(failed, std::string::npos) << md;
  EXPECT_NE(md.find("FAILED: ", failed), std::string::npos) << md;
  EXPECT_NE(md.find("## T\n"), std::string::npos);
  EXPECT_NE(md.find("| T | 1."), std::string::npos) << md;  // T is scored
}

TEST(Benchmark, EntriesNamedTwiceAreRefused) {
  const fs::path dir = fresh_dir("benchmark_twice");
  const fs::path suite = suite_file(dir);
  CliResult r = wmsim("benchmark --suite " + suite.string() + " --variants T,T --out " + (dir / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'T' is entered twice"), std::string::npos) << r.err;
  r = wmsim("benchmark --suite " + suite.string() + " --variants U --out " + (dir / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is the reference"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

}  // namespace
}  // namespace wmsim::test
