// End-to-end tests of C++ plugins: loaded, listed, run and swept beside the built-ins, and every
// way a plugin can fail reported as the plugin's, with exit status 1 and no finished-looking result.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_support.hpp"
#include "core/csv.hpp"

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
  const auto r = wmsim("run --plugin " + kPlugin + " --variant " + c.variant + " --duration 3 --plugin-budget 0.1 --out " +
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
                      FailCase{"Slow", "on_sensor_frame: took 0.3"}),
    [](const ::testing::TestParamInfo<FailCase>& i) { return std::string(i.param.variant); });

TEST(Plugins, LibrariesThatAreNotPluginsOfThisVersionAreRefused) {
  struct Case {
    std::string path, expect;
  };
  for (const Case& c : {Case{WRONG_VERSION_PLUGIN, "built for interface version 2, this wmsim has 1"},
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

}  // namespace
}  // namespace wmsim
