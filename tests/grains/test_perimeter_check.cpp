// The subpixel perimeter against analytic perimeters, and against the 8-connected pixel
// boundary it replaces (the table of docs/grains.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "analysis/grains/grains_commands.h"
#include "analysis/grains/perimeter_check.h"

using namespace shearlab::grains;

TEST(PerimeterCheck, subpixel_perimeters_are_within_1_5_percent_and_beat_the_pixel_boundary) {
  double worst_subpixel = 0, worst_chain = 0;
  for (const auto& r : perimeter_check()) {
    const double sub = std::abs(r.subpixel_px / r.analytic_px - 1);
    const double chain = std::abs(r.chain_px / r.analytic_px - 1);
    EXPECT_LT(sub, 0.015) << r.shape;
    worst_subpixel = std::max(worst_subpixel, sub);
    worst_chain = std::max(worst_chain, chain);
  }
  EXPECT_LT(worst_subpixel * 3, worst_chain);
}

TEST(PerimeterCheck, the_table_in_docs_grains_md_is_the_one_the_command_prints) {
  // docs/grains.md quotes `shearlab grains perimeter-check`; a change to the outline
  // method must come with the table re-run
  std::ifstream in(std::string(SHEARLAB_SOURCE_DIR) + "/docs/grains.md");
  const std::string docs{std::istreambuf_iterator<char>(in), {}};
  const std::string table = perimeter_check_table();
  EXPECT_NE(docs.find(table), std::string::npos) << "re-run and paste:\n" << table;
}
