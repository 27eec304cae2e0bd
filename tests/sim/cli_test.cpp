// End-to-end tests of the wmsim command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <map>
#include <set>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_support.hpp"
#include "base/csv.hpp"
#include "base/geometry.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::slurp;
using test::wmsim;

TEST(Cli, RunWritesScenarioAndTruthDeterministically) {
  const auto d = fresh_dir("determinism");
  const auto a = d / "a", b = d / "b", c = d / "c";
  ASSERT_EQ(wmsim("run --duration 5 --record errors --out " + a.string()).status, 0);
  ASSERT_EQ(wmsim("run --duration 5 --record errors --out " + b.string()).status, 0);
  ASSERT_EQ(wmsim("run --duration 5 --record errors --seed 2 --out " + c.string()).status, 0);
  const std::string ta = slurp(a / "truth.csv");
  EXPECT_EQ(ta.substr(0, ta.find('\n')), "t,object,x,y,theta,vx,vy,omega");
  EXPECT_EQ(ta, slurp(b / "truth.csv"));
  EXPECT_NE(ta, slurp(c / "truth.csv"));
  // 5 s at 30 ms: periods 0..166, four objects each.
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 1 + 167 * 4);
  const std::string sa = slurp(a / "scenario.yaml");
  EXPECT_NE(sa.find("seed: 1 "), std::string::npos);
  EXPECT_NE(sa.find("duration: 5 "), std::string::npos);
  EXPECT_NE(slurp(c / "scenario.yaml").find("seed: 2 "), std::string::npos);
  // A finished run holds no file under its temporary name, and no staging folder is left beside it.
  for (const auto& e : fs::directory_iterator(a)) EXPECT_NE(e.path().extension(), ".partial") << e.path();
  EXPECT_FALSE(fs::exists(a.string() + ".partial"));
}

TEST(Cli, ResolvedScenarioReproducesTheRun) {
  const auto d = fresh_dir("reproduce");
  ASSERT_EQ(
      wmsim("run --duration 3 --seed 7 --set robots.max_speed=1.2 --record errors --out " + (d / "a").string()).status,
      0);
  ASSERT_EQ(
      wmsim("run " + (d / "a" / "scenario.yaml").string() + " --record errors --out " + (d / "b").string()).status, 0);
  EXPECT_EQ(slurp(d / "a" / "truth.csv"), slurp(d / "b" / "truth.csv"));
  EXPECT_EQ(slurp(d / "a" / "scenario.yaml"), slurp(d / "b" / "scenario.yaml"));
}

TEST(Cli, ValidatePrintsResolvedScenario) {
  const auto r = wmsim("validate " WMSIM_SOURCE_DIR "/scenarios/thesis.yaml --set seed=9");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("seed: 9 "), std::string::npos);
  EXPECT_NE(r.out.find("landmarks:"), std::string::npos);
}

