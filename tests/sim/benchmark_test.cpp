// `wmsim benchmark` end to end: the list, a scorecard whose numbers are the runs' own, its bytes
// the same on a second benchmark, an entry whose plugin fails listed as failed while the others
// are scored, and entries refused when named twice.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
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

// The per-run medians of (variant, world, target) from the runs' summary.csv, in seed order.
std::vector<double> run_medians(const fs::path& out, const std::string& world, const std::string& variant,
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
  return v;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The Hodges-Lehmann estimate: the median of the Walsh averages (d_i + d_j) / 2, i <= j.
double hodges_lehmann(const std::vector<double>& d) {
  std::vector<double> w;
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i; j < d.size(); ++j) w.push_back(0.5 * (d[i] + d[j]));
  return median_of(w);
}

// Whether the scorecard's table has a row of `variant` with a score (a number, then its interval)
// and `rest` further along the row.
bool scored(const std::string& md, const std::string& variant, const std::string& rest) {
  const std::string start = "\n| " + variant + " | ";
  const std::size_t at = md.find(start);
  if (at == std::string::npos) return false;
  const std::size_t score = at + start.size();
  const std::string row = md.substr(score, md.find('\n', score) - score);
  return !row.empty() && std::isdigit(static_cast<unsigned char>(row[0])) && row.find(" [") != std::string::npos &&
         row.find(rest) != std::string::npos;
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
  // T's median own-pose error on the thesis world is the median of its six runs' medians, and the
  // effect against U the Hodges-Lehmann estimate of the per-seed differences, relative to U's median.
  const std::vector<double> t = run_medians(dir / "a", "thesis", "T", "self", "pose");
  const std::vector<double> u = run_medians(dir / "a", "thesis", "U", "self", "pose");
  std::vector<double> d;
  for (std::size_t k = 0; k < t.size(); ++k) d.push_back(t[k] - u[k]);
  char want[96];
  std::snprintf(want, sizeof want, "| medium | self pose (m-equiv.) | 6 | %.4f [", median_of(t));
  const std::size_t row = md.find(want);
  ASSERT_NE(row, std::string::npos) << want << "\n" << md;
  std::snprintf(want, sizeof want, "%+.1f %% [", 100 * hodges_lehmann(d) / median_of(u));
  const std::string line = md.substr(row, md.find('\n', row) - row);
  EXPECT_NE(line.find(want), std::string::npos) << want << "\n" << line;
  // Six seeds: the smallest two-sided signed-rank p is 2/64, and Holm over this entry's family
  // (a direction and an equivalence hypothesis per distinct cell) lifts it above 0.05: no cell is
  // decided, whatever the effect.
  EXPECT_NE(line.find("| inconclusive ("), std::string::npos) << line;
  EXPECT_TRUE(fs::exists(dir / "a" / "figures" / "benchmark-ratios.png"));
  EXPECT_TRUE(fs::exists(dir / "a" / "figures" / "benchmark-cost.png"));
  EXPECT_NE(slurp(dir / "a" / "cost.md").find("| T | thesis | 6 | "), std::string::npos);
  // The match world scores the opponents; the thesis world has none to score.
  EXPECT_NE(md.find("opponents gospa"), std::string::npos);
  EXPECT_TRUE(scored(md, "T", "] | 11 |")) << md;
  // The JSON validates against its schema (docs/benchmark/scorecard.schema.json).
  const std::string check = std::string("python3 -c 'import json, sys, jsonschema; ") +
                            "s = json.load(open(sys.argv[1])); jsonschema.Draft202012Validator.check_schema(s); " +
                            "jsonschema.validate(json.load(open(sys.argv[2])), s, " +
                            "cls=jsonschema.Draft202012Validator)' " + WMSIM_SOURCE_DIR +
                            "/docs/benchmark/scorecard.schema.json " + (dir / "a" / "scorecard.json").string();
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
  // A second benchmark into another folder, the suite read from another path: the same bytes.
  fs::create_directories(dir / "elsewhere");
  fs::copy_file(suite, dir / "elsewhere" / "small.yaml");
  const CliResult again = wmsim("benchmark --suite " + (dir / "elsewhere" / "small.yaml").string() +
                                " --variants T --reference U --jobs 2 --out " + (dir / "b").string());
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

TEST(Benchmark, ShardsThenCollectGiveTheScorecardOfOneBenchmark) {
  const fs::path dir = fresh_dir("benchmark_shards");
  const fs::path suite = suite_file(dir);
  const std::string args = "benchmark --suite " + suite.string() + " --variants T --reference U --jobs 1 ";
  for (const char* shard : {"--shard 1/2", "--shard 2/2"}) {
    const CliResult r = wmsim(args + shard + " --out " + (dir / "sharded").string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "sharded" / "scorecard.md"));  // a shard pools nothing
  }
  const CliResult c = wmsim(args + "--collect --out " + (dir / "sharded").string());
  ASSERT_EQ(c.status, 0) << c.err;
  const CliResult whole = wmsim(args + "--out " + (dir / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_EQ(slurp(dir / "sharded" / "scorecard.json"), slurp(dir / "whole" / "scorecard.json"));
  EXPECT_EQ(slurp(dir / "sharded" / "scorecard.md"), slurp(dir / "whole" / "scorecard.md"));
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
  // T is scored; TThrows, failed, has no score.
  EXPECT_TRUE(scored(md, "T", "] |")) << md;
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
  // An unknown entry is refused by the sweep's planning: the folder the benchmark made goes too.
  r = wmsim("benchmark --suite " + suite.string() + " --variants NoSuchVariant --out " + (dir / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("NoSuchVariant"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

}  // namespace
}  // namespace wmsim::test
