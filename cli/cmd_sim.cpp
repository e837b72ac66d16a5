#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/sim_test.h"
#include "core/errors.h"

namespace shearlab::cli {

void register_sim(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("sim", "Run one scene or one test from its JSON spec");
  struct Args {
    std::string file, out = ".";
    // One thread by default: the apparatus controls its walls every step, and on a
    // shared machine a thread team per step costs more than it gains for small specimens.
    int threads = 1;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("file", args->file, "scene or test spec (JSON)")->required();
  cmd->add_option("--out", args->out, "output folder");
  cmd->add_option("--threads", args->threads, "OpenMP threads (0 = the OpenMP default)");
  cmd->add_flag("--quiet", args->quiet, "no progress display");
  cmd->callback([args] {
    std::ifstream in(args->file);
    if (!in) throw InputError(args->file, "", "cannot open the file");
    nlohmann::json spec;
    try {
      spec = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(args->file, "", std::string("not valid JSON: ") + e.what());
    }
    // A test spec names its protocol (docs/test-spec.md); anything else is a scene.
    if (spec.is_object() && spec.contains("protocol")) {
      run_test_spec(spec, args->file, args->out, {args->threads, args->quiet});
      return;
    }
    not_landed("sim", "scenes arrive with issue #3 (DEM engine core)");
  });
}

}  // namespace shearlab::cli
