#pragma once
// Splitting touching grains: markers are the significant maxima of the distance transform
// (one a grain centre), and a marker-controlled watershed floods the inverted distance
// transform from them, so two grains part at the neck between them.
#include <opencv2/core.hpp>
#include <vector>

namespace shearlab::grains {

struct MarkerOptions {
  // A maximum of the distance transform marks its own grain only if it rises above the
  // saddle to a higher one by at least max(h_px, h_relative * its height): a convex grain's
  // distance transform has a single maximum up to pixel noise, two grains in contact
  // meet at a neck much narrower than either.
  double h_px = 1.5;
  double h_relative = 0.25;
};

// Significant maxima (their dynamics, computed with a union-find flooding in decreasing
// distance) of `dist` over the pixels where `mask` is set, as row-major pixel indices,
// in a deterministic order. Every 8-connected region of the mask yields at least one.
std::vector<int> distance_maxima(const cv::Mat1f& dist, const cv::Mat1b& mask,
                                 const MarkerOptions& options);

// Meyer's flooding of -dist from the markers over the mask (8-connected): returns labels
// 1..markers.size() on the mask, 0 elsewhere. Ties are broken by arrival order, so the
// result is deterministic.
cv::Mat1i flood_from_markers(const cv::Mat1f& dist, const cv::Mat1b& mask,
                             const std::vector<int>& markers);

}  // namespace shearlab::grains
