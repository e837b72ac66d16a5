#pragma once
// `--out DIR` of `shearlab sim`: an existing folder, or a path where one can be created.
#include <filesystem>
#include <string>

namespace shearlab::cli {

// Checked before anything is read or written, so that a file given by mistake is named, and
// left as it was: throws InputError naming --out.
void check_out_dir(const std::string& out);

// Creates DIR once the spec has been read (a spec refused leaves no empty folder behind):
// throws InputError naming --out, and why, where it cannot be created.
void create_out_dir(const std::filesystem::path& out);

}  // namespace shearlab::cli
