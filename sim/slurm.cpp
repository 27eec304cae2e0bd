#include "sim/slurm.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "base/files.hpp"
#include "base/process.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

std::string script(const SlurmPlan& plan, bool collect) {
  const fs::path slurm = fs::path(plan.dir) / "slurm";
  std::string s = "#!/bin/bash\n";
  if (collect) {
    s += "# Written by wmsim sweep --slurm: pools the grid once the array job has ended (or says which runs are "
         "missing).\n";
    s += "#SBATCH --job-name=wmsim-collect\n";
    s += "#SBATCH --output=" + (slurm / "collect.log").string() + "\n";
  } else {
    s += "# Written by wmsim sweep --slurm: one shard of the grid per array task; safe to requeue, since finished "
         "runs are skipped.\n";
    s += "#SBATCH --job-name=wmsim-sweep\n";
    s += "#SBATCH --array=1-" + std::to_string(plan.tasks) + "\n";
    s += "#SBATCH --output=" + (slurm / "shard-%a.log").string() + "\n";
    s += "#SBATCH --requeue\n";
  }
  for (const auto& o : plan.sbatch_options) s += "#SBATCH " + o + "\n";
  s += "set -eu\nexec";
  for (const auto& w : plan.command) s += " " + shell_quote(w);
  if (collect) {
    s += " --collect\n";
  } else {
    s += " --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(plan.tasks) + "\"";
    if (!plan.jobs_given) s += " --jobs \"${SLURM_CPUS_PER_TASK:-1}\"";
    s += "\n";
  }
  return s;
}

// Runs `sbatch ARGS`; returns the job id it printed (--parsable: "ID" or "ID;CLUSTER").
std::string run_sbatch(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"sbatch"};
  argv.insert(argv.end(), args.begin(), args.end());
  ProgramResult r;
  try {
    r = run_program(argv);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (is Slurm's client installed and on PATH?)");
  }
  std::string text = r.output;
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (!r.succeeded()) throw std::runtime_error("sbatch failed (" + r.describe() + "): " + text);
  const auto semi = text.find(';');
  return semi == std::string::npos ? text : text.substr(0, semi);
}

}  // namespace

std::string shell_quote(const std::string& word) {
  if (!word.empty() &&
      word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-./=:,+@%") ==
          std::string::npos) {
    return word;
  }
  std::string out = "'";
  for (char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

SlurmSubmission write_slurm_scripts(const SlurmPlan& plan) {
  if (plan.tasks < 1) throw std::invalid_argument("write_slurm_scripts: no tasks");
  const fs::path slurm = fs::path(plan.dir) / "slurm";
  fs::create_directories(slurm);
  SlurmSubmission s;
  s.sweep_script = (slurm / "sweep.sbatch").string();
  s.collect_script = (slurm / "collect.sbatch").string();
  write_file_atomically(s.sweep_script, script(plan, false));
  write_file_atomically(s.collect_script, script(plan, true));
  return s;
}

SlurmSubmission submit_slurm(const SlurmPlan& plan) {
  SlurmSubmission s = write_slurm_scripts(plan);
  s.array_job = run_sbatch({"--parsable", s.sweep_script});
  s.collect_job = run_sbatch({"--parsable", "--dependency=afterany:" + s.array_job, s.collect_script});
  std::ofstream jobs(fs::path(plan.dir) / "slurm" / "jobs", std::ios::app);
  jobs << s.array_job << " " << s.collect_job << "\n";
  return s;
}

}  // namespace wmsim
