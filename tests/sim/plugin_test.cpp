// End-to-end tests of C++ plugins: loaded, listed, run and swept beside the built-ins, and every
// way a plugin can fail reported as the plugin's, with exit status 1 and no finished-looking result.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_support.hpp"
#include "base/csv.hpp"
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
  EXPECT_NE(bad.err.find("(a plugin's variant needs its plugin: --plugin PATH.so or PATH.py)"), std::string::npos)
      << bad.err;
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
  const auto r = wmsim("run --plugin " + kPlugin + " --variant " + c.variant +
                       " --duration 3 --plugin-budget 0.5 --out " + (d / "run").string());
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
                      // A call past the budget is stopped there, not when it returns.
                      FailCase{"Slow", "on_sensor_frame: did not return within the budget of 0.5 s (--plugin-budget)"}),
    [](const ::testing::TestParamInfo<FailCase>& i) { return std::string(i.param.variant); });

// A plugin that never returns, crashes or ends the process: the run is supervised (a child
// process), so each is the plugin's failure, named with its call, and no folder is left.
struct FatalCase {
  const char* variant;
  std::string expect;  ///< in the one line of stderr
  std::string
      under_sanitizer;  ///< or this: a sanitizer's own handler (abort_on_error, its leak check at exit) intervened
};

class PluginFatal : public ::testing::TestWithParam<FatalCase> {};

TEST_P(PluginFatal, EndsTheRunWithExitOneNamingTheCallAndLeavesNoFolder) {
  const FatalCase& c = GetParam();
  const auto d = fresh_dir(std::string("plugin_fatal_") + c.variant);
  const auto start = std::chrono::steady_clock::now();
  const auto r = wmsim("run --plugin " + kPlugin + " --variant " + c.variant +
                       " --duration 3 --plugin-budget 1 --out " + (d / "run").string());
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(r.err.find(c.expect) != std::string::npos ||
              (!c.under_sanitizer.empty() && r.err.find(c.under_sanitizer) != std::string::npos))
      << r.err;
  EXPECT_LT(took, 20.0) << "a hung plugin is stopped at its budget";
  EXPECT_FALSE(fs::exists(d / "run"));
  EXPECT_FALSE(fs::exists(d / "run.partial"));
}

const std::string kAt = " of variant ";
INSTANTIATE_TEST_SUITE_P(
    Cases, PluginFatal,
    ::testing::Values(
        FatalCase{"Hang",
                  "wmsim: plugin " + kPlugin +
                      ": variant Hang, robot alpha, t = 1.020 s, on_sensor_frame: did not "
                      "return within the budget of 1 s (--plugin-budget); it was stopped",
                  ""},
        FatalCase{"HangInReport",
                  "variant HangInReport, robot alpha, t = 1.020 s, report: did not return within the budget", ""},
        FatalCase{"Crash",
                  "wmsim: plugin " + kPlugin +
                      " crashed (SIGSEGV) in on_sensor_frame of variant Crash, robot alpha, "
                      "at t = 1.020 s",
                  "crashed (SIGABRT) in on_sensor_frame of variant Crash, robot alpha, at t = 1.020 s"},
        FatalCase{"Terminate", "crashed (SIGABRT) in on_sensor_frame of variant Terminate, robot alpha, at t = 1.020 s",
                  ""},
        FatalCase{"Overflow", "crashed (SIGSEGV) in on_sensor_frame of variant Overflow, robot alpha, at t = 1.020 s",
                  "crashed (SIGABRT) in on_sensor_frame of variant Overflow, robot alpha, at t = 1.020 s"},
        FatalCase{"ExitZero",
                  "wmsim: plugin " + kPlugin +
                      " ended the run's process (exit status 0) in on_sensor_frame of "
                      "variant ExitZero, robot alpha, at t = 1.020 s, before the run finished",
                  "ended the run's process (exit status "},
        FatalCase{"NullFactory",
                  "wmsim: plugin " + kPlugin +
                      ": variant NullFactory, robot alpha, its factory: made no world "
                      "model (a null pointer)",
                  ""},
        FatalCase{"FactoryThrows",
                  "wmsim: plugin " + kPlugin +
                      ": variant FactoryThrows, robot alpha, its factory: threw no "
                      "map for this field (on purpose)",
                  ""}),
    [](const ::testing::TestParamInfo<FatalCase>& i) { return std::string(i.param.variant); });

