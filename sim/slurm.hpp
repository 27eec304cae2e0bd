#pragma once
// `wmsim sweep ... --slurm`: the sweep as a Slurm array job, one shard per task, and a collect
// job that runs when the array has ended (README "Sweeps on a Slurm cluster").
//
// DIR/slurm/sweep.sbatch runs `wmsim sweep ARGS --shard $SLURM_ARRAY_TASK_ID/N` in every task
// (--requeue: a requeued task skips its finished runs); DIR/slurm/collect.sbatch runs `wmsim
// sweep ARGS --collect`, submitted with --dependency=afterany on the array, so it pools the grid
// or, if a task failed or was cancelled, says which runs are missing. Each task's output goes to
// DIR/slurm/shard-TASK.log, the collect job's to DIR/slurm/collect.log; the job ids are appended
// to DIR/slurm/jobs (one line "ARRAY_ID COLLECT_ID" per submission). Submitting again (the same
// command) runs only what is missing and collects again.

#include <string>
#include <vector>

namespace wmsim {

struct SlurmPlan {
  std::string dir;                          ///< the sweep folder (absolute)
  std::vector<std::string> command;         ///< wmsim sweep and its arguments, absolute paths, no --slurm options
  std::size_t tasks = 1;                    ///< array tasks = shards
  std::vector<std::string> sbatch_options;  ///< --slurm-option ARGs, as #SBATCH lines of both scripts
  bool jobs_given = false;                  ///< the command sets --jobs; else each task uses its CPUs
};

struct SlurmSubmission {
  std::string sweep_script, collect_script;
  std::string array_job, collect_job;  ///< the ids sbatch printed
};

// A word for a POSIX shell, single-quoted where needed.
std::string shell_quote(const std::string& word);

// Writes both scripts into DIR/slurm/ (atomically) and returns their paths.
SlurmSubmission write_slurm_scripts(const SlurmPlan& plan);
// Writes the scripts and submits both with `sbatch --parsable` (found on PATH); a missing sbatch
// or a refused submission is a std::runtime_error with sbatch's message.
SlurmSubmission submit_slurm(const SlurmPlan& plan);

}  // namespace wmsim