struct BadCase {
  const char* name;
  const char* file_text;  // nullptr: no file is written; the args name what they need
  const char* args;       // %F is the scenario path, %O the output folder
  const char* expect;     // part of the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class CliBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadInput, ExitsTwoWithMessageAndWritesNothing) {
  const BadCase& c = GetParam();
  const auto d = fresh_dir(std::string("bad_") + c.name);
  const auto file = d / "scenario.yaml";
  if (c.file_text) std::ofstream(file, std::ios::binary) << c.file_text;
  const auto out = d / "out";
  std::string args = c.args;
  for (auto [key, value] : {std::pair<std::string, std::string>{"%F", file.string()}, {"%O", out.string()}}) {
    for (auto p = args.find(key); p != std::string::npos; p = args.find(key)) args.replace(p, 2, value);
  }
  const auto r = wmsim(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << "stderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "bad input wrote into --out";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadCase{"unknown_key", "duration: 3\nbal:\n  radius: 0.1\n", "run %F --out %O",
                "scenario.yaml:2:1: bal: unknown key"},
        BadCase{"duplicated_key", "duration: 3\nduration: 4\n", "run %F --out %O", "duration: duplicated key"},
        BadCase{"wrong_type", "duration: long\n", "run %F --out %O", "duration: expected a number, got 'long'"},
        BadCase{"negative_duration", "duration: -1\n", "run %F --out %O", "duration: -1 is out of range"},
        BadCase{"empty_file", "", "run %F --out %O", "empty scenario"},
        BadCase{"not_yaml", "{{{ this is: not: yaml", "run %F --out %O", "YAML syntax error"},
        BadCase{"missing_file", nullptr, "run %F --out %O", "no such scenario file"},
        BadCase{"unknown_option", nullptr, "run --speed 3 --out %O", "unknown option '--speed'"},
        BadCase{"missing_value", nullptr, "run --out %O --seed", "option --seed needs a value"},
        BadCase{"bad_seed", nullptr, "run --seed abc --out %O", "--seed abc"},
        BadCase{"bad_duration", nullptr, "run --duration -3 --out %O", "--duration -3: duration: -3 is out of range"},
        BadCase{"bad_network", nullptr, "run --network awful --out %O", "one of good, medium, bad or custom"},
        BadCase{"bad_variant", nullptr, "run --variant Z --out %O", "--variant Z"},
        BadCase{"bad_record", nullptr, "run --record everything --out %O",
                "--record: 'everything' is not a record level"},
        BadCase{"bad_set", nullptr, "run --set robots.radius=-1 --out %O", "robots.radius: -1 is out of range"},
        BadCase{"two_scenarios", nullptr, "run a.yaml b.yaml --out %O", "at most one scenario"},
        BadCase{"repeated_option", nullptr, "run --seed 1 --seed 2 --out %O", "--seed given more than once"},
        BadCase{"unknown_command", nullptr, "jump --out %O", "unknown command 'jump'"},
        BadCase{"event_after_end", "duration: 10\nevents:\n  - {t: 20, kind: hide, object: ball, duration: 1}\n",
                "run %F --out %O", "events[0].t: 20 s is after the end of the run"},
        BadCase{"second_document", "duration: 10\n---\nduration: 20\n", "run %F --out %O",
                "scenario.yaml:2:1: a second YAML document"},
        BadCase{"shorter_than_a_period", nullptr, "run --duration 1e-9 --out %O", "shorter than one period"},
        BadCase{"bad_variant_in_list", nullptr, "sweep --variants P,ZZ --seeds 1 --out %O",
                "--variants ZZ: estimators.variant: 'ZZ' is not allowed"},
        BadCase{"bad_network_in_list", nullptr, "sweep --networks good,awful --seeds 1 --out %O", "--networks awful:"},
        BadCase{"bad_memory_size", nullptr, "run --max-memory lots --out %O", "--max-memory lots: expected a size"},
        BadCase{"seed_range_backwards", nullptr, "sweep --variants O --seeds 5-2 --out %O",
                "--seeds 5-2: the last seed 2: expected a whole number from 5"},
        BadCase{"report_bad_margin", nullptr, "report %O --margin 1.5", "--margin 1.5: expected a fraction"},
        BadCase{"report_bad_alpha", nullptr, "report %O --alpha 0", "--alpha 0: expected a family-wise error rate"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(Cli, NoArgumentsPrintsUsageAndExitsTwo) {
  const auto r = wmsim("");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("usage: wmsim"), std::string::npos);
  EXPECT_EQ(wmsim("help").status, 0);
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

TEST(Cli, FullRecordWritesSensorsAndMessagesWithDocumentedColumns) {
  const auto d = test::fresh_dir("full");
  ASSERT_EQ(test::wmsim("run --duration 20 --network bad --record full --out " + d.string()).status, 0);
  const CsvTable sensors = CsvTable::read((d / "sensors.csv").string(), {});
  EXPECT_EQ(sensors.header(),
            (std::vector<std::string>{"t", "robot", "kind", "x", "y", "theta", "true_x", "true_y", "true_theta"}));
  const CsvTable messages = CsvTable::read((d / "messages.csv").string(), {});
  EXPECT_EQ(messages.header(),
            (std::vector<std::string>{"sent_t", "sender", "receiver", "network_state", "delivered", "latency"}));

  // Every kind appears, and vision errors are small relative to the range: the files alone
  // let anyone check the sensor model.
  std::map<std::string, int> kinds;
  const auto kind = sensors.column("kind");
  for (std::size_t r = 0; r < sensors.rows(); ++r) {
    const std::string k(sensors.text(r, kind));
    ++kinds[k];
    if (k == "compass") {
      EXPECT_TRUE(sensors.text(r, sensors.column("x")).empty());
      EXPECT_LT(std::abs(sensors.number(r, sensors.column("theta")) - sensors.number(r, sensors.column("true_theta"))),
                2 * kPi);
    } else if (k != "odometry") {
      EXPECT_TRUE(sensors.text(r, sensors.column("theta")).empty());
      const double tx = sensors.number(r, sensors.column("true_x")), ty = sensors.number(r, sensors.column("true_y"));
      EXPECT_LE(std::hypot(tx, ty), 4.0 + 1e-6);
    }
  }
  for (const char* k : {"odometry", "compass", "landmark", "ball", "teammate"}) EXPECT_GT(kinds[k], 0) << k;
  EXPECT_EQ(kinds["odometry"], 3 * 667);  // one per robot and period

  // Messages: one row per message and receiver; latency empty exactly when lost, at least the
  // state's minimum otherwise.
  EXPECT_EQ(messages.rows(), 667u * 3 * 2);
  int lost = 0;
  for (std::size_t r = 0; r < messages.rows(); ++r) {
    const bool delivered = messages.text(r, messages.column("delivered")) == "1";
    const std::string state(messages.text(r, messages.column("network_state")));
    ASSERT_TRUE(state == "good" || state == "bad") << state;
    if (!delivered) {
      ++lost;
      EXPECT_TRUE(messages.text(r, messages.column("latency")).empty());
    } else {
      EXPECT_GE(messages.number(r, messages.column("latency")), state == "good" ? 0.02 : 0.15);
    }
    EXPECT_NE(messages.text(r, messages.column("sender")), messages.text(r, messages.column("receiver")));
  }
  EXPECT_GT(lost, 0);
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

// Every file of a run folder, by name.
std::map<std::string, std::string> folder_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = test::slurp(e.path());
  return files;
}

TEST(Cli, RunIsAPureFunctionOfScenarioAndSeed) {
  const auto d = test::fresh_dir("pure");
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(
        test::wmsim("run --variant T --network bad --duration 6 --seed 3 --record full --out " + (d / name).string())
            .status,
        0);
  }
  const auto a = folder_files(d / "a"), b = folder_files(d / "b");
  for (const char* f : {"scenario.yaml", "truth.csv", "sensors.csv", "messages.csv", "estimates.csv", "errors.csv",
                        "errors.bin", "summary.csv"}) {
    ASSERT_TRUE(a.count(f)) << f;
    EXPECT_EQ(a.at(f), b.at(f)) << f << " differs between two identical runs";
  }
  EXPECT_EQ(a.size(), b.size());
}

TEST(Cli, EveryVariantRunsOnEveryNetworkWithFiniteEstimates) {
  const auto d = test::fresh_dir("variants");
  for (const char* v : {"O", "P", "Q", "R", "RB", "S", "SB", "SC", "SD", "T"}) {
    for (const char* net : {"good", "medium", "bad"}) {
      const fs::path out = d / (std::string(v) + "-" + net);
      const auto r = test::wmsim(std::string("run --variant ") + v + " --network " + net +
                                 " --duration 30 --record errors --out " + out.string());
      ASSERT_EQ(r.status, 0) << v << " " << net << ": " << r.err;
      const CsvTable est = CsvTable::read((out / "estimates.csv").string(),
                                          {"observer", "object", "x", "y", "theta", "vx", "vy", "omega"});
      std::map<std::string, int> pairs;
      for (std::size_t i = 0; i < est.rows(); ++i) {
        for (const char* c : {"x", "y", "theta", "vx", "vy", "omega"})
          ASSERT_TRUE(std::isfinite(est.number(i, est.column(c)))) << v << " " << net;
        ++pairs[std::string(est.text(i, est.column("observer"))) + ">" +
                std::string(est.text(i, est.column("object")))];
      }
      // Every robot estimates itself, both teammates and the ball.
      EXPECT_EQ(pairs.size(), 12u) << v << " " << net;
    }
  }
}

// Median self-pose error of a run from its summary.csv.
double median_of(const fs::path& run, const std::string& kind, const std::string& quantity) {
  const CsvTable t = CsvTable::read((run / "summary.csv").string(), {"target_kind", "quantity", "median"});
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (t.text(i, t.column("target_kind")) == kind && t.text(i, t.column("quantity")) == quantity)
      return t.number(i, t.column("median"));
  ADD_FAILURE() << "no " << kind << " " << quantity << " in " << run;
  return 0;
}

TEST(Cli, FilteringLocalizesFarBetterThanOdometry) {
  const auto d = test::fresh_dir("filtering");
  for (const char* v : {"O", "P", "T"}) {
    ASSERT_EQ(
        test::wmsim(std::string("run --variant ") + v + " --duration 60 --record summary --out " + (d / v).string())
            .status,
        0);
  }
  const double o = median_of(d / "O", "self", "pose");
  EXPECT_GT(o, 0.5);
  for (const char* v : {"P", "T"}) EXPECT_LT(median_of(d / v, "self", "pose"), 0.1 * o) << v;
}

TEST(Cli, SweepIsByteIdenticalWithOneAndTwoJobsAndAfterAnInterruption) {
  const auto d = test::fresh_dir("sweep");
  const std::string grid = "sweep --variants P,T --networks good,bad --seeds 2 --duration 4 ";
  ASSERT_EQ(test::wmsim(grid + "--jobs 1 --out " + (d / "one").string()).status, 0);
  ASSERT_EQ(test::wmsim(grid + "--jobs 2 --out " + (d / "two").string()).status, 0);
  const std::string one = test::slurp(d / "one" / "summary.csv");
  EXPECT_EQ(one, test::slurp(d / "two" / "summary.csv"));
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 1 + 2 * 2 * 6);
  // A run inside the sweep equals the same run made alone.
  ASSERT_EQ(test::wmsim("run --variant T --network bad --seed 2 --duration 4 --record summary --out " +
                        (d / "alone").string())
                .status,
            0);
  EXPECT_EQ(test::slurp(d / "alone" / "summary.csv"), test::slurp(d / "one" / "runs" / "T-bad-2" / "summary.csv"));
  // Interrupted: one run left half-written (no summary.csv), another never started.
  fs::remove(d / "two" / "runs" / "P-bad-1" / "summary.csv");
  fs::remove_all(d / "two" / "runs" / "T-good-2");
  fs::remove(d / "two" / "summary.csv");
  const auto resumed = test::wmsim(grid + "--jobs 2 --out " + (d / "two").string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("8 runs (6 done before, 2 run now)"), std::string::npos) << resumed.out;
  EXPECT_EQ(one, test::slurp(d / "two" / "summary.csv"));
  // The same folder with another scenario (an override here): every finished run is stale.
  const auto changed =
      test::wmsim(grid + "--set estimators.teammate_pf.particles=20 --jobs 2 --out " + (d / "two").string());
  ASSERT_EQ(changed.status, 0) << changed.err;
  EXPECT_NE(changed.out.find("8 runs (0 done before, 8 run now, 8 of them stale: 8 made from another scenario)"),
            std::string::npos)
      << changed.out;
  EXPECT_NE(test::slurp(d / "two" / "runs" / "T-bad-1" / "scenario.yaml").find("particles: 20 "), std::string::npos);
}