TEST(Plugins, SelectiveReportingIsVisibleAndTheReportJudgesPluginsAgainstABaseline) {
  const auto d = fresh_dir("plugin_coverage");
  const auto r = wmsim("sweep --plugin " + kPlugin +
                       " --variants DeadReckoning,SeenBallOnly --networks good,bad --seeds 2 "
                       "--duration 4 --jobs 2 --out " +
                       (d / "s").string());
  ASSERT_EQ(r.status, 0) << r.err;
  // Every run's summary.csv and the pooled one give each target's report times and coverage.
  const CsvTable t =
      CsvTable::read((d / "s" / "summary.csv").string(), {"variant", "target_kind", "n", "report_times", "coverage"});
  double full = -1, selective = -1;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text(i, t.column("target_kind")) != "ball") continue;
    const double c = t.number(i, t.column("coverage"));
    EXPECT_NEAR(c, t.number(i, t.column("n")) / t.number(i, t.column("report_times")), 1e-6);
    (t.text(i, 0) == "SeenBallOnly" ? selective : full) = c;
  }
  EXPECT_GT(full, 0.9);
  EXPECT_LT(selective, full - 0.05);
  const auto rep = wmsim("report " + (d / "s").string() + " --baseline DeadReckoning");
  ASSERT_EQ(rep.status, 0) << rep.err;
  const std::string md = slurp(d / "s" / "report.md");
  EXPECT_NE(md.find("## Against the baseline DeadReckoning"), std::string::npos);
  EXPECT_NE(md.find("### SeenBallOnly: DeadReckoning vs SeenBallOnly"), std::string::npos);
  EXPECT_NE(md.find("(coverage differs: A scored on 100.0 % of report times, B on "), std::string::npos)
      << md.substr(0, 4000);
  // Not the thesis's findings, which these variants cannot answer.
  EXPECT_EQ(md.find("Findings of the thesis"), std::string::npos);
  EXPECT_EQ(md.find("not run ("), std::string::npos);
  const auto bad = wmsim("report " + (d / "s").string() + " --baseline T");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--baseline T: not a variant of the sweep in "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("it has DeadReckoning, SeenBallOnly"), std::string::npos) << bad.err;
}

