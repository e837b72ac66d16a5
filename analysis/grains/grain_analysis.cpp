#include "analysis/grains/grain_analysis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/grains/subpixel_contour.h"
#include "core/errors.h"

namespace shearlab::grains {

namespace {
void check_range(double v, double lo, double hi, bool lo_open, const std::string& field,
                 const std::string& range) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw InputError("command line", field, "must be in " + range + ", got " + std::to_string(v));
}

// The subpixel outline of region `r`. The field is the colour contrast to the paper in the
// region's padded box, the paper being the mean colour of the box's background pixels (so
// that slow changes of illumination across a scan do not move edges); other grains' pixels
// and the frame count as paper, so touching grains part along the watershed line and every
// iso-line closes. The level is half the grain's own contrast, its mean over the interior
// (2.5 px and more from the mask's edge, or its deepest half when thinner): the edge, where
// a pixel is half covered.
Polygon region_outline(const cv::Mat3b& bgr, const Segmentation& seg, const Region& r, int pad,
                       double blur_sigma_px) {
  const cv::Rect padded(r.box.x - pad, r.box.y - pad, r.box.width + 2 * pad,
                        r.box.height + 2 * pad);
  const cv::Rect inside = padded & cv::Rect(0, 0, bgr.cols, bgr.rows);
  const cv::Rect local(inside.x - padded.x, inside.y - padded.y, inside.width, inside.height);
  cv::Mat1f f(padded.size(), 0.0f);
  paper_contrast_field(bgr(inside), seg.mask(inside) == 0, blur_sigma_px).copyTo(f(local));

  float deepest = 0;
  for (int i = 0; i < inside.height; ++i) {
    const int* lab = seg.labels.ptr<int>(inside.y + i) + inside.x;
    const float* d = seg.distance.ptr<float>(inside.y + i) + inside.x;
    for (int j = 0; j < inside.width; ++j)
      if (lab[j] == r.label) deepest = std::max(deepest, d[j]);
  }
  const float depth = std::min(2.5f, deepest / 2);
  double sum = 0;
  long n = 0;
  for (int i = 0; i < inside.height; ++i) {
    const int* lab = seg.labels.ptr<int>(inside.y + i) + inside.x;
    const float* d = seg.distance.ptr<float>(inside.y + i) + inside.x;
    float* out = f.ptr<float>(local.y + i) + local.x;
    for (int j = 0; j < inside.width; ++j) {
      if (lab[j] == r.label && d[j] >= depth) sum += out[j], ++n;
      if (lab[j] != 0 && lab[j] != r.label) out[j] = 0;
    }
  }
  if (n == 0) return {};
  f.row(0).setTo(0);
  f.row(f.rows - 1).setTo(0);
  f.col(0).setTo(0);
  f.col(f.cols - 1).setTo(0);
  return largest_iso_contour(f, float(sum / n / 2), Point2{double(padded.x), double(padded.y)});
}
bool is_grayscale(const cv::Mat3b& bgr) {
  for (int i = 0; i < bgr.rows; ++i) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(i);
    for (int j = 0; j < bgr.cols; ++j)
      if (p[j][0] != p[j][1] || p[j][1] != p[j][2]) return false;
  }
  return true;
}

// Why saturation finds no grains: a grey scan has none to find, a scan saturated all over
// (coloured paper, a colour cast) cannot tell grains from paper, and plain paper has none.
std::string no_contrast_message(const cv::Mat3b& bgr, const cv::Mat1f& field, const Threshold& t,
                                double min_contrast) {
  const std::string classes = "saturation classes " + std::to_string(t.background_mean) + " and " +
                              std::to_string(t.grain_mean) + " differ by less than --min-contrast " +
                              std::to_string(min_contrast);
  if (is_grayscale(bgr))
    return "no grains: the image has no colour contrast, it is grayscale (saturation "
           "thresholding needs a colour scan of dyed grains)";
  const double mean = cv::mean(field)[0];
  if (mean >= min_contrast)
    return "no grains: the image has no colour contrast, it is saturated all over (mean "
           "saturation " +
           std::to_string(mean) + "; " + classes +
           "): grains need to stand out from white or grey paper";
  return "no grains: the image is all background (" + classes + ")";
}
}  // namespace

void validate(const AnalysisOptions& o) {
  // below 1 dpi a pixel is over an inch: no scan of sand grains, and sizes in mm run
  // out of range
  check_range(o.dpi, 1, 1e5, false, "--dpi", "[1, 100000] dots per inch");
  if (o.saturation_threshold)
    check_range(*o.saturation_threshold, 0, 1, true, "--threshold", "(0, 1)");
  if (o.saturation_threshold && *o.saturation_threshold >= 1)
    throw InputError("command line", "--threshold", "must be in (0, 1)");
  check_range(o.blur_sigma_px, 0, 10, false, "--blur", "[0, 10] px");
  check_range(o.outline_blur_sigma_px, 0, 10, false, "--outline-blur", "[0, 10] px");
  check_range(o.opening_radius_px, 0, 20, false, "--opening", "[0, 20] px");
  check_range(o.min_diameter_px, 2, 1e5, false, "--min-diameter", "[2, 100000] px");
  check_range(o.min_contrast, 0, 1, true, "--min-contrast", "(0, 1)");
  check_range(o.markers.h_px, 0, 1e4, false, "--marker-h", "[0, 10000] px");
  check_range(o.markers.h_relative, 0, 1, false, "--marker-h-relative", "[0, 1]");
  find_sphericity_correlation(o.correlation, "--correlation");
}

