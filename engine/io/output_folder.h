#pragma once
// The output folder of one run. A scene (`shearlab sim SCENE.json`) and a test (a test spec)
// both keep checkpoint.h5 and summary.json there, so a folder holds the outputs of one kind
// of run only; and a run never replaces or removes one of its own input files.
#include <filesystem>
#include <string>
#include <vector>

namespace shearlab::engine::io {

enum class RunKind { scene, test };

// The group a test run's checkpoint holds beside the engine state (a scene's has none).
inline constexpr const char* kTestRunGroup = "/test_run";

// The kind of run whose checkpoint `path` is. Throws InputError naming the file when it is
// not a readable checkpoint (damaged, cut short, not HDF5): removing it starts afresh.
RunKind checkpoint_kind(const std::filesystem::path& path);

// Before a run of `kind` writes into `dir`: throws InputError naming the folder when it holds
// the outputs or the checkpoint of the other kind of run, or when one of `outputs` (the file
// names this run writes or removes there) is one of `inputs` (the files the run reads).
void check_output_folder(const std::filesystem::path& dir, RunKind kind, const std::vector<std::string>& outputs,
                         const std::vector<std::filesystem::path>& inputs);

}  // namespace shearlab::engine::io
