#include "analysis/grains/perimeter_check.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "analysis/grains/grain_analysis.h"
#include "analysis/grains/synthetic_scan.h"

namespace shearlab::grains {

namespace {
constexpr double kPi = std::numbers::pi;

PerimeterCheckRow check(const std::string& name, const Polygon& outline, double analytic_p,
                        double analytic_a) {
  const cv::Size size(420, 420);
  const cv::Mat3b scan = render_scan(size, {{outline, cv::Scalar(40, 60, 190)}}, ScanStyle{});
  AnalysisOptions o;
  o.dpi = 600;
  const GrainAnalysis a = analyze_scan(scan, o, name);
  PerimeterCheckRow r;
  r.shape = name;
  r.analytic_px = analytic_p;
  r.s_p_analytic = perimeter_sphericity(analytic_a, analytic_p);
  for (const auto& g : a.grains) {
    if (g.status != GrainStatus::measured) continue;
    r.subpixel_px = g.perimeter_px;
    r.s_p_subpixel = g.perimeter_sphericity;
  }
  // The pixel-boundary estimate on the same threshold.
  cv::Mat1b mask = saturation_field(scan, o.blur_sigma_px) > float(a.threshold.level);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& c : contours) r.chain_px = std::max(r.chain_px, cv::arcLength(c, true));
  return r;
}
}  // namespace

std::vector<PerimeterCheckRow> perimeter_check() {
  std::vector<PerimeterCheckRow> rows;
  const Point2 c{210.3, 209.6};
  for (double d : {20.0, 50.0, 100.0, 200.0})
    rows.push_back(check("disc D=" + std::to_string(int(d)) + " px",
                         ellipse_outline(c, d / 2, d / 2, 0), kPi * d, kPi * d * d / 4));
  for (double deg : {0.0, 22.5, 45.0}) {
    char name[64];
    std::snprintf(name, sizeof name, "square 80 px at %.1f deg", deg);
    rows.push_back(check(name, rectangle_outline(c, 80, 80, deg * kPi / 180), 320, 6400));
  }
  for (auto [a, b] : {std::pair{60.0, 30.0}, {80.0, 20.0}}) {
    char name[64];
    std::snprintf(name, sizeof name, "ellipse %gx%g px at 0.4 rad", 2 * a, 2 * b);
    rows.push_back(
        check(name, ellipse_outline(c, a, b, 0.4), ellipse_perimeter(a, b), kPi * a * b));
  }
  return rows;
}

std::string to_markdown(const std::vector<PerimeterCheckRow>& rows) {
  std::string out =
      "| shape | analytic P (px) | subpixel error | 8-connected error | S_P analytic | S_P "
      "measured |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.2f | %+.2f %% | %+.2f %% | %.4f | %.4f |\n",
                  r.shape.c_str(), r.analytic_px, 100 * (r.subpixel_px / r.analytic_px - 1),
                  100 * (r.chain_px / r.analytic_px - 1), r.s_p_analytic, r.s_p_subpixel);
    out += line;
  }
  return out;
}

}  // namespace shearlab::grains
