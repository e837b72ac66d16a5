#pragma once
// One scan in, one measured grain per segmented region out (paper section 2.1).
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/grains/analysis_options.h"
#include "analysis/grains/polygon.h"
#include "analysis/grains/saturation_field.h"
#include "analysis/grains/segmentation.h"
#include "analysis/grains/sphericity_correlation.h"

namespace shearlab::grains {

enum class GrainStatus { measured, touches_border, too_small };
const char* to_string(GrainStatus s);

struct GrainMeasurement {
  int id = 0;  // the region's label
  GrainStatus status = GrainStatus::measured;
  Point2 centroid;                    // px
  double area_px = 0;                 // inside the subpixel outline
  double perimeter_px = 0;            // of the subpixel outline
  double equivalent_diameter_px = 0;  // of the circle of equal area
  double feret_min_px = 0;
  double feret_max_px = 0;
  double aspect_ratio = 0;          // feret_min / feret_max
  double convexity = 0;             // convex hull perimeter / perimeter (ISO 9276-6)
  double solidity = 0;              // area / convex hull area
  double perimeter_sphericity = 0;  // S_P
  double sphericity = 0;            // S = correlation(S_P)
  Polygon outline;
};

struct GrainAnalysis {
  cv::Size image_size;
  double dpi = 0;
  double mm_per_px = 0;
  Threshold threshold;
  bool otsu = true;
  std::string correlation;
  std::vector<GrainMeasurement> grains;  // every region, excluded ones included
  int count(GrainStatus s) const;
};

// Measures the grains of a BGR scan. `source` names the image in error messages. Throws
// InputError when the scan shows no grains (all paper) or none survives the exclusions.
GrainAnalysis analyze_scan(const cv::Mat3b& bgr, const AnalysisOptions& options,
                           const std::string& source);

// The measures of one outline (the pure geometry part, reused by the perimeter check).
GrainMeasurement measure_outline(Polygon outline);

}  // namespace shearlab::grains
