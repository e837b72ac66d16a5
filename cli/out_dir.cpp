#include "cli/out_dir.h"

#include "core/errors.h"

namespace shearlab::cli {

void check_out_dir(const std::string& out, const std::string& option) {
  std::error_code ec;
  std::filesystem::path p = out;
  while (!p.empty() && !std::filesystem::exists(p, ec)) p = p.parent_path();
  if (!p.empty() && !std::filesystem::is_directory(p, ec))
    throw InputError("command line", option,
                     "'" + out + "' must be a folder or a new path, but " +
                         (p == std::filesystem::path(out) ? "it is a file" : "'" + p.string() + "' is a file"));
}

void check_out_file(const std::string& file, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError("command line", option, "'" + file + "' is a folder, not a file");
  const auto folder = std::filesystem::path(file).parent_path();
  if (!folder.empty()) check_out_dir(folder.string(), option);
}

void create_out_dir(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError("command line", "--out", "cannot create the folder '" + out.string() + "': " + ec.message());
}

}  // namespace shearlab::cli
