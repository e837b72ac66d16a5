#pragma once
#include <string>
#include <string_view>

namespace shearlab {

// Semantic version of the project (CMake's PROJECT_VERSION).
std::string_view version();
// `git describe --always --dirty` at configure time; "unknown" outside a checkout.
std::string_view git_revision();
// Build type, compiler and options, so a result can say how its engine was built.
std::string_view build_flags();
// One line with all three, as `shearlab --version` prints it.
std::string version_string();

}  // namespace shearlab
