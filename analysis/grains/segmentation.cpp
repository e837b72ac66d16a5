#include "analysis/grains/segmentation.h"

#include <opencv2/imgproc.hpp>

namespace shearlab::grains {

namespace {

cv::Mat1b grain_mask(const cv::Mat1f& saturation, const SegmentationOptions& o) {
  cv::Mat1b mask = saturation > static_cast<float>(o.level);
  if (o.opening_radius_px > 0) {
    const int k = 2 * o.opening_radius_px + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  // Fill small enclosed holes (low-saturation specks inside a grain). Large enclosed
  // background is kept: a ring of touching grains can enclose real paper.
  cv::Mat1b background = mask == 0;
  cv::Mat1i holes, stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(background, holes, stats, centroids, 4, CV_32S);
  for (int k = 1; k < n; ++k) {
    const int x = stats(k, cv::CC_STAT_LEFT), y = stats(k, cv::CC_STAT_TOP);
    const int w = stats(k, cv::CC_STAT_WIDTH), h = stats(k, cv::CC_STAT_HEIGHT);
    const bool at_border = x == 0 || y == 0 || x + w == mask.cols || y + h == mask.rows;
    if (at_border || stats(k, cv::CC_STAT_AREA) > o.max_hole_area_px) continue;
    const cv::Rect r(x, y, w, h);
    mask(r).setTo(255, holes(r) == k);
  }
  return mask;
}

}  // namespace

Segmentation segment_grains(const cv::Mat1f& saturation, const SegmentationOptions& o) {
  const cv::Mat1b mask = grain_mask(saturation, o);
  cv::Mat1f dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat1i components, stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, components, stats, centroids, 8, CV_32S);

  Segmentation s;
  s.mask = mask;
  s.distance = dist;
  s.labels = cv::Mat1i(mask.size(), 0);
  for (int k = 1; k < n; ++k) {
    const cv::Rect box(stats(k, cv::CC_STAT_LEFT), stats(k, cv::CC_STAT_TOP),
                       stats(k, cv::CC_STAT_WIDTH), stats(k, cv::CC_STAT_HEIGHT));
    const cv::Mat1b component = components(box) == k;
    const cv::Mat1f d = dist(box).clone();
    const std::vector<int> markers = distance_maxima(d, component, o.markers);
    cv::Mat1i local;
    if (markers.size() > 1) {
      local = flood_from_markers(d, component, markers);
    } else {
      local = cv::Mat1i(box.size(), 0);
      local.setTo(1, component);
    }
    const int first = static_cast<int>(s.regions.size()) + 1;
    for (std::size_t m = 0; m < std::max<std::size_t>(markers.size(), 1); ++m)
      s.regions.push_back(Region{first + static_cast<int>(m), {}, 0, false});
    // Place the local labels and collect each region's box, area and border contact.
    std::vector<int> x0(markers.size() + 1, box.width), y0(x0.size(), box.height),
        x1(x0.size(), -1), y1(x0.size(), -1);
    for (int i = 0; i < box.height; ++i) {
      const int* row = local.ptr<int>(i);
      int* out = s.labels.ptr<int>(box.y + i) + box.x;
      for (int j = 0; j < box.width; ++j) {
        const int l = row[j];
        if (l == 0) continue;
        out[j] = first + l - 1;
        Region& r = s.regions[first + l - 2];
        ++r.area_px;
        x0[l - 1] = std::min(x0[l - 1], j);
        x1[l - 1] = std::max(x1[l - 1], j);
        y0[l - 1] = std::min(y0[l - 1], i);
        y1[l - 1] = std::max(y1[l - 1], i);
      }
    }
    for (std::size_t m = 0; m < std::max<std::size_t>(markers.size(), 1); ++m) {
      Region& r = s.regions[first + m - 1];
      r.box = cv::Rect(box.x + x0[m], box.y + y0[m], x1[m] - x0[m] + 1, y1[m] - y0[m] + 1);
      r.touches_border =
          r.box.x == 0 || r.box.y == 0 || r.box.br().x == mask.cols || r.box.br().y == mask.rows;
    }
  }
  return s;
}

}  // namespace shearlab::grains
