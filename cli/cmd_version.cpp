#include <iostream>

#include "cli/commands.h"
#include "core/version.h"

namespace shearlab::cli {

void register_version(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("version", "Print the version, git revision and build flags");
  cmd->callback([] { std::cout << version_string() << '\n'; });
}

}  // namespace shearlab::cli
