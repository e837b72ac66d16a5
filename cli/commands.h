#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace shearlab::cli {

// Options shared by every subcommand, filled by CLI11 before any callback runs.
struct Context {
  std::string db_path = "shearlab.db";
  int exit_code = 0;  // a callback may set a non-zero code without throwing
};

// One registration function per subcommand (or group), each in its own cmd_*.cpp.
void register_version(CLI::App& app, Context& ctx);
void register_campaign(CLI::App& app, Context& ctx);
void register_queue(CLI::App& app, Context& ctx);  // run, status, query, export
void register_sim(CLI::App& app, Context& ctx);
void register_bench(CLI::App& app, Context& ctx);
void register_report(CLI::App& app, Context& ctx);
void register_grains(CLI::App& app, Context& ctx);
void register_discrepancy(CLI::App& app, Context& ctx);

// Throws NotAvailable for a subcommand whose issue has not landed yet.
[[noreturn]] void not_landed(const std::string& command, const std::string& what);

}  // namespace shearlab::cli
