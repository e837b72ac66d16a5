#pragma once
// `shearlab run --backend slurm`: the pending jobs become one Slurm job array
// (`sbatch --parsable --array=0-(n-1)%workers`); every array task runs
// `shearlab run --workers 1 --max-jobs 1`, i.e. claims and runs one job through the same
// queue code as local workers. Slurm's own view comes from squeue and scontrol (sacct
// needs accounting, which a small installation may not have).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "db/database.h"

namespace shearlab::runner {

struct SlurmRunOptions {
  std::filesystem::path db_path;
  std::filesystem::path jobs_dir;
  std::vector<std::string> job_command;  // passed on to the tasks (empty: shearlab sim)
  std::optional<std::string> campaign;
  int concurrency = 1;  // the %N of --array: tasks running at once
  double lease_s = 30;
  std::vector<std::string> sbatch_args;  // e.g. --partition=debug --time=60
  bool wait = false;                     // poll squeue until the array has left the queue
  double poll_s = 1.0;
  int max_rounds = 5;  // with wait: resubmit for jobs that came back for a retry
};

struct SlurmTask {
  std::string job_id;  // "123_4"
  std::string state;   // PENDING RUNNING COMPLETED FAILED ...
};

// True if sbatch, squeue and scontrol are on PATH.
bool slurm_available();

// Submits the pending jobs; returns the array job ids submitted (none if nothing pending).
std::vector<std::string> run_on_slurm(db::Database& database, const SlurmRunOptions& options);

// Slurm's view of one array job: from squeue while queued, scontrol afterwards.
std::vector<SlurmTask> slurm_tasks(const std::string& array_job_id);

// Array ids recorded in the database (newest first), at most `limit`.
std::vector<std::string> recorded_arrays(db::Database& database, int limit);

// Runs a command line, returns its stdout; sets `status` to its exit status.
std::string capture_command(const std::string& command_line, int* status = nullptr);

// Single-quotes a word for /bin/sh.
std::string shell_quote(const std::string& word);

}  // namespace shearlab::runner
