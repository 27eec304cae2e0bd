// End-to-end tests of provenance (README "What a folder guarantees"): every run folder records
// the code that made it, a sweep runs again a finished run made by other code (another build, a
// rebuilt plugin, an edited Python module) and says why, and pooling runs made by different code
// is refused unless --reuse-stale says otherwise.
#include <gtest/gtest.h>

#include <cstdio>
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
const std::string kPythonExample = std::string(WMSIM_SOURCE_DIR) + "/examples/python/landmark_ekf.py";

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string sha256sum(const fs::path& p) {
  const std::string cmd = "sha256sum '" + p.string() + "'";
  std::FILE* f = ::popen(cmd.c_str(), "r");
  char buf[65] = {};
  const std::size_t n = f ? std::fread(buf, 1, 64, f) : 0;
  if (f) ::pclose(f);
  return std::string(buf, n);
}

// The build id `wmsim --version` prints: 64 hex digits after "build id ".
std::string build_id() {
  const auto r = wmsim("--version");
  const auto at = r.out.find("build id ");
  if (at == std::string::npos || at + 9 + 64 > r.out.size()) return "";
  const std::string id = r.out.substr(at + 9, 64);
  return id.find_first_not_of("0123456789abcdef") == std::string::npos ? id : std::string();
}

// Replaces the build id a run's provenance.yaml records: the run looks made by another build.
void pretend_another_build(const fs::path& run) {
  std::string text = slurp(run / "provenance.yaml");
  const std::string id = build_id();
  ASSERT_FALSE(id.empty());
  const auto at = text.find(id);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, id.size(), std::string(64, '0'));
  write(run / "provenance.yaml", text);
}

TEST(Provenance, VersionNamesTheVersionBuildIdCommitAndBuildType) {
  const auto r = wmsim("--version");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind(std::string("wmsim ") + WMSIM_VERSION + "\n", 0), 0u) << r.out;
  EXPECT_FALSE(build_id().empty()) << r.out;
  EXPECT_NE(r.out.find("\ncommit "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nbuild type "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nlibraries Box2D 2.4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", Eigen 3.4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", ns-3 "), std::string::npos) << r.out;
  const auto help = wmsim("help");
  ASSERT_EQ(help.status, 0);
  EXPECT_EQ(help.out.rfind(std::string("wmsim ") + WMSIM_VERSION + " (build " + build_id().substr(0, 12), 0), 0u)
      << help.out;
}

TEST(Provenance, ARunFolderRecordsItsBuildPluginsAndScenario) {
  const auto d = fresh_dir("prov_run");
  ASSERT_EQ(wmsim("run --duration 1 --record summary --out " + (d / "t").string()).status, 0);
  const std::string p = slurp(d / "t" / "provenance.yaml");
  EXPECT_NE(p.find("version: " + std::string(WMSIM_VERSION)), std::string::npos) << p;
  EXPECT_NE(p.find("build_id: " + build_id()), std::string::npos) << p;
  EXPECT_NE(p.find("plugins: []"), std::string::npos) << p;
  EXPECT_NE(p.find("scenario_sha256: " + sha256sum(d / "t" / "scenario.yaml")), std::string::npos) << p;
  // scenario.yaml stays a scenario: it loads as one.
  EXPECT_EQ(wmsim("validate " + (d / "t" / "scenario.yaml").string()).status, 0);

  const auto r = wmsim("run --plugin " + kPlugin + " --variant DeadReckoning --duration 1 --record summary --out " +
                       (d / "p").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string q = slurp(d / "p" / "provenance.yaml");
  EXPECT_NE(q.find("role: world_model"), std::string::npos) << q;
  EXPECT_NE(q.find("name: DeadReckoning"), std::string::npos) << q;
  EXPECT_NE(q.find("path: " + fs::absolute(kPlugin).lexically_normal().string()), std::string::npos) << q;
  EXPECT_NE(q.find("sha256: " + sha256sum(kPlugin)), std::string::npos) << q;
  EXPECT_NE(q.find("interface_version: " + std::to_string(kWorldModelInterfaceVersion)), std::string::npos) << q;
  // Same inputs, same bytes: the file names no time or host.
  ASSERT_EQ(wmsim("run --plugin " + kPlugin + " --variant DeadReckoning --duration 1 --record summary --out " +
                  (d / "p2").string())
                .status,
            0);
  EXPECT_EQ(slurp(d / "p2" / "provenance.yaml"), q);
}

TEST(Provenance, ASweepRunsAgainTheRunsOfAChangedPythonPlugin) {
  const auto d = fresh_dir("prov_py");
  fs::copy_file(kPythonExample, d / "model.py");
  const std::string sweep = "sweep --plugin " + (d / "model.py").string() +
                            " --variants PyEKF --networks good --seeds 2 --duration 1 --jobs 1 --out " +
                            (d / "s").string();
  const auto first = wmsim(sweep);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.out.find("(0 done before, 2 run now)"), std::string::npos) << first.out;
  const auto again = wmsim(sweep);
  EXPECT_NE(again.out.find("(2 done before, 0 run now)"), std::string::npos) << again.out;
  // The module is edited: its runs are not its code's any more.
  std::ofstream(d / "model.py", std::ios::app) << "\n# edited\n";
  const auto edited = wmsim(sweep);
  ASSERT_EQ(edited.status, 0) << edited.err;
  EXPECT_NE(edited.out.find("(0 done before, 2 run now, 2 of them stale: 2 made with another plugin model.py (PyEKF)"),
            std::string::npos)
      << edited.out;
  EXPECT_NE(slurp(d / "s" / "runs" / "PyEKF-good-1" / "provenance.yaml").find(sha256sum(d / "model.py")),
            std::string::npos);
}