// A plugin's own parameters: a scenario section plugins.NAME handed to the plugin at set-up,
// checked by it (a refusal is bad input with where it was given), recorded in scenario.yaml and
// sweepable as any key.
TEST(Plugins, APluginsOwnParametersAreCheckedRecordedAndSwept) {
  const auto d = fresh_dir("plugin_params");
  for (const std::string& plugin : {kPlugin, std::string(WMSIM_SOURCE_DIR) + "/tests/sim/plugins/python_faults.py"}) {
    SCOPED_TRACE(plugin);
    const auto run = wmsim("run --plugin " + plugin +
                           " --variant Tunable --set plugins.Tunable.offset=2 --duration 2 "
                           "--record summary --out " +
                           (d / "run").string());
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string yaml = slurp(d / "run" / "scenario.yaml");
    EXPECT_NE(yaml.find("\nplugins:"), std::string::npos) << yaml;
    EXPECT_NE(yaml.find("  Tunable:\n    offset: 2\n"), std::string::npos) << yaml;
    // The model got it: its own x is 2 m off.
    const auto rows = CsvTable::read((d / "run" / "summary.csv").string(), {"target_kind", "quantity", "median"});
    EXPECT_NEAR(rows.number(0, rows.column("median")), 2.0, 0.5);
    // Refused with the file, line and column where it was given.
    std::ofstream(d / "bad.yaml")
        << "duration: 2\nestimators:\n  variant: Tunable\nplugins:\n  Tunable:\n    offset: 7\n";
    const auto bad =
        wmsim("run " + (d / "bad.yaml").string() + " --plugin " + plugin + " --out " + (d / "bad").string());
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_NE(bad.err.find((d / "bad.yaml").string() + ":6:5: plugins.Tunable.offset: 7 is refused by plugin " +
                           plugin + ": "),
              std::string::npos)
        << bad.err;
    EXPECT_FALSE(fs::exists(d / "bad"));
    const auto unknown = wmsim("validate --plugin " + plugin + " --variant Tunable --set plugins.Tunable.ofset=1");
    EXPECT_EQ(unknown.status, 2);
    EXPECT_NE(unknown.err.find("--set plugins.Tunable.ofset=1: plugins.Tunable.ofset: 1 is refused by plugin "),
              std::string::npos)
        << unknown.err;
  }
  // A section for a name no plugin registers, or for one that takes no parameters.
  const auto none = wmsim("validate --set plugins.Nope.x=1");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(
      none.err.find("plugins.Nope.x: no plugin loaded registers a variant or component Nope; no plugin is loaded"),
      std::string::npos)
      << none.err;
  const auto fixed = wmsim("validate --plugin " + kPlugin + " --set plugins.DeadReckoning.x=1");
  EXPECT_EQ(fixed.status, 2);
  EXPECT_NE(fixed.err.find("1 is refused: DeadReckoning of plugin " + kPlugin + " takes no parameters"),
            std::string::npos)
      << fixed.err;
  // An axis of a sweep like any key; a refused value names the option and the cell.
  const auto sweep = wmsim("sweep --plugin " + kPlugin +
                           " --variants Tunable --networks good --seeds 1 --duration 2 "
                           "--grid plugins.Tunable.offset=0,1 --out " +
                           (d / "s").string());
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  const CsvTable t =
      CsvTable::read((d / "s" / "summary.csv").string(), {"plugins.Tunable.offset", "quantity", "median"});
  ASSERT_GE(t.rows(), 7u);
  EXPECT_LT(t.number(0, t.column("median")), 0.5);  // offset 0, self pose
  EXPECT_GT(t.number(6, t.column("median")), 0.5);  // offset 1, self pose
  const auto grid = wmsim("sweep --plugin " + kPlugin +
                          " --variants Tunable --networks good --seeds 1 --duration 2 "
                          "--grid plugins.Tunable.offset=0,9 --out " +
                          (d / "s2").string());
  EXPECT_EQ(grid.status, 2);
  EXPECT_NE(grid.err.find("--grid plugins.Tunable.offset=9: plugins.Tunable.offset: 9 is refused by plugin "),
            std::string::npos)
      << grid.err;
}

TEST(Plugins, AHungOpponentTrackerIsStoppedAtItsBudget) {
  const auto d = fresh_dir("plugin_hung_tracker");
  const auto r =
      wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --plugin " + kPlugin +
            " --set estimators.opponents=HangingTracker --duration 3 --plugin-budget 1 --out " + (d / "run").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("wmsim: plugin " + kPlugin +
                       ": opponent tracker HangingTracker, robot alpha, t = 1.020 s, look: did "
                       "not return within the budget of 1 s"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d / "run"));
}

TEST(Plugins, SigtermEndsARunWhosePluginNeverReturns) {
  const auto d = fresh_dir("plugin_sigterm");
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = test::spawn_wmsim(
      "run --plugin " + kPlugin + " --variant Hang --duration 3 --plugin-budget 1000 --out " + (d / "run").string());
  // Into the hang (it starts at t = 1 s, a few milliseconds in).
  usleep(1500000);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_LT(took, 10.0);
  EXPECT_FALSE(fs::exists(d / "run"));
  EXPECT_FALSE(fs::exists(d / "run.partial"));
}

