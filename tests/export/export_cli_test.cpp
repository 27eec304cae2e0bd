// `wmsim export RUN_DIR --mcap FILE.mcap` through the program: determinism, the file's frame
// (read back with the tests' own MCAP reader) and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "tests/export/mcap_reader.hpp"
#include "tests/sim/cli_support.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

// The topics of the Channel records in the summary.
std::set<std::string> summary_topics(const std::string& f) {
  const test::Footer ft = test::footer(f);
  std::set<std::string> topics;
  for (const auto& r : test::records(f, ft.summary_start, ft.summary_offset_start)) {
    if (r.op != 0x04) continue;
    test::Cursor c{r.body};
    c.u16();
    c.u16();
    topics.emplace(c.str());
  }
  return topics;
}

TEST(ExportCli, TheSameRunFolderGivesTheSameBytesWithEveryChannelOfItsFiles) {
  const auto d = test::fresh_dir("export");
  const std::string run = (d / "run").string();
  ASSERT_EQ(test::wmsim("run --duration 2 --record full --seed 3 --out " + run).status, 0);
  const auto a = test::wmsim("export " + run + " --mcap " + (d / "a.mcap").string());
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.out.find("a.mcap"), std::string::npos) << a.out;
  // Into a folder not there yet.
  const auto b = test::wmsim("export " + run + " --mcap " + (d / "sub" / "b.mcap").string());
  ASSERT_EQ(b.status, 0) << b.err;
  const std::string fa = test::slurp(d / "a.mcap"), fb = test::slurp(d / "sub" / "b.mcap");
  EXPECT_EQ(fa, fb);
  EXPECT_FALSE(fs::exists(d / "a.mcap.partial"));
  ASSERT_GT(fa.size(), 1000u);
  EXPECT_EQ(fa.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  const auto topics = summary_topics(fa);
  for (const char* t : {"/scene", "/scene/estimates", "/tf", "/estimates/alpha/alpha", "/estimates/alpha/ball",
                        "/errors/alpha/self/pose", "/errors/beta/ball/position", "/sensors/gamma", "/messages"}) {
    EXPECT_EQ(topics.count(t), 1u) << t;
  }
  // Level full has no particles.
  for (const auto& t : topics) EXPECT_NE(t.rfind("/particles/", 0), 0u) << t;
}

// The names of the Schema records in the summary.
std::set<std::string> summary_schemas(const std::string& f) {
  const test::Footer ft = test::footer(f);
  std::set<std::string> names;
  for (const auto& r : test::records(f, ft.summary_start, ft.summary_offset_start)) {
    if (r.op != 0x03) continue;
    test::Cursor c{r.body};
    c.u16();
    names.emplace(c.str());
  }
  return names;
}

TEST(ExportCli, AMatchRunHasEachObserversOpponentTracksAndTheirErrors) {
  const auto d = test::fresh_dir("export_match");
  const std::string run = (d / "run").string();
  const std::string scenario = std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml";
  ASSERT_EQ(test::wmsim("run " + scenario + " --duration 1 --record full --out " + run).status, 0);
  const auto a = test::wmsim("export " + run + " --mcap " + (d / "a.mcap").string());
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(test::wmsim("export " + run + " --mcap " + (d / "b.mcap").string()).status, 0);
  const std::string fa = test::slurp(d / "a.mcap");
  EXPECT_EQ(fa, test::slurp(d / "b.mcap"));
  const auto topics = summary_topics(fa);
  for (const char* t : {"/scene", "/scene/estimates", "/tf", "/estimates/alpha/opponents", "/estimates/beta/opponents",
                        "/estimates/gamma/opponents", "/estimates/alpha/alpha", "/errors/alpha/opponents/gospa",
                        "/errors/gamma/opponents/cardinality_error", "/sensors/beta", "/inbox/alpha"}) {
    EXPECT_EQ(topics.count(t), 1u) << t;
  }
  // Tracks are not objects with a channel each, and the opponents have no inbox.
  for (const auto& t : topics) {
    EXPECT_EQ(t.find("opponent:"), std::string::npos) << t;
    EXPECT_EQ(t.find("opp1"), std::string::npos) << t;
  }
  EXPECT_EQ(summary_schemas(fa).count("wmsim.OpponentTracks"), 1u);
}

TEST(ExportCli, BadInputIsRefusedWithExitTwoAndNoFile) {
  const auto d = test::fresh_dir("export_bad");
  const std::string run = (d / "run").string(), low = (d / "low").string();
  ASSERT_EQ(test::wmsim("run --duration 1 --record errors --out " + run).status, 0);
  ASSERT_EQ(test::wmsim("run --duration 1 --record samples --out " + low).status, 0);
  // An unfinished run: no summary.csv.
  fs::create_directories(d / "unfinished");
  for (const char* f : {"scenario.yaml", "truth.csv"}) fs::copy_file(d / "run" / f, d / "unfinished" / f);
  // A cut truth.csv.
  fs::create_directories(d / "cut");
  for (const char* f : {"scenario.yaml", "summary.csv"}) fs::copy_file(d / "run" / f, d / "cut" / f);
  {
    const std::string truth = test::slurp(d / "run" / "truth.csv");
    std::ofstream(d / "cut" / "truth.csv") << truth.substr(0, truth.size() / 2);
  }
  const std::string out = (d / "x.mcap").string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"export " + (d / "none").string() + " --mcap " + out, "no such run folder"},
      {"export " + (d / "unfinished").string() + " --mcap " + out, "not a finished run"},
      {"export " + low + " --mcap " + out, "recorded below level errors"},
      {"export " + (d / "cut").string() + " --mcap " + out, "truth.csv"},
      {"export " + run, "--mcap"},
      {"export " + run + " --mcap " + (d / "x.mp4").string(), "FILE.mcap"},
      {"export --mcap " + out, "usage: wmsim export"},
  };
  EXPECT_NE(test::wmsim("help").out.find("export RUN_DIR --mcap FILE.mcap"), std::string::npos);
  for (const Case& c : cases) {
    const auto r = test::wmsim(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(out + ".partial")) << c.args;
  }
  // A failed export leaves an earlier file as it was.
  std::ofstream(out) << "earlier";
  EXPECT_EQ(test::wmsim("export " + (d / "cut").string() + " --mcap " + out).status, 2);
  EXPECT_EQ(test::slurp(out), "earlier");
}

}  // namespace
}  // namespace wmsim
