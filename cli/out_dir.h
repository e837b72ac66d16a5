#pragma once
// Output paths of the commands (`--out DIR` of sim, report, grains; an output file's
// folder): an existing folder, or a path where one can be created.
#include <filesystem>
#include <string>

namespace shearlab::cli {

// Checked before anything is read or written, so that a file given by mistake is named, and
// left as it was: throws InputError naming `option`.
void check_out_dir(const std::string& out, const std::string& option = "--out");

// An output file: not a folder, and in a folder that exists or can be created (as above).
void check_out_file(const std::string& file, const std::string& option);

// Creates DIR once the spec has been read (a spec refused leaves no empty folder behind):
// throws InputError naming --out, and why, where it cannot be created.
void create_out_dir(const std::filesystem::path& out);

}  // namespace shearlab::cli
