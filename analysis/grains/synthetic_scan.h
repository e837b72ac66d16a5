#pragma once
// Synthetic scanner-like images: coloured grains of known outline on plain paper, some in
// contact, rendered with area anti-aliasing (as a scanner's sensor integrates light) and
// sensor noise, with the ground truth of every grain. Tests and the demo use them.
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "analysis/grains/polygon.h"
#include "analysis/grains/rng.h"
#include "analysis/grains/synth_options.h"

namespace shearlab::grains {

// --- outlines (counter-clockwise, pixel coordinates, pixel centres at integers) ---
Polygon ellipse_outline(Point2 centre, double a, double b, double angle_rad, int n = 720);
Polygon rectangle_outline(Point2 centre, double width, double height, double angle_rad);
// An angular grain: the convex hull of n_vertices jittered points on an ellipse of axis
// ratio `elongation`, scaled to the area of a circle of radius `equivalent_radius`.
Polygon angular_outline(Rng& rng, Point2 centre, double equivalent_radius, double elongation,
                        int n_vertices);
Polygon translated(Polygon p, double dx, double dy);

// Separating-axis test for convex polygons.
bool convex_overlap(const Polygon& a, const Polygon& b);
// The overlap of two convex polygons (Sutherland-Hodgman), possibly empty.
Polygon convex_intersection(const Polygon& a, const Polygon& b);
// `mover` translated so that it comes from direction `direction_rad` (seen from `fixed`'s
// centroid) into contact with `fixed` and then `depth_px` further in.
Polygon place_in_contact(const Polygon& fixed, const Polygon& mover, double direction_rad,
                         double depth_px);

// --- rendering ---
struct SceneGrain {
  Polygon outline;
  cv::Scalar bgr;  // the grain's dye
};
struct ScanStyle {
  cv::Scalar paper_bgr{222, 229, 233};
  double noise_sigma = 2.0;    // sensor noise, 8-bit levels
  double texture_sigma = 6.0;  // grain surface mottling, 8-bit levels
  int supersampling = 8;       // per axis, for the area coverage of edge pixels
  std::uint64_t seed = 1;
};
cv::Mat3b render_scan(cv::Size size, const std::vector<SceneGrain>& grains, const ScanStyle& style);

// --- whole synthetic scans ---

struct SynthGrainTruth {
  int id = 0;
  int cluster = 0;    // grains of one cluster touch each other
  std::string shape;  // ellipse | angular
  Polygon outline;
  bool touches_border = false;
};
struct SynthScan {
  cv::Mat3b image;
  double dpi = 0;
  std::vector<SynthGrainTruth> grains;
};
SynthScan synthesize_scan(const SynthOptions& options);

// The ground truth as CSV: id,cluster,shape,touches_border,x_px,y_px,area_px,perimeter_px,
// equivalent_diameter_mm,feret_min_mm,feret_max_mm,perimeter_sphericity.
void write_truth_csv(const SynthScan& scan, const std::filesystem::path& path);

}  // namespace shearlab::grains
