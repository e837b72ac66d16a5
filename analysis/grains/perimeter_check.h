#pragma once
// The perimeter's error against analytic values, for the subpixel outline the analysis
// uses and for the 8-connected pixel boundary it replaces (docs/grains.md, "Perimeter").
#include <string>
#include <vector>

namespace shearlab::grains {

struct PerimeterCheckRow {
  std::string shape;  // e.g. "disc D=50 px"
  double analytic_px = 0;
  double subpixel_px = 0;  // iso-line of the saturation field (what analyze reports)
  double chain_px = 0;     // 8-connected boundary of the binary mask (cv::arcLength)
  double s_p_analytic = 0;
  double s_p_subpixel = 0;
};

// Discs, squares at several angles and ellipses, rendered as scans and analysed.
std::vector<PerimeterCheckRow> perimeter_check();
std::string to_markdown(const std::vector<PerimeterCheckRow>& rows);

}  // namespace shearlab::grains