TEST(Cli, ASweepOverASpaceFillingDesignRunsOneCellPerPoint) {
  const auto d = fresh_dir("cli_design");
  const std::string design =
      "sweep --design lhs:4 --range sensors.vision.range=2:6 --range estimators.ball_pf.particles=50:400 "
      "--variants O --networks good --seeds 1 --duration 1 --out ";
  const auto r = test::wmsim(design + (d / "a").string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> cells;
  for (const auto& e : fs::directory_iterator(d / "a" / "runs")) cells.push_back(e.path().filename().string());
  ASSERT_EQ(cells.size(), 4u);
  for (const std::string& c : cells) {
    EXPECT_NE(c.find("sensors.vision.range="), std::string::npos) << c;
    EXPECT_NE(c.find(",estimators.ball_pf.particles="), std::string::npos) << c;
    EXPECT_EQ(c.find('.', c.rfind('=')), std::string::npos) << c << ": a particle count is a whole number";
  }
  const std::string yaml = slurp(d / "a" / "sweep.yaml");
  EXPECT_NE(yaml.find("design: points"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("points: \"lhs:4, design seed 1\""), std::string::npos) << yaml;
  // The same design again is the same cells; another design seed, other cells.
  ASSERT_EQ(test::wmsim(design + (d / "b").string()).status, 0);
  EXPECT_EQ(slurp(d / "b" / "sweep.yaml"), yaml);
  ASSERT_EQ(test::wmsim(design + (d / "c").string() + " --design-seed 2").status, 0);
  EXPECT_NE(slurp(d / "c" / "sweep.yaml"), yaml);
  // A key of words takes levels, shared out evenly: two points each of four.
  const auto levels = test::wmsim(
      "sweep --design lhs:4 --range network.links=shared,per_link --range sensors.vision.range=2:6 --variants O "
      "--networks good --seeds 1 --duration 1 --out " +
      (d / "levels").string());
  ASSERT_EQ(levels.status, 0) << levels.err;
  std::map<std::string, int> links;
  for (const auto& e : fs::directory_iterator(d / "levels" / "runs")) {
    const std::string c = e.path().filename().string();
    ++links[c.substr(0, c.find(','))];
  }
  EXPECT_EQ(links, (std::map<std::string, int>{{"network.links=per_link", 2}, {"network.links=shared", 2}}));
  struct Bad {
    std::string args, expect;
  };
  for (const Bad& b : {Bad{"--design lhs:4", "--design lhs:4: give each key's range with --range"},
                       Bad{"--design box:4 --range sensors.vision.range=2:6", "allowed: lhs:N"},
                       Bad{"--design lhs:4 --range sensors.vision.range=6:2", "6 is not below 2"},
                       Bad{"--range sensors.vision.range=2:6", "--range and --design-seed go with --design lhs:N"},
                       Bad{"--design lhs:4 --range sensors.vision.range=2:6 --grid sensors.compass.sigma=0.1,0.2",
                           "cannot be combined with --grid or --vary"},
                       Bad{"--design lhs:4 --range network.links=shared,shared", "the level 'shared' is given twice"},
                       Bad{"--design lhs:4 --range network.links=shared,", "an empty value"},
                       Bad{"--design lhs:4 --range 'robots.team=[{name: a, start: [0, 0, 0]}]'", "one level only"},
                       Bad{"--design lhs:4 --range network.links=shared,sometimes", "sometimes"}}) {
    const auto e = test::wmsim("sweep " + b.args + " --variants O --networks good --seeds 1 --duration 1 --out " +
                               (d / "bad").string());
    EXPECT_EQ(e.status, 2) << b.args;
    EXPECT_NE(e.err.find(b.expect), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(d / "bad")) << b.args;
  }
}

TEST(Cli, ASweepOfASeedRangeRunsThoseSeedsAndItsReportNamesThem) {
  // The tuning split's seeds (1001-1100): a sweep of some, and a report that says they are tuning seeds.
  const auto d = fresh_dir("cli_seed_range");
  const auto r = test::wmsim("sweep --variants O,P --networks good --seeds 1001-1003 --duration 1 --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> runs;
  for (const auto& e : fs::directory_iterator(d / "runs")) runs.push_back(e.path().filename().string());
  std::sort(runs.begin(), runs.end());
  EXPECT_EQ(runs, (std::vector<std::string>{"O-good-1001", "O-good-1002", "O-good-1003", "P-good-1001", "P-good-1002",
                                            "P-good-1003"}));
  ASSERT_EQ(test::wmsim("report " + d.string()).status, 0);
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("- **Seeds:** 1001–1003 (3 per variant and network)"), std::string::npos) << md.substr(0, 800);
  EXPECT_NE(md.find("**seeds 1001–1003 of this sweep are tuning seeds**"), std::string::npos);
}

TEST(Cli, SweepCompareAndReportRejectBadInput) {
  const auto d = test::fresh_dir("sweep_bad");
  EXPECT_EQ(test::wmsim("sweep --variants P,Z --seeds 1 --duration 1 --out " + (d / "s").string()).status, 2);
  EXPECT_FALSE(fs::exists(d / "s" / "runs"));
  EXPECT_EQ(test::wmsim("sweep --seeds 0 --out " + (d / "s").string()).status, 2);
  EXPECT_EQ(test::wmsim("sweep --variants P").status, 2);
  EXPECT_EQ(test::wmsim("compare " + (d / "none").string() + " P T").status, 2);
  EXPECT_EQ(test::wmsim("report " + (d / "none").string()).status, 2);
  EXPECT_EQ(test::wmsim("compare " + d.string()).status, 2);
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

using test::spawn_wmsim;

// What is left in the folder: the complete files (no .partial) and the partial ones.
std::pair<std::set<std::string>, std::set<std::string>> leftovers(const fs::path& dir) {
  std::set<std::string> whole, partial;
  if (!fs::exists(dir)) return {whole, partial};
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    (e.path().extension() == ".partial" ? partial : whole).insert(n);
  }
  return {whole, partial};
}

void wait_for_file(const fs::path& p) {
  for (int i = 0; i < 400 && !fs::exists(p); ++i) usleep(10000);
}

TEST(Cli, KilledRunLeavesNoFileThatLooksComplete) {
  const auto d = test::fresh_dir("sigkill");
  const fs::path staging = d.string() + ".partial";
  const pid_t pid = spawn_wmsim("run --duration 3600 --record full --out " + d.string());
  wait_for_file(staging / "truth.csv.partial");
  usleep(200000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // The run folder is not there under its real name; its staging folder holds only the resolved
  // scenario and its provenance whole, every recording still .partial, and no summary.
  EXPECT_FALSE(fs::exists(d));
  const auto [whole, partial] = leftovers(staging);
  EXPECT_EQ(whole, (std::set<std::string>{"scenario.yaml", "provenance.yaml"}));
  EXPECT_TRUE(partial.count("truth.csv.partial"));
  // The next run into the folder takes the staging folder over and completes.
  const auto r = test::wmsim("run --duration 1 --record summary --out " + d.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "summary.csv"));
  EXPECT_FALSE(fs::exists(staging));
}

TEST(Cli, InterruptedRunStopsCleanly) {
  const auto d = test::fresh_dir("sigint");
  const fs::path staging = d.string() + ".partial";
  const pid_t pid = spawn_wmsim("run --duration 3600 --record full --out " + d.string());
  wait_for_file(staging / "truth.csv.partial");
  usleep(200000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(d));
  EXPECT_FALSE(fs::exists(staging));
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

TEST(Cli, RenderMakesAVideoAndFramesOfARun) {
  const auto d = test::fresh_dir("render");
  ASSERT_EQ(test::wmsim("run --duration 2 --record full --out " + (d / "run").string()).status, 0);
  const auto v =
      test::wmsim("render " + (d / "run").string() + " --out " + (d / "run.mp4").string() + " --size 320x180");
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_GT(fs::file_size(d / "run.mp4"), 1000u);
  // Not a terminal: a plain progress line at each tenth of the 60 frames, the last at the end.
  EXPECT_NE(v.err.find("wmsim render: 6/60 frames (10 %), "), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("wmsim render: 60/60 frames (100 %), "), std::string::npos) << v.err;
  EXPECT_EQ(v.err.find('\r'), std::string::npos);
  const auto f = test::wmsim("render " + (d / "run").string() + " --frames " + (d / "frames").string() +
                             " --size 320x180 --fps 10 --from 0.5 --to 1.0 --focus beta");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000000.png"));
}

TEST(Cli, RenderRejectsBadRecordingsAndArguments) {
  const auto d = test::fresh_dir("render_bad");
  ASSERT_EQ(test::wmsim("run --duration 1 --record errors --out " + (d / "run").string()).status, 0);
  const std::string run = (d / "run").string();
  struct Case {
    std::string args, expect;
  };
  // A truncated copy of the run.
  fs::create_directories(d / "cut");
  fs::copy_file(d / "run" / "scenario.yaml", d / "cut" / "scenario.yaml");
  fs::copy_file(d / "run" / "summary.csv", d / "cut" / "summary.csv");
  {
    const std::string truth = test::slurp(d / "run" / "truth.csv");
    std::ofstream(d / "cut" / "truth.csv") << truth.substr(0, truth.size() / 2);
  }
  const std::vector<Case> cases = {
      {"render " + (d / "none").string() + " --out " + (d / "x.mp4").string(), "no such run folder"},
      {"render " + (d / "cut").string() + " --out " + (d / "x.mp4").string(), "truth.csv"},
      {"render " + run, "exactly one of --out"},
      {"render " + run + " --out a.mp4 --frames f", "exactly one of --out"},
      {"render " + run + " --out " + (d / "x.mp4").string() + " --size big", "--size big"},
      {"render " + run + " --out " + (d / "x.mp4").string() + " --fps -1", "fps"},
      {"render " + run + " --out " + (d / "x.mp4").string() + " --focus delta", "--focus delta"},
  };
  for (const Case& c : cases) {
    const auto r = test::wmsim(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "x.mp4")) << c.args;
  }
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

TEST(Cli, PlotOverTimeDrawsARunsOpponentsIntoItsFolderWhichARunStillReplaces) {
  const auto d = fresh_dir("plot_over_time");
  const std::string run = (d / "match").string();
  ASSERT_EQ(
      wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --duration 4 --record errors --out " + run)
          .status,
      0);
  const auto r = wmsim("plot " + run + " --over-time");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("time-opponents.png"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(d / "match" / "time-opponents.png").substr(1, 3), "PNG");
  ASSERT_EQ(wmsim("plot " + run + " --over-time --target teammate").status, 0);
  EXPECT_TRUE(std::filesystem::exists(d / "match" / "time-teammate.png"));
  // A run into the same folder replaces it, figures and all.
  ASSERT_EQ(wmsim("run --duration 2 --record errors --out " + run).status, 0);
  EXPECT_FALSE(std::filesystem::exists(d / "match" / "time-opponents.png"));
  // The thesis world has no opponents to draw; a run without errors.csv nothing at all.
  const auto none = wmsim("plot " + run + " --over-time --target opponents");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no rows of target kind opponents (the scenario has no opponents)"), std::string::npos)
      << none.err;
  ASSERT_EQ(wmsim("run --duration 2 --record summary --out " + (d / "small").string()).status, 0);
  const auto small = wmsim("plot " + (d / "small").string() + " --over-time");
  EXPECT_EQ(small.status, 2);
  EXPECT_NE(small.err.find("no errors.csv"), std::string::npos) << small.err;
  EXPECT_EQ(wmsim("plot " + run + " --over-time --x seed").status, 2);
}

}  // namespace
}  // namespace wmsim
