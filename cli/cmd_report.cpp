#include "cli/commands.h"

namespace shearlab::cli {

void register_report(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("report", "Write the automated HTML report of a campaign");
  cmd->allow_extras();
  cmd->callback([] { not_landed("report", "it arrives with issue #7 (analysis and report)"); });
}

}  // namespace shearlab::cli
