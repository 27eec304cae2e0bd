// The Slurm scripts of `wmsim sweep --slurm` (sim/slurm.hpp): what they run, as text. The real
// submission is tested against a real Slurm in slurm_test.sh.

#include "sim/slurm.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

using test_support::slurp;

TEST(SlurmScripts, ShellQuotingKeepsEveryWordWhole) {
  EXPECT_EQ(shell_quote("--seeds"), "--seeds");
  EXPECT_EQ(shell_quote("/a/b.yaml"), "/a/b.yaml");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("robots.team.0.start=[0, 0]"), "'robots.team.0.start=[0, 0]'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(shell_quote(""), "''");
}

TEST(SlurmScripts, TheArrayRunsOneShardPerTaskAndTheCollectJobCollects) {
  const fs::path dir = test_support::fresh_test_dir("slurm_scripts");
  SlurmPlan plan;
  plan.dir = dir.string();
  plan.command = {"/opt/wmsim", "sweep", "--grid", "a.b=[1, 2],3", "--out", dir.string()};
  plan.tasks = 7;
  plan.sbatch_options = {"--partition=short", "--time=1:00:00"};
  const SlurmSubmission s = write_slurm_scripts(plan);
  const std::string sweep = slurp(s.sweep_script), collect = slurp(s.collect_script);
  EXPECT_EQ(s.sweep_script, (dir / "slurm" / "sweep.sbatch").string());
  EXPECT_EQ(sweep.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(sweep.find("#SBATCH --array=1-7\n"), std::string::npos);
  EXPECT_NE(sweep.find("#SBATCH --requeue\n"), std::string::npos);
  EXPECT_NE(sweep.find("#SBATCH --output=" + (dir / "slurm" / "shard-%a.log").string()), std::string::npos);
  EXPECT_NE(sweep.find("#SBATCH --partition=short\n#SBATCH --time=1:00:00\n"), std::string::npos);
  EXPECT_NE(sweep.find("exec /opt/wmsim sweep --grid 'a.b=[1, 2],3' --out " + dir.string() +
                       " --shard \"${SLURM_ARRAY_TASK_ID}/7\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n"),
            std::string::npos)
      << sweep;
  EXPECT_EQ(collect.find("--array"), std::string::npos);
  EXPECT_NE(collect.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(collect.find("exec /opt/wmsim sweep --grid 'a.b=[1, 2],3' --out " + dir.string() + " --collect\n"),
            std::string::npos)
      << collect;
  // The command's own --jobs is kept, not replaced by the task's CPUs.
  plan.jobs_given = true;
  EXPECT_EQ(slurp(write_slurm_scripts(plan).sweep_script).find("SLURM_CPUS_PER_TASK"), std::string::npos);
}

}  // namespace
}  // namespace wmsim