const char* to_string(GrainStatus s) {
  switch (s) {
    case GrainStatus::measured:
      return "measured";
    case GrainStatus::touches_border:
      return "touches_border";
    case GrainStatus::too_small:
      return "too_small";
  }
  return "?";
}

int GrainAnalysis::count(GrainStatus s) const {
  return static_cast<int>(
      std::count_if(grains.begin(), grains.end(), [s](const auto& g) { return g.status == s; }));
}

GrainMeasurement measure_outline(Polygon outline) {
  GrainMeasurement g;
  g.area_px = polygon_area(outline);
  g.perimeter_px = polygon_perimeter(outline);
  g.centroid = polygon_centroid(outline);
  g.equivalent_diameter_px = 2 * std::sqrt(g.area_px / std::numbers::pi);
  const Polygon hull = convex_hull(outline);
  const Feret f = feret_diameters(hull);
  g.feret_min_px = f.min;
  g.feret_max_px = f.max;
  g.aspect_ratio = f.max > 0 ? f.min / f.max : 0;
  g.convexity = g.perimeter_px > 0 ? polygon_perimeter(hull) / g.perimeter_px : 0;
  const double hull_area = polygon_area(hull);
  g.solidity = hull_area > 0 ? g.area_px / hull_area : 0;
  g.perimeter_sphericity = g.perimeter_px > 0 ? perimeter_sphericity(g.area_px, g.perimeter_px) : 0;
  g.outline = std::move(outline);
  return g;
}

GrainAnalysis analyze_scan(const cv::Mat3b& bgr, const AnalysisOptions& o,
                           const std::string& source) {
  validate(o);
  if (bgr.empty()) throw InputError(source, "", "the image is empty (no pixels)");
  GrainAnalysis a;
  a.image_size = bgr.size();
  a.dpi = o.dpi;
  a.mm_per_px = 25.4 / o.dpi;
  a.correlation = o.correlation;
  const auto& correlation = find_sphericity_correlation(o.correlation, "--correlation");

  const cv::Mat1f field = saturation_field(bgr, o.blur_sigma_px);
  a.threshold = otsu_threshold(field);
  if (o.saturation_threshold) {
    a.otsu = false;
    a.threshold.level = *o.saturation_threshold;
  } else if (a.threshold.grain_mean - a.threshold.background_mean < o.min_contrast) {
    throw InputError(source, "", no_contrast_message(bgr, field, a.threshold, o.min_contrast));
  }

  SegmentationOptions so;
  so.level = a.threshold.level;
  so.opening_radius_px = o.opening_radius_px;
  so.max_hole_area_px = std::max(16.0, std::pow(o.min_diameter_px, 2));
  so.markers = o.markers;
  const Segmentation seg = segment_grains(field, so);
  if (seg.regions.empty())
    throw InputError(source, "",
                     "no grains: no pixel is above the saturation threshold " +
                         std::to_string(a.threshold.level));

  // Outlines follow the colour contrast to the paper, which (unlike the saturation) is
  // linear in the covered fraction of an edge pixel, whatever the grain's dye.
  const int pad =
      2 + static_cast<int>(std::ceil(3 * std::max(o.blur_sigma_px, o.outline_blur_sigma_px)));
  const double min_area = std::numbers::pi / 4 * o.min_diameter_px * o.min_diameter_px;
  for (const Region& r : seg.regions) {
    GrainMeasurement g;
    if (r.area_px >= min_area / 2) {
      g = measure_outline(region_outline(bgr, seg, r, pad, o.outline_blur_sigma_px));
    }
    g.id = r.label;
    if (g.outline.empty())  // too small to outline: place it by its box for the CSV
      g.centroid = {r.box.x + (r.box.width - 1) / 2.0, r.box.y + (r.box.height - 1) / 2.0};
    if (r.touches_border)
      g.status = GrainStatus::touches_border;
    else if (g.equivalent_diameter_px < o.min_diameter_px)
      g.status = GrainStatus::too_small;
    if (g.status == GrainStatus::measured)
      g.sphericity = correlation.true_sphericity(g.perimeter_sphericity);
    a.grains.push_back(std::move(g));
  }
  if (a.count(GrainStatus::measured) == 0)
    throw InputError(
        source, "",
        "no measurable grains: " + std::to_string(a.count(GrainStatus::touches_border)) +
            " touch the border and " + std::to_string(a.count(GrainStatus::too_small)) +
            " are below --min-diameter " + std::to_string(o.min_diameter_px) + " px");
  return a;
}

}  // namespace shearlab::grains
