#pragma once
// Running gnuplot on a script the analysis wrote: quoting and finding the program.
#include <filesystem>
#include <string>

namespace shearlab::grains {

// A file name as a gnuplot string literal ('...' with ' doubled, line breaks as spaces).
// Scripts name their files without a folder: run_gnuplot runs them in their own folder.
std::string gnuplot_quoted(const std::string& name);

// Runs `gnuplot script` in the script's folder with its output in `log`. Returns "written", or why not (gnuplot
// missing from PATH, or its error) so that the caller can record it; never throws.
std::string run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& log);

}  // namespace shearlab::grains
