#pragma once
// A queue worker: claim a job, run it as a child process while heartbeating its lease,
// then record its result (or its failure) through guarded transitions.
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "runner/progress.h"

namespace shearlab::runner {

struct WorkerOptions {
  std::filesystem::path db_path;
  std::filesystem::path jobs_dir;        // each job runs in jobs_dir/<job_hash>/
  std::vector<std::string> job_command;  // default: {current_executable(), "sim"}
  double lease_s = 30;                   // renewed every lease_s / 3
  std::optional<std::string> campaign;   // only this campaign's jobs
  int max_jobs = -1;                     // stop after this many claims (-1: until empty)
  // When nothing is claimable but other workers still run jobs, wait for them (their
  // jobs may come back for a retry) instead of leaving.
  bool wait_for_running = true;
  double idle_poll_s = 0.5;
  double stop_grace_s = 20;  // SIGTERM -> SIGKILL for a child on stop
  std::string owner;         // unique; default host:pid:index
  int index = 0;             // slot on the progress board
};

struct WorkerStats {
  int done = 0;
  int failed = 0;    // ended `failed`
  int retried = 0;   // failed, back to pending
  int lost = 0;      // lease lost while running
  int released = 0;  // stopped by a signal, back to pending
};

// Runs until the queue is empty (see wait_for_running), max_jobs is reached, or `stop`
// becomes true (then the running child gets SIGTERM and its job goes back to pending).
WorkerStats run_worker(const WorkerOptions& options, const std::atomic<bool>& stop,
                       ProgressBoard* board);

// Default owner name: "<host>:<pid>:<index>".
std::string default_owner(int index);

// The files a done job must have, and the ones recorded if present.
const std::vector<std::string>& required_artifacts();
const std::vector<std::string>& optional_artifacts();

}  // namespace shearlab::runner
