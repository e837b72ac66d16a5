#include "cli/commands.h"

namespace shearlab::cli {

void register_discrepancy(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("discrepancy", "Compare simulation with measurement and name the missing effect");
  cmd->allow_extras();
  cmd->callback([] { not_landed("discrepancy", "no issue has built it yet"); });
}

}  // namespace shearlab::cli