TEST(Provenance, ASweepRunsAgainTheRunsOfARebuiltCppPlugin) {
  const auto d = fresh_dir("prov_cpp");
  fs::copy_file(kPlugin, d / "plugin.so");
  const std::string sweep = "sweep --plugin " + (d / "plugin.so").string() +
                            " --variants O,DeadReckoning --networks good --seeds 1 --duration 1 --jobs 1 --out " +
                            (d / "s").string();
  ASSERT_EQ(wmsim(sweep).status, 0);
  // Another build of the library: other bytes (a trailing byte an ELF loader ignores).
  std::ofstream(d / "plugin.so", std::ios::app | std::ios::binary) << '\0';
  const auto status = wmsim("sweep " + (d / "s").string() + " --status");
  EXPECT_NE(status.out.find("stale: 1 of the finished runs are not what the sweep would make now"), std::string::npos)
      << status.out;
  EXPECT_NE(status.out.find("made with another plugin plugin.so (DeadReckoning)"), std::string::npos) << status.out;
  const auto r = wmsim(sweep);
  ASSERT_EQ(r.status, 0) << r.err;
  // Only the plugin's run: the built-in O is the same code.
  EXPECT_NE(
      r.out.find("(1 done before, 1 run now, 1 of them stale: 1 made with another plugin plugin.so (DeadReckoning)"),
      std::string::npos)
      << r.out;
}

TEST(Provenance, ARunOfAnotherBuildIsRunAgainOrKeptWithAWarning) {
  const auto d = fresh_dir("prov_build");
  const std::string sweep =
      "sweep --variants O,P --networks good --seeds 2 --duration 1 --jobs 1 --out " + (d / "s").string();
  ASSERT_EQ(wmsim(sweep).status, 0);
  const fs::path run = d / "s" / "runs" / "P-good-2";
  pretend_another_build(run);
  const auto st = wmsim("sweep " + (d / "s").string() + " --status");
  EXPECT_NE(st.out.find("stale: 1 of the finished runs are not what the sweep would make now"), std::string::npos)
      << st.out;
  EXPECT_NE(st.out.find("1 made by another build"), std::string::npos) << st.out;
  const auto r = wmsim(sweep);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(3 done before, 1 run now, 1 of them stale: 1 made by another build (wmsim " +
                       std::string(WMSIM_VERSION) + " build 000000000000, now"),
            std::string::npos)
      << r.out;
  EXPECT_NE(slurp(run / "provenance.yaml").find(build_id()), std::string::npos);

  // --reuse-stale keeps it, says so, and the summary names both codes.
  pretend_another_build(run);
  const auto kept = wmsim(sweep + " --reuse-stale");
  ASSERT_EQ(kept.status, 0) << kept.err;
  EXPECT_NE(kept.err.find("warning: --reuse-stale: 1 finished run(s) made by other code"), std::string::npos)
      << kept.err;
  EXPECT_NE(kept.out.find("(4 done before, 0 run now, 1 kept though made by other code (--reuse-stale))"),
            std::string::npos)
      << kept.out;
  const CsvTable t = CsvTable::read((d / "s" / "summary.csv").string(), {"variant", "made_by"});
  bool mixed = false;
  const std::size_t made_by = t.column("made_by");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text(i, 0) == "P") mixed |= t.text(i, made_by).rfind("mixed: ", 0) == 0;
    if (t.text(i, 0) == "O") {
      EXPECT_EQ(t.text(i, made_by), "wmsim " + std::string(WMSIM_VERSION) + " build " + build_id().substr(0, 12));
    }
  }
  EXPECT_TRUE(mixed);
}

