#include "engine/io/output_folder.h"

#include "core/errors.h"
#include "engine/io/hdf5_file.h"

namespace shearlab::engine::io {

namespace {

const char* name_of(RunKind kind) { return kind == RunKind::scene ? "a scene run" : "a test (a test spec)"; }

// The files only the given kind of run writes (checkpoint.h5 is told apart by its content).
std::vector<std::string> own_outputs(RunKind kind) {
  if (kind == RunKind::scene)
    return {"scene.h5", "scene.h5.partial", "scene.xmf", "series.csv", "final_particles.csv"};
  return {"test.h5", "test.xmf", "progress.json"};
}

}  // namespace

RunKind checkpoint_kind(const std::filesystem::path& path) {
  try {
    const Hdf5File f(path.string(), Hdf5File::Mode::read);
    return f.exists(kTestRunGroup) ? RunKind::test : RunKind::scene;
  } catch (const RuntimeError&) {
    throw InputError(path.string(), "",
                     "is not a readable checkpoint (damaged, cut short or not an HDF5 file): remove it to start "
                     "the run afresh");
  }
}

void check_output_folder(const std::filesystem::path& dir, RunKind kind, const std::vector<std::string>& outputs,
                         const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  const RunKind other = kind == RunKind::scene ? RunKind::test : RunKind::scene;
  std::string found;
  for (const std::string& name : own_outputs(other))
    if (std::filesystem::exists(dir / name, ec)) found += (found.empty() ? "" : ", ") + name;
  const auto checkpoint = dir / "checkpoint.h5";
  if (std::filesystem::exists(checkpoint, ec) && checkpoint_kind(checkpoint) == other)
    found += (found.empty() ? "" : ", ") + std::string("checkpoint.h5");
  if (!found.empty())
    throw InputError(dir.string(), "",
                     std::string("holds the outputs of ") + name_of(other) + " (" + found + "); " + name_of(kind) +
                         " keeps its summary.json and checkpoint.h5 under the same names and would replace "
                         "them: give it another output folder (--out)");
  for (const std::string& name : outputs) {
    const auto out = dir / name;
    if (!std::filesystem::exists(out, ec)) continue;
    for (const auto& in : inputs)
      if (std::filesystem::exists(in, ec) && std::filesystem::equivalent(out, in, ec))
        throw InputError(dir.string(), "",
                         "holds " + name + ", which is this run's input " + in.string() +
                             ": the run would replace or remove it; copy it elsewhere or give another output "
                             "folder (--out)");
  }
}

}  // namespace shearlab::engine::io
