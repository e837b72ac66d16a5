#include "cli/commands.h"

namespace shearlab::cli {

void register_bench(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("bench", "Run the engine benchmark workload");
  cmd->allow_extras();
  cmd->callback([] { not_landed("bench", "it arrives with issue #3 (DEM engine core)"); });
}

}  // namespace shearlab::cli
