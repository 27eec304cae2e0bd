#include "eval/sweep.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "core/errors.hpp"
#include "fake_run.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::fresh_dir;
using testing::slurp;

const std::vector<std::string> kVariants = {"S", "R", "P"};  // given out of order on purpose
const std::vector<std::string> kNetworks = {"bad", "good"};
const std::vector<std::uint64_t> kSeeds = {2, 1, 3};

TEST(Sweep, JobsAreInCanonicalOrderWithTheirFolders) {
  const auto jobs = make_sweep_jobs("/tmp/x", kVariants, kNetworks, kSeeds);
  ASSERT_EQ(jobs.size(), 18u);
  EXPECT_EQ(jobs[0].name(), "P-good-1");
  EXPECT_EQ(jobs[1].name(), "P-good-2");
  EXPECT_EQ(jobs[3].name(), "P-bad-1");
  EXPECT_EQ(jobs[6].name(), "R-good-1");
  EXPECT_EQ(jobs[17].name(), "S-bad-3");
  EXPECT_EQ(jobs[0].run_dir, "/tmp/x/runs/P-good-1");
  EXPECT_LT(variant_rank("RB"), variant_rank("S"));
  EXPECT_LT(variant_rank("T"), variant_rank("custom"));
  EXPECT_LT(network_rank("medium"), network_rank("bad"));
  EXPECT_THROW(make_sweep_jobs("/tmp/x", {"R-1"}, kNetworks, kSeeds), InputError);
  EXPECT_THROW(make_sweep_jobs("/tmp/x", {"R", "R"}, kNetworks, kSeeds), InputError);
  EXPECT_THROW(make_sweep_jobs("/tmp/x", {}, kNetworks, kSeeds), InputError);
}

TEST(Sweep, ScanListsFinishedAndUnfinishedRuns) {
  const auto dir = fresh_dir("sweep_scan");
  const auto jobs = make_sweep_jobs(dir.string(), {"T", "R"}, {"medium", "good"}, {1, 2});
  for (const auto& j : jobs) {
    if (j.seed == 1) fake_run(j, 20);
  }
  fs::create_directories(fs::path(jobs[1].run_dir));          // R-good-2 unfinished
  fs::create_directories(dir / "runs" / "not-a-run-folder-x");  // ignored
  const SweepIndex index = scan_sweep(dir.string());
  ASSERT_EQ(index.runs.size(), 4u);
  EXPECT_EQ(index.runs[0].name(), "R-good-1");
  EXPECT_EQ(index.runs[3].name(), "T-medium-1");
  EXPECT_EQ(index.unfinished, std::vector<std::string>{"R-good-2"});
  EXPECT_EQ(index.variants(), (std::vector<std::string>{"R", "T"}));
  EXPECT_EQ(index.networks(), (std::vector<std::string>{"good", "medium"}));
  EXPECT_TRUE(index.has("T", "good"));
  EXPECT_FALSE(index.has("P", "good"));
  EXPECT_EQ(pooled_samples(index, "R", "good").series[0].size(), 60u);
}

TEST(Sweep, BadSweepFilesAreInputErrorsNamingTheFile) {
  const auto dir = fresh_dir("sweep_bad");
  EXPECT_THROW(scan_sweep((dir / "nope").string()), InputError);
  try {
    scan_sweep(dir.string());  // exists but has no runs/
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs"), std::string::npos) << e.what();
  }
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2});
  for (const auto& j : jobs) fake_run(j, 20);
  const auto expect_names = [&](const std::string& file) {
    try {
      write_sweep_summary((dir / "summary.csv").string(), jobs);
      ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  };
  // A truncated errors.bin.
  const std::string bin = jobs[1].run_dir + "/errors.bin";
  const std::string bytes = slurp(bin);
  std::ofstream(bin, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_names(bin);
  fake_run(jobs[1], 20);
  // A summary.csv cut mid-row.
  const std::string csv = jobs[0].run_dir + "/summary.csv";
  const std::string text = slurp(csv);
  std::ofstream(csv, std::ios::binary) << text.substr(0, text.size() - 7);
  expect_names(csv);
  fake_run(jobs[0], 20);
  // A run folder holding another variant's run.
  fake_run(SweepJob{"S", "good", 2, jobs[1].run_dir, {}}, 20);
  expect_names(jobs[1].run_dir + "/summary.csv");
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
}

}  // namespace
}  // namespace wmsim
