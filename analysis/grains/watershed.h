#pragma once
// Splitting touching grains: markers are the significant maxima of the distance transform
// (one a grain centre), and a marker-controlled watershed floods the inverted distance
// transform from them, so two grains part at the neck between them.
#include <opencv2/core.hpp>
#include <vector>

#include "analysis/grains/analysis_options.h"

namespace shearlab::grains {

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