TEST(Plugins, APluginsOpponentTrackerServesTheBuiltInWorldModels) {
  const auto d = fresh_dir("plugin_opponents");
  const auto r =
      wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --plugin " + kPlugin +
            " --set estimators.opponents=LastSightings --duration 3 --record errors --out " + (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string estimates = slurp(d / "run" / "estimates.csv");
  EXPECT_NE(estimates.find(",opponent:1,"), std::string::npos);
  EXPECT_NE(slurp(d / "run" / "summary.csv").find("T,good,opponents,gospa,"), std::string::npos);
  // A tracker that throws ends the run as the plugin's failure, leaving no folder behind.
  const auto fail = wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --plugin " + kPlugin +
                          " --set estimators.opponents=ThrowingTracker --duration 3 --out " + (d / "fail").string());
  EXPECT_EQ(fail.status, 1) << fail.err;
  EXPECT_NE(fail.err.find("wmsim: plugin " + kPlugin + ": opponent tracker ThrowingTracker, robot "), std::string::npos)
      << fail.err;
  EXPECT_NE(fail.err.find(": threw lost track of its tracks (on purpose)"), std::string::npos) << fail.err;
  EXPECT_FALSE(fs::exists(d / "fail"));
  // Without the plugin the name is unknown, and the message lists the built-in trackers.
  const auto bad = wmsim("validate " + std::string(WMSIM_SOURCE_DIR) +
                         "/scenarios/match.yaml --set estimators.opponents=LastSightings");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("estimators.opponents: 'LastSightings' is not allowed; allowed: one of gnn or none"),
            std::string::npos)
      << bad.err;
}

TEST(Plugins, APluginsComponentsAreComposedWithTheBuiltInsByAVariantLine) {
  const auto d = fresh_dir("plugin_components");
  // The variant line: T with the plugin's ball tracker; the same runs twice byte for byte.
  for (const char* out : {"a", "b"}) {
    const auto r =
        wmsim("run --plugin " + kPlugin + " --variant TLast --duration 3 --record errors --out " + (d / out).string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(slurp(d / "a" / "estimates.csv"), slurp(d / "b" / "estimates.csv"));
  const std::string provenance = slurp(d / "a" / "provenance.yaml");
  EXPECT_NE(provenance.find("role: variant\n    name: TLast"), std::string::npos) << provenance;
  EXPECT_NE(provenance.find("role: ball_tracker\n    name: last_sighting"), std::string::npos) << provenance;
  // T's own localization and teammates: the same self estimates as T's run, the ball the plugin's.
  const auto t = wmsim("run --variant T --duration 3 --record errors --out " + (d / "t").string());
  ASSERT_EQ(t.status, 0) << t.err;
  const auto rows_of = [](const std::string& csv, const std::string& object) {
    std::string out;
    std::size_t at = 0;
    for (std::size_t nl; (nl = csv.find('\n', at)) != std::string::npos; at = nl + 1) {
      const std::string line = csv.substr(at, nl - at);
      if (line.find("," + object + ",") != std::string::npos) out += line + "\n";
    }
    return out;
  };
  const std::string mine = slurp(d / "a" / "estimates.csv"), theirs = slurp(d / "t" / "estimates.csv");
  EXPECT_FALSE(rows_of(mine, "alpha,alpha").empty());  // robot alpha's own estimates
  EXPECT_EQ(rows_of(mine, "alpha,alpha"), rows_of(theirs, "alpha,alpha"));
  EXPECT_FALSE(rows_of(mine, "alpha,ball").empty());
  EXPECT_NE(rows_of(mine, "alpha,ball"), rows_of(theirs, "alpha,ball"));
  // A component by its key, in a built-in variant; the plugin's localizer too.
  const auto u = wmsim("run --plugin " + kPlugin +
                       " --variant U --set estimators.ball=last_sighting --duration 2 --out " + (d / "u").string());
  EXPECT_EQ(u.status, 0) << u.err;
  const auto odo = wmsim("run --plugin " + kPlugin + " --variant OdoT --duration 2 --out " + (d / "odo").string());
  EXPECT_EQ(odo.status, 0) << odo.err;
  EXPECT_NE(slurp(d / "odo" / "provenance.yaml").find("role: localizer\n    name: dead_reckoning"), std::string::npos);
  // Without the plugin the component is unknown, and the message lists the built-ins.
  const auto bad = wmsim("validate --set estimators.ball=last_sighting");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("estimators.ball: 'last_sighting' is not allowed; allowed: one of preset, raw, kf"),
            std::string::npos)
      << bad.err;
  const auto listed = wmsim("components --plugin " + kPlugin);
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_NE(listed.out.find("last_sighting"), std::string::npos) << listed.out;
  EXPECT_NE(listed.out.find("(plugin " + kPlugin + ")"), std::string::npos) << listed.out;
}

TEST(Plugins, AFailingComponentIsThePluginsFailure) {
  const auto d = fresh_dir("plugin_component_faults");
  struct Case {
    const char* variant;
    std::string expect;
  };
  for (const Case& c : {Case{"TThrows",
                             ": ball tracker throwing_ball, robot alpha, t = 1.020 s, take: threw lost the "
                             "ball (on purpose)"},
                        Case{"TNaN", ": ball tracker nan_ball, robot alpha, t = "}}) {
    const auto r = wmsim("run --plugin " + kPlugin + " --variant " + c.variant + " --duration 3 --out " +
                         (d / c.variant).string());
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("wmsim: plugin " + kPlugin + c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / c.variant));
  }
  const auto nan = wmsim("run --plugin " + kPlugin + " --variant TNaN --duration 3 --out " + (d / "nan").string());
  EXPECT_NE(nan.err.find("estimate: not a finite number"), std::string::npos) << nan.err;
}

