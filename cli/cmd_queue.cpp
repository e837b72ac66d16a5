#include "cli/commands.h"

namespace shearlab::cli {

void register_queue(CLI::App& app, Context&) {
  for (const auto& [name, help] : {std::pair{"run", "Run queued jobs with local workers or on Slurm"},
                                   std::pair{"status", "Show the state of campaigns and jobs"},
                                   std::pair{"query", "Query results"},
                                   std::pair{"export", "Export results as CSV or JSON"}}) {
    auto* cmd = app.add_subcommand(name, help);
    cmd->allow_extras();
    const std::string n = name;
    cmd->callback([n] { not_landed(n, "it arrives with issue #5 (queue and database)"); });
  }
}

}  // namespace shearlab::cli
