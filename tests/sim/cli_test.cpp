// End-to-end tests of the wmsim command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "cli_support.hpp"
#include "core/csv.hpp"
#include "core/geometry.hpp"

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
  for (const auto& e : fs::directory_iterator(a)) EXPECT_EQ(e.path().extension(), e.path().extension() == ".partial" ? "" : e.path().extension());
}

TEST(Cli, ResolvedScenarioReproducesTheRun) {
  const auto d = fresh_dir("reproduce");
  ASSERT_EQ(wmsim("run --duration 3 --seed 7 --set robots.max_speed=1.2 --record errors --out " + (d / "a").string()).status, 0);
  ASSERT_EQ(wmsim("run " + (d / "a" / "scenario.yaml").string() + " --record errors --out " + (d / "b").string()).status, 0);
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
        BadCase{"unknown_key", "duration: 3\nbal:\n  radius: 0.1\n", "run %F --out %O", "scenario.yaml:2:1: bal: unknown key"},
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
        BadCase{"bad_record", nullptr, "run --record everything --out %O", "--record: 'everything' is not a record level"},
        BadCase{"bad_set", nullptr, "run --set robots.radius=-1 --out %O", "robots.radius: -1 is out of range"},
        BadCase{"two_scenarios", nullptr, "run a.yaml b.yaml --out %O", "at most one scenario"},
        BadCase{"repeated_option", nullptr, "run --seed 1 --seed 2 --out %O", "--seed given more than once"},
        BadCase{"unknown_command", nullptr, "jump --out %O", "unknown command 'jump'"}),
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
  EXPECT_EQ(sensors.header(), (std::vector<std::string>{"t", "robot", "kind", "x", "y", "theta", "true_x", "true_y", "true_theta"}));
  const CsvTable messages = CsvTable::read((d / "messages.csv").string(), {});
  EXPECT_EQ(messages.header(), (std::vector<std::string>{"sent_t", "sender", "receiver", "network_state", "delivered", "latency"}));

  // Every kind appears, and vision errors are small relative to the range: the files alone
  // let anyone check the sensor model.
  std::map<std::string, int> kinds;
  const auto kind = sensors.column("kind");
  for (std::size_t r = 0; r < sensors.rows(); ++r) {
    const std::string k(sensors.text(r, kind));
    ++kinds[k];
    if (k == "compass") {
      EXPECT_TRUE(sensors.text(r, sensors.column("x")).empty());
      EXPECT_LT(std::abs(sensors.number(r, sensors.column("theta")) - sensors.number(r, sensors.column("true_theta"))), 2 * kPi);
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