TEST(Plugins, APluginNameIsNeverABuiltInsAndARequiredParameterIsCheckedBeforeTheRun) {
  const auto bad = wmsim(std::string("components --plugin ") + BAD_NAME_PLUGIN);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find(std::string("plugin ") + BAD_NAME_PLUGIN +
                         ": kf is the name of a built-in variant or component; give it another"),
            std::string::npos)
      << bad.err;
  const auto d = fresh_dir("plugin_required");
  const auto none = wmsim("run --plugin " + kPlugin + " --variant TNeedsGain --duration 1 --out " + (d / "a").string());
  EXPECT_EQ(none.status, 2) << none.err;
  EXPECT_NE(
      none.err.find("plugins.needs_gain.gain: (not given) is refused by plugin " + kPlugin + ": gain must be given"),
      std::string::npos)
      << none.err;
  EXPECT_FALSE(fs::exists(d / "a"));
  const auto given =
      wmsim("run --plugin " + kPlugin + " --variant TNeedsGain --set plugins.needs_gain.gain=2 --duration 1 --out " +
            (d / "b").string());
  EXPECT_EQ(given.status, 0) << given.err;
}

TEST(Plugins, LibrariesThatAreNotPluginsOfThisVersionAreRefused) {
  struct Case {
    std::string path, expect;
  };
  for (const Case& c :
       {Case{WRONG_VERSION_PLUGIN, "built for interface version " + std::to_string(kWorldModelInterfaceVersion + 1) +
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
  const auto r = wmsim("sweep --plugin " + kPlugin +
                       " --variants T,DeadReckoning,Crash,Throws --networks good --seeds 1 "
                       "--duration 2 --jobs 2 --out " +
                       (d / "s").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("2 run(s) of the sweep failed"), std::string::npos) << r.err;
  // SIGSEGV, or SIGABRT where a sanitizer catches the crash first (abort_on_error).
  EXPECT_NE(r.err.find("run Crash-good-1: exit status 1: plugin " + kPlugin + " crashed (SIG"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(") in on_sensor_frame of variant Crash, robot alpha, at t = 1.020 s"), std::string::npos)
      << r.err;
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
  const auto r = wmsim("sweep --plugin " + kPythonExample +
                       " --variants O,T,PyEKF --networks good --seeds 1 --duration 10 "
                       "--jobs 2 --out " +
                       (d / "s").string());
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
  const CsvTable e =
      CsvTable::read((d / "run" / "estimates.csv").string(), {"object", "cov_xx", "cov_theta", "cov_xtheta"});
  ASSERT_GT(e.rows(), 0u);
  EXPECT_FALSE(e.text(0, e.column("cov_xx")).empty());
  // The whole 3 x 3 of the pose is read: the EKF's position-heading cross terms are not all 0.
  bool cross = false;
  for (std::size_t r = 0; r < e.rows(); ++r) {
    const std::string x(e.text(r, e.column("cov_xtheta")));
    cross = cross || (!x.empty() && std::stod(x) != 0.0);
  }
  EXPECT_TRUE(cross) << "no position-heading cross term in the Python EKF's reports";
  // The replay needs no plugin: the variant is shown as recorded.
  const auto v =
      wmsim("render " + (d / "run").string() + " --frames " + (d / "frames").string() + " --size 320x180 --to 0.2");
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000000.png"));
}

TEST(PythonPlugins, APythonExceptionIsThePluginsWithItsTraceback) {
  const auto d = fresh_dir("python_fail");
  std::ofstream(d / "bad.py")
      << "class Bad:\n"
         "    def __init__(self, setup):\n        self.n = 0\n"
         "    def on_sensor_frame(self, f):\n        return {'pose': [0, 0, 0], 'twist': [0, 0, 0]}\n"
         "    def on_message(self, m):\n        pass\n"
         "    def report(self, t):\n        return self.helper(t)\n"
         "    def helper(self, t):\n        raise ValueError('no estimate yet')\n"
         "INTERFACE_VERSION = 1\n"
         "WORLD_MODELS = {'Bad': Bad}\n";
  const std::string plugin = (d / "bad.py").string();
  const auto r = wmsim("run --plugin " + plugin + " --variant Bad --duration 1 --out " + (d / "run").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("wmsim: plugin " + plugin +
                       ": variant Bad, robot alpha, t = 0.000 s, report: threw ValueError: "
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
  std::ofstream(d / "empty.py") << "INTERFACE_VERSION = 1\n";
  const auto e = wmsim("variants --plugin " + (d / "empty.py").string());
  EXPECT_EQ(e.status, 1);
  EXPECT_NE(e.err.find("not a wmsim plugin (no WORLD_MODELS"), std::string::npos) << e.err;
  // A module that does not say which interface it follows, or follows another.
  std::ofstream(d / "unversioned.py") << "WORLD_MODELS = {}\n";
  const auto u = wmsim("variants --plugin " + (d / "unversioned.py").string());
  EXPECT_EQ(u.status, 1);
  EXPECT_NE(u.err.find("declares no INTERFACE_VERSION; this wmsim has Python plugin interface 1"), std::string::npos)
      << u.err;
  std::ofstream(d / "old.py") << "INTERFACE_VERSION = 0\nWORLD_MODELS = {}\n";
  const auto o = wmsim("variants --plugin " + (d / "old.py").string());
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.err.find("written for Python plugin interface 0, this wmsim has 1"), std::string::npos) << o.err;
}

TEST(PythonPlugins, APluginImportsTheModulesBesideIt) {
  const auto d = fresh_dir("python_helper");
  std::ofstream(d / "mine_helpers.py") << "START = 'from the helper'\n";
  std::ofstream(d / "mine.py")
      << "import mine_helpers\n"
         "class Mine:\n"
         "    def __init__(self, setup):\n        self.p = list(setup['start_pose'])\n"
         "    def on_sensor_frame(self, f):\n        return {'pose': self.p, 'twist': [0, 0, 0]}\n"
         "    def on_message(self, m):\n        pass\n"
         "    def report(self, t):\n"
         "        return {'self': {'pose': self.p, 'velocity': [0, 0], 'omega': 0}, 'teammates': {}, 'ball': None}\n"
         "INTERFACE_VERSION = 1\n"
         "WORLD_MODELS = {'Mine': Mine}\n";
  const auto r = wmsim("run --plugin " + (d / "mine.py").string() +
                       " --variant Mine --duration 1 --record summary --out " + (d / "run").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "run" / "summary.csv"));
}

// A Python answer is checked against the interface: a wrong one is an error naming the key, what
// was given and what is allowed, never a crash or a run scored on a guess.
const std::string kPythonFaults = std::string(WMSIM_SOURCE_DIR) + "/tests/sim/plugins/python_faults.py";

class PythonFaults : public ::testing::TestWithParam<FatalCase> {};

// The budget is 4 s, not 1: on a loaded machine an interpreter's first calls can take over a
// second, which would end the run for the budget before the fault under test.
TEST_P(PythonFaults, EndTheRunWithExitOneSayingWhatIsWrong) {
  const FatalCase& c = GetParam();
  const auto d = fresh_dir(std::string("python_fault_") + c.variant);
  const auto r = wmsim("run --plugin " + kPythonFaults + " --variant " + c.variant +
                       " --duration 2 --plugin-budget 4 --out " + (d / "run").string());
  EXPECT_EQ(r.status, c.expect.empty() ? 0 : 1) << r.err;
  if (!c.expect.empty()) {
    EXPECT_NE(r.err.find("wmsim: plugin " + kPythonFaults), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(d / "run"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PythonFaults,
    ::testing::Values(
        FatalCase{"Base", "", ""},
        FatalCase{"ForgottenReturn",
                  ": variant ForgottenReturn, robot alpha, t = 0.000 s, report: its answer: got None; "
                  "expected a dict {\"self\": E, \"teammates\": {index: E}, \"ball\": B} (a forgotten return?)",
                  ""},
        FatalCase{"MisspeltSelf", "report: its answer: unknown key 'slef'; allowed: self, teammates, ball, opponents",
                  ""},
        FatalCase{"MisspeltVelocity",
                  "report: its answer: self: unknown key 'velocty'; allowed: pose, velocity, omega, cov, "
                  "velocity_cov",
                  ""},
        FatalCase{"TeammatesAsList",
                  "report: its answer: teammates: got a list of 3; expected a dict {robot index: E or None}", ""},
        FatalCase{"NoSelf",
                  "report: its answer: no 'self'; it needs self, teammates, ball (None for what is not known yet)", ""},
        FatalCase{"NoVelocity", "report: its answer: self: no 'velocity'; it needs pose, velocity, omega", ""},
        FatalCase{"PoseOfTwo", "report: its answer: self: pose: got a list of 2; expected [x, y, theta]", ""},
        FatalCase{"TeammateNine", "report: its answer: teammates: key 9 is not a robot of the team; allowed: 0 to 2",
                  ""},
        FatalCase{"BroadcastWithoutTwist",
                  "on_sensor_frame: its answer (the broadcast): no 'twist'; it needs pose, twist", ""},
        FatalCase{"InitRaises",
                  ": variant InitRaises, robot alpha, its factory: threw RuntimeError: cannot read the map "
                  "(traceback: ",
                  ""},
        FatalCase{"NeverReturns",
                  ": variant NeverReturns, robot alpha, t = 1.020 s, on_sensor_frame: did not return within "
                  "the budget of 4 s",
                  ""},
        FatalCase{"ExitsZero",
                  " ended the run's process (exit status 0) in report of variant ExitsZero, robot alpha, at t = "
                  "1.020 s, before the run finished",
                  ""}),
    [](const ::testing::TestParamInfo<FatalCase>& i) { return std::string(i.param.variant); });

}  // namespace
}  // namespace wmsim
