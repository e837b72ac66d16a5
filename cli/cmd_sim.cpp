// `shearlab sim FILE.json --out DIR`: a generic scene (docs/scene-format.md) runs on the
// engine directly. A test spec (docs/test-spec.md, it has a "protocol" field) belongs
// to the simple shear apparatus: it is dispatched to run_test_spec() (cli/sim_test.h).
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/out_dir.h"
#include "cli/scene_json.h"
#include "cli/sim_test.h"
#include "core/errors.h"
#include "core/version.h"
#include "engine/io/output_file.h"
#include "engine/scene.h"

namespace shearlab::cli {

namespace {

struct SimOptions {
  std::string spec;
  std::string out = ".";
  // Test specs: one thread by default (the apparatus drives its walls every step, and on
  // small specimens a thread team per step costs more than it gains); no progress display.
  int threads = 1;
  bool quiet = false;
  std::uint64_t stop_after_steps = 0;
};

nlohmann::json read_json(const std::string& path) {
  // A folder opens as a stream on Linux and fails only when read, with no file name.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "not a file (a folder)");
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file");
  // A key given twice in one object would silently keep its last value: refused, named by its
  // JSON path (walls[1].friction). The parser reports events only, so the path is kept here.
  struct Level {
    bool object = true;
    std::set<std::string> keys;
    std::string key;        // in an object: the member being read
    std::size_t index = 0;  // in an array: the element being read
  };
  std::vector<Level> levels;
  std::string duplicate;
  auto path_to = [&] {
    std::string p;
    for (const Level& l : levels)
      p += l.object ? (p.empty() ? "" : ".") + l.key : "[" + std::to_string(l.index) + "]";
    return p;
  };
  auto element_read = [&] {
    if (!levels.empty() && !levels.back().object) ++levels.back().index;
  };
  const nlohmann::json::parser_callback_t no_duplicate_keys = [&](int, nlohmann::json::parse_event_t event,
                                                                  nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start || event == E::array_start) levels.push_back({event == E::object_start, {}, {}, 0});
    if (event == E::object_end || event == E::array_end) {
      if (!levels.empty()) levels.pop_back();
      element_read();
    }
    if (event == E::value) element_read();
    if (event == E::key && !levels.empty()) {
      levels.back().key = parsed.get<std::string>();
      if (!levels.back().keys.insert(levels.back().key).second && duplicate.empty()) duplicate = path_to();
    }
    return true;
  };
  try {
    nlohmann::json j = nlohmann::json::parse(in, no_duplicate_keys, true, /*ignore_comments=*/true);
    if (!duplicate.empty()) throw InputError(path, duplicate, "given twice in one object");
    return j;
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range.406 for a number such as 1e999 that no double holds.
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

// Steps are counted in uint64; CLI11 would wrap -1 (strtoull) or saturate an overflow, so
// the text itself is checked: decimal digits that fit.
std::string whole_number_of_steps(std::string& text) {
  std::uint64_t n = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, n);
  if (text.empty() || r.ec != std::errc() || r.ptr != end)
    return "must be a whole number of steps in [0, " + std::to_string(UINT64_MAX) + "], got '" + text + "'";
  return "";
}

void run_scene_file(const nlohmann::json& j, const SimOptions& o) {
  const std::string base = std::filesystem::path(o.spec).parent_path().string();
  const engine::Scene scene = scene_from_json(j, o.spec, base.empty() ? "." : base);
  create_out_dir(o.out);
  const engine::SceneSummary r = engine::run_scene(scene, o.out, o.stop_after_steps);
  if (r.interrupted) {
    std::cout << "shearlab sim: " << scene.name << ": stopped at step " << r.steps << "; "
              << (std::filesystem::path(o.out) / "checkpoint.h5").string() << " written (run again to continue)\n";
    return;
  }
  nlohmann::json summary = {
      {"name", scene.name},
      {"engine_version", version_string()},
      {"n_particles", scene.particles.size()},
      {"n_walls", scene.walls.size()},
      {"steps", r.steps},
      {"time_s", r.time_s},
      {"timestep_s", r.timestep_s},
      {"wall_time_s", r.wall_time_s},
      {"threads", r.threads},
      {"records", r.records},
      {"resumed", r.resumed},
      {"density_scaling", scene.settings.density_scaling},
      {"local_damping", scene.settings.local_damping},
      {"contacts", r.contacts},
      {"energy_J",
       {{"kinetic", r.energy.kinetic},
        {"elastic", r.energy.elastic},
        {"friction_dissipated", r.energy.ledger.friction_dissipated},
        {"rolling_dissipated", r.energy.ledger.rolling_dissipated},
        {"dashpot_dissipated", r.energy.ledger.dashpot_dissipated},
        {"damping_dissipated", r.energy.ledger.damping_dissipated},
        {"boundary_work", r.energy.ledger.boundary_work},
        {"body_work", r.energy.ledger.body_work}}}};
  engine::io::OutputFile file(std::filesystem::path(o.out) / "summary.json");
  file.write(summary.dump(2) + "\n");
  file.commit();
  std::cout << "shearlab sim: " << scene.name << ": " << r.steps << " steps of " << r.timestep_s << " s, "
            << scene.particles.size() << " particles, " << r.wall_time_s << " s wall time -> "
            << (std::filesystem::path(o.out) / "scene.h5").string() << '\n';
}

}  // namespace

void register_sim(CLI::App& app, Context&) {
  auto opts = std::make_shared<SimOptions>();
  auto* cmd = app.add_subcommand("sim", "Run one scene or one test from its JSON spec");
  cmd->add_option("spec", opts->spec, "scene file (docs/scene-format.md) or test spec (docs/test-spec.md)")
      ->required();
  cmd->add_option("--out", opts->out, "output folder (created if missing)")->capture_default_str();
  cmd->add_option("--threads", opts->threads, "test specs: OpenMP threads (0 = the OpenMP default)")
      ->capture_default_str();
  cmd->add_flag("--quiet", opts->quiet, "test specs: no progress display");
  cmd->add_option("--stop-after-steps", opts->stop_after_steps,
                  "stop at the first record at or after this step, leaving DIR/checkpoint.h5; "
                  "running again continues from it (0 = run to the end)")
      ->check(CLI::Validator(whole_number_of_steps, "UINT"));
  cmd->callback([opts] {
    check_out_dir(opts->out);
    // Read for test specs only, but checked for both: a bad option is refused wherever it is given.
    if (opts->threads < 0 || opts->threads > 1024)
      throw InputError("command line", "--threads",
                       "must be an integer in [0, 1024] (0 = the OpenMP default), got " + std::to_string(opts->threads));
    const nlohmann::json j = read_json(opts->spec);
    if (j.is_object() && j.contains("protocol")) {
      // A test checkpoints itself every numerics.checkpoint_interval_s of wall time and
      // continues from there when run again (docs/test-spec.md).
      if (opts->stop_after_steps > 0)
        throw InputError("command line", "--stop-after-steps", "applies to scenes only, not to test specs");
      run_test_spec(j, opts->spec, opts->out, {opts->threads, opts->quiet});
      return;
    }
    run_scene_file(j, *opts);
  });
}

}  // namespace shearlab::cli
