#include "analysis/paper_values.h"

#include <array>
#include <limits>

namespace shearlab::analysis {

namespace {
constexpr double kMono = std::numeric_limits<double>::quiet_NaN();

// Table 3 of the paper. Its DEM-CSS-U-200-012 row is unreadable in the published table
// layout; the values given are those of every other 200 kPa DEM test (e0 0.74, psi0 -0.06).
constexpr std::array<PaperTestRow, 10> kDem{{
    {"DEM-SS-D-100", "drained monotonic", 0.75, -0.05, 100, kMono},
    {"DEM-SS-D-200", "drained monotonic", 0.74, -0.06, 200, kMono},
    {"DEM-SS-U-100", "undrained monotonic", 0.75, -0.05, 100, kMono},
    {"DEM-SS-U-200", "undrained monotonic", 0.74, -0.06, 200, kMono},
    {"DEM-CSS-U-100-01", "undrained cyclic", 0.75, -0.05, 100, 0.10},
    {"DEM-CSS-U-100-012", "undrained cyclic", 0.75, -0.05, 100, 0.12},
    {"DEM-CSS-U-100-014", "undrained cyclic", 0.75, -0.05, 100, 0.14},
    {"DEM-CSS-U-200-01", "undrained cyclic", 0.74, -0.06, 200, 0.10},
    {"DEM-CSS-U-200-012", "undrained cyclic", 0.74, -0.06, 200, 0.12},
    {"DEM-CSS-U-200-014", "undrained cyclic", 0.74, -0.06, 200, 0.14},
}};

// Table 1 of the paper.
constexpr std::array<PaperTestRow, 7> kLab{{
    {"Exp-SS-D-100", "drained monotonic", 0.65, -0.04, 100, kMono},
    {"Exp-SS-D-200", "drained monotonic", 0.63, -0.06, 200, kMono},
    {"Exp-SS-U-100", "undrained monotonic", 0.62, -0.07, 100, kMono},
    {"Exp-SS-U-200", "undrained monotonic", 0.63, -0.06, 200, kMono},
    {"Exp-CSS-U-200-01", "undrained cyclic", 0.64, -0.05, 200, 0.10},
    {"Exp-CSS-U-200-012", "undrained cyclic", 0.64, -0.05, 200, 0.12},
    {"Exp-CSS-U-200-014", "undrained cyclic", 0.64, -0.05, 200, 0.14},
}};
}  // namespace

std::span<const PaperTestRow> paper_dem_tests() { return kDem; }
std::span<const PaperTestRow> paper_lab_tests() { return kLab; }

const PaperTestRow* find_paper_test(std::string_view test_id) {
  for (const auto& r : kDem)
    if (r.test_id == test_id) return &r;
  for (const auto& r : kLab)
    if (r.test_id == test_id) return &r;
  return nullptr;
}

}  // namespace shearlab::analysis
