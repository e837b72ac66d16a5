#include "cli/commands.h"

namespace shearlab::cli {

void register_sim(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("sim", "Run one scene or one test from its JSON spec");
  cmd->allow_extras();
  cmd->callback([] { not_landed("sim", "it arrives with issue #3 (DEM engine core)"); });
}

}  // namespace shearlab::cli
