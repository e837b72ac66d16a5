#pragma once
// The knobs of the scan analysis, free of OpenCV types so that the command line can fill
// them without seeing the image library.
#include <optional>
#include <string>
#include <string_view>

namespace shearlab::grains {

inline constexpr std::string_view kDefaultSphericityCorrelation = "synthetic_convex_v1";

struct MarkerOptions {
  // A maximum of the distance transform marks its own grain only if it rises above the
  // saddle to a higher one by at least max(h_px, h_relative * its height): a convex grain's
  // distance transform has a single maximum up to pixel noise, two grains in contact
  // meet at a neck much narrower than either.
  double h_px = 1.5;
  double h_relative = 0.25;
};

struct AnalysisOptions {
  double dpi = 0;                              // scan resolution, (0, 100000]
  std::optional<double> saturation_threshold;  // (0, 1); Otsu's when empty
  double blur_sigma_px = 1.0;                  // smoothing of the saturation field, [0, 10] px
  double outline_blur_sigma_px = 0.5;          // smoothing of the contrast field outlines follow
  int opening_radius_px = 1;                   // [0, 20]
  double min_diameter_px = 10;                 // smaller grains are excluded and counted
  double min_contrast = 0.08;  // least saturation gap between grains and paper, (0, 1)
  MarkerOptions markers;
  std::string correlation{kDefaultSphericityCorrelation};
};

// Checks every option once, at the edge; throws InputError naming the option.
void validate(const AnalysisOptions& options);

}  // namespace shearlab::grains
