#pragma once
// Running gnuplot on a script the analysis wrote: quoting and finding the program.
#include <filesystem>
#include <string>

namespace shearlab::grains {

// A path as a gnuplot string literal ('...' with ' doubled).
std::string gnuplot_quoted(const std::filesystem::path& p);

// Runs `gnuplot script` with its output in `log`. Returns "written", or why not (gnuplot
// missing from PATH, or its error) so that the caller can record it; never throws.
std::string run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& log);

}  // namespace shearlab::grains
