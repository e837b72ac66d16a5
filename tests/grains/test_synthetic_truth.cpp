// A whole synthetic scan against its ground truth, and the analysis' determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/core/utility.hpp>

#include "tests/grains/scene.h"

using namespace shearlab::grains;
using namespace shearlab::grains::test;

namespace {
SynthScan small_scan(std::uint64_t seed) {
  SynthOptions o;
  o.width_px = 900;
  o.height_px = 700;
  o.n_grains = 40;
  o.dpi = 600;
  o.border_grains = 2;
  o.seed = seed;
  return synthesize_scan(o);
}
}  // namespace

TEST(SyntheticTruth, isolated_grains_match_their_drawn_outlines_within_2_percent) {
  const SynthScan scan = small_scan(3);
  const auto a = analyze_scan(scan.image, options_at(scan.dpi), "synthetic");
  int compared = 0;
  for (const auto& t : scan.grains) {
    if (t.cluster != 0 || t.touches_border) continue;  // contacts move the split by a pixel
    const Point2 c = polygon_centroid(t.outline);
    const GrainMeasurement* match = nullptr;
    for (const auto& g : a.grains)
      if (std::hypot(g.centroid.x - c.x, g.centroid.y - c.y) < 2) match = &g;
    ASSERT_NE(match, nullptr) << "grain " << t.id << " not found";
    const double area = polygon_area(t.outline), perimeter = polygon_perimeter(t.outline);
    const Feret f = feret_diameters(convex_hull(t.outline));
    EXPECT_NEAR(match->equivalent_diameter_px / (2 * std::sqrt(area / std::numbers::pi)), 1, 0.02)
        << t.id;
    EXPECT_NEAR(match->perimeter_sphericity / perimeter_sphericity(area, perimeter), 1, 0.02)
        << t.id;
    EXPECT_NEAR(match->feret_min_px / f.min, 1, 0.03) << t.id;
    EXPECT_NEAR(match->feret_max_px / f.max, 1, 0.03) << t.id;
    ++compared;
  }
  EXPECT_GE(compared, 10);
}

TEST(SyntheticTruth, the_same_seed_draws_the_same_scan) {
  const SynthScan a = small_scan(4), b = small_scan(4);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.image, small_scan(5).image, cv::NORM_INF), 0.0);
}

TEST(SyntheticTruth, results_are_identical_whatever_the_opencv_thread_count) {
  const SynthScan scan = small_scan(6);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const auto one = analyze_scan(scan.image, options_at(scan.dpi), "synthetic");
  cv::setNumThreads(std::max(threads, 4));
  const auto many = analyze_scan(scan.image, options_at(scan.dpi), "synthetic");
  cv::setNumThreads(threads);
  ASSERT_EQ(one.grains.size(), many.grains.size());
  for (std::size_t i = 0; i < one.grains.size(); ++i) {
    EXPECT_EQ(one.grains[i].area_px, many.grains[i].area_px);
    EXPECT_EQ(one.grains[i].perimeter_px, many.grains[i].perimeter_px);
    EXPECT_EQ(one.grains[i].sphericity, many.grains[i].sphericity);
  }
}
