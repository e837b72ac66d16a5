#pragma once
// SIGINT/SIGTERM -> a flag the workers poll: they stop their children with SIGTERM and
// put the jobs back to pending, so the next `shearlab run` resumes them.
#include <atomic>

namespace shearlab::runner {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& install_stop_signal_handlers();
// The signal that set the flag, or 0.
int stop_signal_number();

}  // namespace shearlab::runner
