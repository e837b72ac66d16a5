#include "analysis/grains/gnuplot.h"

#include <cstdlib>

namespace shearlab::grains {

namespace fs = std::filesystem;

namespace {
std::string shell_quoted(const fs::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  const std::string all(path);
  for (std::size_t start = 0; start <= all.size();) {
    const std::size_t end = std::min(all.find(':', start), all.size());
    std::error_code ec;
    if (fs::is_regular_file(fs::path(all.substr(start, end - start)) / program, ec)) return true;
    start = end + 1;
  }
  return false;
}
}  // namespace

std::string gnuplot_quoted(const std::string& name) {
  // single quotes: gnuplot runs `command` inside double quotes; a line break would end the
  // command, so it becomes a space
  std::string s = "'";
  for (char c : name) {
    if (c == '\'') s += "''";
    else if (c == '\n' || c == '\r') s += ' ';
    else s += c;
  }
  return s + "'";
}

std::string run_gnuplot(const fs::path& script, const fs::path& log) {
  if (!on_path("gnuplot"))
    return "skipped: gnuplot is not on PATH (run gnuplot " + script.filename().string() + " later)";
  // in the script's folder: the script names its files without a folder, so no path (and
  // nothing a folder name holds) is ever part of gnuplot's input
  const fs::path dir = script.has_parent_path() ? script.parent_path() : fs::path(".");
  const std::string cmd = "cd -- " + shell_quoted(dir) + " && gnuplot " +
                          shell_quoted(script.filename()) + " > " + shell_quoted(fs::absolute(log)) +
                          " 2>&1";
  if (std::system(cmd.c_str()) != 0)
    return "failed: gnuplot returned an error (see " + log.filename().string() + ")";
  return "written";
}

}  // namespace shearlab::grains
