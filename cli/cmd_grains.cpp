#include "cli/commands.h"

namespace shearlab::cli {

void register_grains(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("grains", "Grain image analysis: PSD and sphericity from a scan");
  cmd->allow_extras();
  cmd->callback([] { not_landed("grains", "it arrives with issue #6 (grain image analysis)"); });
}

}  // namespace shearlab::cli
