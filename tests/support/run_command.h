#pragma once
#include <string>

namespace shearlab::test {

struct CommandResult {
  int exit_code = -1;  // the process' exit status; 128+N when killed by signal N
  std::string output;  // stdout and stderr together
};

// Runs a shell command line and waits for it.
CommandResult run_command(const std::string& command_line);

// Runs the built `shearlab` binary with the given arguments (shell-quoted by the caller).
CommandResult run_shearlab(const std::string& args);

}  // namespace shearlab::test
