// End-to-end tests of C++ plugins: loaded, listed, run and swept beside the built-ins, and every
// way a plugin can fail reported as the plugin's, with exit status 1 and no finished-looking result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_support.hpp"
#include "core/csv.hpp"
#include "wmsim/world_model.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::slurp;
using test::wmsim;

const std::string kPlugin = TEST_PLUGIN;

TEST(Plugins, VariantsListsThePluginsWorldModels) {
  const auto r = wmsim("variants --plugin " + kPlugin);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("DeadReckoning"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("plugin " + kPlugin), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("T        pose_twist_pf"), std::string::npos) << r.out;
  // Without the plugin the name is unknown.
  const auto bad = wmsim("validate --variant DeadReckoning");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("'DeadReckoning' is not allowed"), std::string::npos) << bad.err;
}

TEST(Plugins, APluginVariantRunsAndIsScoredLikeABuiltIn) {
  const auto d = fresh_dir("plugin_run");
  const auto r = wmsim("run --plugin " + kPlugin + " --variant DeadReckoning --duration 3 --record errors --out " +
                       (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = CsvTable::read((d / "run" / "summary.csv").string(), {"variant", "network", "target_kind"});
  ASSERT_GT(t.rows(), 0u);
  EXPECT_EQ(t.text(0, 0), "DeadReckoning");
  EXPECT_NE(slurp(d / "run" / "scenario.yaml").find("variant: DeadReckoning"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "run" / "estimates.csv"));
}

struct FailCase {
  const char* variant;
  const char* expect;
};

class PluginFailures : public ::testing::TestWithParam<FailCase> {};

TEST_P(PluginFailures, EndTheRunWithExitOneNamingThePluginVariantRobotTimeAndCall) {
  const FailCase& c = GetParam();
  const auto d = fresh_dir(std::string("plugin_fail_") + c.variant);
  const auto r = wmsim("run --plugin " + kPlugin + " --variant " + c.variant + " --duration 3 --plugin-budget 0.5 --out " +
                       (d / "run").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("wmsim: plugin " + kPlugin + ": variant " + c.variant + ", robot alpha, t = 1.020 s, "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(d / "run")) << "a failed run must not look finished";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PluginFailures,
    ::testing::Values(FailCase{"Throws", "on_sensor_frame: threw the filter diverged (on purpose)"},
                      FailCase{"NaN", "report (self): not a finite number"},
                      FailCase{"Far", "report (ball): the estimate [500, 0] is more than 100 m outside the walls"},
                      FailCase{"Slow", "on_sensor_frame: took 1."}),
    [](const ::testing::TestParamInfo<FailCase>& i) { return std::string(i.param.variant); });

TEST(Plugins, APluginsOpponentTrackerServesTheBuiltInWorldModels) {
  const auto d = fresh_dir("plugin_opponents");
  const auto r = wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --plugin " + kPlugin +
                       " --set estimators.opponents=LastSightings --duration 3 --record errors --out " + (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string estimates = slurp(d / "run" / "estimates.csv");
  EXPECT_NE(estimates.find(",opponent:1,"), std::string::npos);
  EXPECT_NE(slurp(d / "run" / "summary.csv").find("T,good,opponents,gospa,"), std::string::npos);
  // A tracker that throws ends the run as the plugin's failure, leaving no folder behind.
  const auto fail = wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --plugin " + kPlugin +
                          " --set estimators.opponents=ThrowingTracker --duration 3 --out " + (d / "fail").string());
  EXPECT_EQ(fail.status, 1) << fail.err;
  EXPECT_NE(fail.err.find("wmsim: plugin " + kPlugin + ": opponent tracker ThrowingTracker, robot "), std::string::npos) << fail.err;
  EXPECT_NE(fail.err.find(": threw lost track of its tracks (on purpose)"), std::string::npos) << fail.err;
  EXPECT_FALSE(fs::exists(d / "fail"));
  // Without the plugin the name is unknown, and the message lists the built-in trackers.
  const auto bad = wmsim("validate " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --set estimators.opponents=LastSightings");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("estimators.opponents: 'LastSightings' is not allowed; allowed: one of gnn or none"), std::string::npos) << bad.err;
}

TEST(Plugins, LibrariesThatAreNotPluginsOfThisVersionAreRefused) {
  struct Case {
    std::string path, expect;
  };
  for (const Case& c : {Case{WRONG_VERSION_PLUGIN, "built for interface version " + std::to_string(kWorldModelInterfaceVersion + 1) +
                                                    ", this wmsim has " + std::to_string(kWorldModelInterfaceVersion)},
                        Case{NO_ENTRY_PLUGIN, "not a wmsim plugin (no wmsim_plugin_interface_version"},
                        Case{"/nonexistent/plugin.so", "cannot be loaded"}}) {
    const auto r = wmsim("variants --plugin " + c.path);
    EXPECT_EQ(r.status, 1) << c.path << "\n" << r.err;
    EXPECT_NE(r.err.find("wmsim: plugin " + c.path + ": " + c.expect), std::string::npos) << r.err;
  }
}

TEST(Plugins, APluginVariantHasNoComponentsToOverride) {
  const auto r = wmsim("validate --plugin " + kPlugin + " --variant DeadReckoning --set estimators.ball=kf");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("estimators.ball: 'kf' cannot override a component of variant DeadReckoning"), std::string::npos)
      << r.err;
}

TEST(Plugins, ASweepGoesOnPastAFailingPluginAndListsItsFailedRuns) {
  const auto d = fresh_dir("plugin_sweep");
  const auto r = wmsim("sweep --plugin " + kPlugin + " --variants T,DeadReckoning,Crash,Throws --networks good --seeds 1 "
                       "--duration 2 --jobs 2 --out " + (d / "s").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("2 run(s) of the sweep failed"), std::string::npos) << r.err;
  // SIGSEGV, or SIGABRT where a sanitizer catches the crash first.
  EXPECT_NE(r.err.find("run Crash-good-1: killed by signal "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run Throws-good-1: exit status 1: plugin " + kPlugin + ": variant Throws"), std::string::npos)
      << r.err;
  // The other runs finished; the sweep's summary is not written while runs are missing.
  EXPECT_TRUE(fs::exists(d / "s" / "runs" / "T-good-1" / "summary.csv"));
  EXPECT_TRUE(fs::exists(d / "s" / "runs" / "DeadReckoning-good-1" / "summary.csv"));
  EXPECT_FALSE(fs::exists(d / "s" / "runs" / "Crash-good-1"));
  EXPECT_FALSE(fs::exists(d / "s" / "summary.csv"));
}

// ----- Python ------------------------------------------------------------------------------------

const std::string kPythonExample = std::string(WMSIM_SOURCE_DIR) + "/examples/python/landmark_ekf.py";

double ball_median(const fs::path& summary, const std::string& variant) {
  const CsvTable t = CsvTable::read(summary.string(), {"variant", "target_kind", "quantity", "median"});
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.text(r, t.column("variant")) == variant && t.text(r, t.column("target_kind")) == "ball" &&
        t.text(r, t.column("quantity")) == "position") {
      return t.number(r, t.column("median"));
    }
  }
  return -1;
}

TEST(PythonPlugins, TheNumpyExampleIsSweptBesideTAndScored) {
  const auto d = fresh_dir("python_sweep");
  const auto r = wmsim("sweep --plugin " + kPythonExample + " --variants O,T,PyEKF --networks good --seeds 1 --duration 10 "
                       "--jobs 2 --out " + (d / "s").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const double o = ball_median(d / "s" / "summary.csv", "O"), py = ball_median(d / "s" / "summary.csv", "PyEKF");
  EXPECT_GT(py, 0.0);
  EXPECT_LT(py, o) << "the Python EKF's ball error is below naive O's";
  const auto rep = wmsim("report " + (d / "s").string());
  EXPECT_EQ(rep.status, 0) << rep.err;
  EXPECT_TRUE(fs::exists(d / "s" / "report.md"));
  // It reports covariances, as estimates.csv shows.
  const auto run = wmsim("run --plugin " + kPythonExample + " --variant PyEKF --duration 1 --record errors --out " +
                         (d / "run").string());
  ASSERT_EQ(run.status, 0) << run.err;
  const CsvTable e = CsvTable::read((d / "run" / "estimates.csv").string(), {"object", "cov_xx", "cov_theta"});
  ASSERT_GT(e.rows(), 0u);
  EXPECT_FALSE(e.text(0, e.column("cov_xx")).empty());
  // The replay needs no plugin: the variant is shown as recorded.
  const auto v = wmsim("render " + (d / "run").string() + " --frames " + (d / "frames").string() + " --size 320x180 --to 0.2");
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000000.png"));
}

TEST(PythonPlugins, APythonExceptionIsThePluginsWithItsTraceback) {
  const auto d = fresh_dir("python_fail");
  std::ofstream(d / "bad.py") << "class Bad:\n"
                                 "    def __init__(self, setup):\n        self.n = 0\n"
                                 "    def on_sensor_frame(self, f):\n        return {'pose': [0, 0, 0]}\n"
                                 "    def on_message(self, m):\n        pass\n"
                                 "    def report(self, t):\n        return self.helper(t)\n"
                                 "    def helper(self, t):\n        raise ValueError('no estimate yet')\n"
                                 "WORLD_MODELS = {'Bad': Bad}\n";
  const std::string plugin = (d / "bad.py").string();
  const auto r = wmsim("run --plugin " + plugin + " --variant Bad --duration 1 --out " + (d / "run").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("wmsim: plugin " + plugin + ": variant Bad, robot alpha, t = 0.000 s, report: threw ValueError: "
                       "no estimate yet (traceback: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bad.py:11 in helper"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "run"));
  // A module that does not import, or names no world models.
  std::ofstream(d / "syntax.py") << "def broken(:\n";
  const auto s = wmsim("variants --plugin " + (d / "syntax.py").string());
  EXPECT_EQ(s.status, 1);
  EXPECT_NE(s.err.find("cannot be loaded (SyntaxError"), std::string::npos) << s.err;
  std::ofstream(d / "empty.py") << "x = 1\n";
  const auto e = wmsim("variants --plugin " + (d / "empty.py").string());
  EXPECT_EQ(e.status, 1);
  EXPECT_NE(e.err.find("not a wmsim plugin (no WORLD_MODELS"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace wmsim
