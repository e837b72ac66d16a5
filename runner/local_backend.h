#pragma once
// `shearlab run --backend local`: N worker threads in this process, each running its
// jobs as child processes, and the progress display.
#include "runner/worker.h"

namespace shearlab::runner {

enum class ProgressMode { automatic, bars, plain, none };

struct LocalRunOptions {
  WorkerOptions worker;  // index and owner are set per worker
  int workers = 1;
  ProgressMode progress = ProgressMode::automatic;  // bars on a terminal, plain lines elsewhere
};

// Runs until the queue is empty or a stop signal arrives. Returns the summed stats.
WorkerStats run_local(const LocalRunOptions& options);

}  // namespace shearlab::runner