TEST(Provenance, PoolingRunsOfDifferentBuildsIsRefusedNamingThem) {
  const auto d = fresh_dir("prov_pool");
  ASSERT_EQ(
      wmsim("sweep --variants O,P --networks good --seeds 2 --duration 1 --jobs 1 --out " + (d / "s").string()).status,
      0);
  const std::string label = "wmsim " + std::string(WMSIM_VERSION) + " build " + build_id().substr(0, 12);
  const auto rep = wmsim("report " + (d / "s").string());
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_NE(slurp(d / "s" / "report.md").find("Made by " + label + "."), std::string::npos);
  pretend_another_build(d / "s" / "runs" / "O-good-1");
  for (const std::string& cmd :
       {"compare " + (d / "s").string() + " O P", "report " + (d / "s").string(),
        "sweep --variants O,P --networks good --seeds 2 --duration 1 --collect --out " + (d / "s").string()}) {
    const auto r = wmsim(cmd);
    if (cmd.rfind("sweep", 0) == 0) {
      // --collect takes the stale run for a missing one.
      EXPECT_EQ(r.status, 1) << cmd;
      EXPECT_NE(r.err.find("O-good-1 (made by another build"), std::string::npos) << r.err;
      continue;
    }
    EXPECT_EQ(r.status, 1) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("runs made by different code cannot be pooled"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("O-good-1"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--reuse-stale"), std::string::npos) << r.err;
  }
  const auto anyway = wmsim("report " + (d / "s").string() + " --reuse-stale");
  ASSERT_EQ(anyway.status, 0) << anyway.err;
  EXPECT_NE(anyway.err.find("warning: --reuse-stale"), std::string::npos);
  EXPECT_NE(slurp(d / "s" / "report.md").find("Made by mixed: wmsim " + std::string(WMSIM_VERSION) + " build "),
            std::string::npos);
}

// --status counts the runs a sweep would run again because their scenario changed since the
// grid was planned (a changed --set or --duration, say, with the same grid), as a resubmission to
// Slurm leaves them until its shards run.
TEST(Provenance, StatusCountsRunsOfAChangedScenarioAsStale) {
  const auto d = fresh_dir("prov_status");
  const std::string grid = "--variants O,P --networks good --seeds 2 --jobs 1 --out " + (d / "s").string();
  ASSERT_EQ(wmsim("sweep " + grid + " --duration 1").status, 0);
  EXPECT_TRUE(fs::exists(d / "s" / ".sweep.plan"));
  EXPECT_EQ(wmsim("sweep " + (d / "s").string() + " --status").out.find("stale"), std::string::npos);
  // The same grid planned anew with another duration (what a --slurm resubmission does too).
  ASSERT_EQ(wmsim("sweep " + grid + " --duration 2 --collect").status, 1);  // its runs are not there yet
  const auto planned = wmsim("sweep " + grid + " --duration 2 --shard 1/2");
  ASSERT_EQ(planned.status, 0) << planned.err;
  // A shard plans nothing: the latest plan is still the first sweep's, so the shard's two runs
  // are the stale ones.
  const auto st = wmsim("sweep " + (d / "s").string() + " --status");
  EXPECT_NE(st.out.find("stale: 2 of the finished runs are not what the sweep would make now"), std::string::npos)
      << st.out;
  EXPECT_NE(st.out.find("2 made from another scenario than the latest sweep or submission planned"), std::string::npos)
      << st.out;
  // The unsharded sweep with the new duration plans it and reruns the rest.
  const auto again = wmsim("sweep " + grid + " --duration 2");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("(2 done before, 2 run now, 2 of them stale: 2 made from another scenario)"),
            std::string::npos)
      << again.out;
  EXPECT_EQ(wmsim("sweep " + (d / "s").string() + " --status").out.find("stale"), std::string::npos);
}

}  // namespace
}  // namespace wmsim
