#pragma once
// Paper section 2.1: saturation threshold -> binary mask -> morphological clean-up ->
// watershed on distance-transform markers -> one labelled region a grain.
#include <opencv2/core.hpp>
#include <vector>

#include "analysis/grains/watershed.h"

namespace shearlab::grains {

struct SegmentationOptions {
  double level = 0.5;            // saturation threshold in [0, 1]
  int opening_radius_px = 1;     // morphological opening: removes specks and 1-px bridges
  double max_hole_area_px = 64;  // enclosed background up to this size is filled
  MarkerOptions markers;
};

struct Region {
  int label = 0;    // value in Segmentation::labels
  cv::Rect box;     // bounding box in the image
  int area_px = 0;  // pixel count
  bool touches_border = false;
};

struct Segmentation {
  cv::Mat1b mask;               // the cleaned-up binary mask (255 grain)
  cv::Mat1f distance;           // its Euclidean distance transform (px)
  cv::Mat1i labels;             // 0 background, 1..regions.size() grains
  std::vector<Region> regions;  // regions[k].label == k + 1
};

Segmentation segment_grains(const cv::Mat1f& saturation, const SegmentationOptions& options);

}  // namespace shearlab::grains
