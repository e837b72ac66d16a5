#pragma once
// `shearlab run --backend slurm`: the claimable jobs (pending, or left running by a dead
// worker with an expired lease) become a Slurm job array
// (`sbatch --parsable --array=0-(n-1)%workers`; several, one after the other, beyond
// MaxArraySize tasks); every array task runs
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

// Submits the claimable jobs; returns the array job ids submitted (none if nothing is).
std::vector<std::string> run_on_slurm(db::Database& database, const SlurmRunOptions& options);

// Slurm's view of one array job: from squeue while queued, scontrol afterwards.
std::vector<SlurmTask> slurm_tasks(const std::string& array_job_id);

// Array ids recorded in the database (newest first), at most `limit`; none from a file of
// schema version 1 (before slurm_arrays).
std::vector<std::string> recorded_arrays(db::Database& database, int limit);

// Slurm's default MaxArraySize: task indices 0..1000.
constexpr int kDefaultMaxArraySize = 1001;

// Task counts of the arrays that `n` jobs need when an array may have at most
// `max_array_size` tasks (indices below MaxArraySize).
std::vector<int> array_chunks(int n, int max_array_size);

// MaxArraySize from `scontrol show config` text; the default if it is not there.
int parse_max_array_size(const std::string& scontrol_config);

// The cluster's MaxArraySize (scontrol show config), or the default.
int max_array_size();

// Runs a command line, returns its stdout; sets `status` to its exit status.
std::string capture_command(const std::string& command_line, int* status = nullptr);

// Single-quotes a word for /bin/sh.
std::string shell_quote(const std::string& word);

}  // namespace shearlab::runner
