#pragma once
#include <atomic>
#include <filesystem>
#include <functional>
#include <iosfwd>

#include "engine/io/test_record.h"
#include "engine/protocols/specimen_generation.h"
#include "engine/protocols/test_definition.h"

namespace shearlab::engine {

// How a test runs (not what it is: that is the TestDefinition).
struct RunOptions {
  std::filesystem::path
      out_dir;  // test.h5, test.xmf, summary (by the caller), progress.json, checkpoint.h5
  std::ostream* progress_out = nullptr;
  bool terminal = false;  // draw a progress bar instead of plain lines
  int threads = 0;        // OpenMP threads, 0 = default
  GrowthSettings growth;
  // Set asynchronously (a signal handler) to stop the run: it writes checkpoint.h5 at the
  // end of the step of the stage in progress and throws Interrupted; the same call resumes.
  const std::atomic<bool>* stop = nullptr;
  // Tests only: called after each checkpoint is written (e.g. to stop a run there), with
  // the steps so far (all generation passes counted).
  std::function<void(std::uint64_t step)> after_checkpoint;
};

// Runs one test of the simple shear apparatus (or its periodic-cell twin) from specimen
// generation to the end of shear, writing test.h5, test.xmf and progress.json into
// out_dir, and checkpoint.h5 at intervals. If out_dir holds a checkpoint.h5 of the same
// spec it resumes from it, and ends exactly as an uninterrupted run would.
// Throws InputError for a spec the engine finds unreachable, RuntimeError on a blow-up.
TestSummary run_simple_shear_test(const TestDefinition& test, const RunOptions& options);

}  // namespace shearlab::engine
