// shearlab: the command line. Only this file chooses exit codes:
// 0 success, 1 runtime failure, 2 bad usage or bad input (DEVELOPERS.md).
#include <csignal>
#include <iostream>

#include "cli/commands.h"
#include "core/errors.h"
#include "core/version.h"
#include "runner/stop_signal.h"

namespace shearlab::cli {

void not_landed(const std::string& command, const std::string& what) {
  throw NotAvailable("shearlab " + command + " is not available yet: " + what);
}

}  // namespace shearlab::cli

int main(int argc, char** argv) {
  using namespace shearlab;
  CLI::App app{"shearlab: discrete element simulation of simple shear tests on sand"};
  app.set_version_flag("--version", version_string());
  app.require_subcommand(1);
  app.fallthrough();
  cli::Context ctx;
  app.add_option("--db", ctx.db_path, "SQLite results database")->capture_default_str();

  cli::register_version(app, ctx);
  cli::register_campaign(app, ctx);
  cli::register_queue(app, ctx);
  cli::register_sim(app, ctx);
  cli::register_bench(app, ctx);
  cli::register_report(app, ctx);
  cli::register_grains(app, ctx);
  cli::register_discrepancy(app, ctx);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, version or the usage error
    return rc == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "shearlab: error: " << e.what() << '\n';
    return 2;
  } catch (const Interrupted& e) {
    std::cerr << "shearlab: " << e.what() << '\n';
    const int sig = runner::stop_signal_number();
    return 128 + (sig ? sig : SIGTERM);
  } catch (const NotAvailable& e) {
    std::cerr << "shearlab: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "shearlab: failed: " << e.what() << '\n';
    return 1;
  }
  return ctx.exit_code;
}
