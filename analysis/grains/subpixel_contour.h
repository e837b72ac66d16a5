#pragma once
// Subpixel outlines: the iso-line of a smooth grey field by marching squares. On a pixel
// grid the 8-connected boundary overestimates a circle's perimeter by about 5 % and its
// error depends on orientation; the iso-line of the anti-aliased (or lightly blurred) field
// follows the true edge to a small fraction of a pixel (docs/grains.md, "Perimeter").
#include <opencv2/core.hpp>
#include <vector>

#include "analysis/grains/polygon.h"

namespace shearlab::grains {

// All closed iso-lines {field = level} of a CV_32F field, as polygons in pixel coordinates
// (pixel centres at integers) offset by `origin`. Samples above `level` are inside. The
// field must be below `level` along its border so that every line closes.
std::vector<Polygon> iso_contours(const cv::Mat1f& field, float level, Point2 origin = {});

// The iso-line of largest area, or an empty polygon when there is none.
Polygon largest_iso_contour(const cv::Mat1f& field, float level, Point2 origin = {});

}  // namespace shearlab::grains
