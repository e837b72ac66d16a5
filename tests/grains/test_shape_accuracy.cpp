// Measures of single generated grains against their analytic values (issue 6, Done when).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/grains/scene.h"

using namespace shearlab::grains;
using namespace shearlab::grains::test;
constexpr double kPi = std::numbers::pi;

TEST(ShapeAccuracy, discs_of_50_px_and_more_have_perimeter_sphericity_within_1_percent_of_1) {
  for (double d : {50.0, 64.0, 90.0, 150.0}) {
    const auto a = analyze_scan(scan_of({ellipse_outline({200.3, 199.6}, d / 2, d / 2, 0)}),
                                options_at(600), "disc");
    const auto g = measured(a);
    ASSERT_EQ(g.size(), 1u) << d;
    EXPECT_NEAR(g[0].perimeter_sphericity, 1.0, 0.01) << "D = " << d << " px";
  }
}

TEST(ShapeAccuracy, squares_have_perimeter_sphericity_0_886_within_2_percent) {
  const double expected = std::sqrt(kPi) / 2;  // 0.886
  for (double angle_deg : {0.0, 10.0, 22.5, 45.0, 63.0}) {
    const auto a =
        analyze_scan(scan_of({rectangle_outline({200.2, 200.7}, 80, 80, angle_deg * kPi / 180)}),
                     options_at(600), "square");
    const auto g = measured(a);
    ASSERT_EQ(g.size(), 1u) << angle_deg;
    EXPECT_NEAR(g[0].perimeter_sphericity / expected, 1.0, 0.02) << angle_deg << " deg";
  }
}

TEST(ShapeAccuracy, ellipse_perimeters_match_ramanujan_within_2_percent) {
  for (auto [a_px, b_px] : {std::pair{60.0, 30.0}, {70.0, 20.0}, {45.0, 35.0}}) {
    const auto a = analyze_scan(scan_of({ellipse_outline({200, 200}, a_px, b_px, 0.4)}),
                                options_at(600), "ellipse");
    const auto g = measured(a);
    ASSERT_EQ(g.size(), 1u);
    const double p = ellipse_perimeter(a_px, b_px);
    EXPECT_NEAR(g[0].perimeter_px / p, 1.0, 0.02) << a_px << "x" << b_px;
    const double s_p = perimeter_sphericity(kPi * a_px * b_px, p);
    EXPECT_NEAR(g[0].perimeter_sphericity / s_p, 1.0, 0.02) << a_px << "x" << b_px;
  }
}

TEST(ShapeAccuracy, equivalent_diameters_within_2_percent_in_mm_through_the_dpi) {
  for (double dpi : {300.0, 600.0, 1200.0}) {
    const double d_mm = 3.0;
    const double r_px = d_mm / 25.4 * dpi / 2;
    const cv::Size size(int(6 * r_px) + 20, int(6 * r_px) + 20);
    const auto a = analyze_scan(scan_of({ellipse_outline({size.width / 2.0, size.height / 2.0},
                                                         r_px * 1.3, r_px / 1.3, 0.2)},
                                        size),
                                options_at(dpi), "ellipse");
    const auto g = measured(a);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_NEAR(g[0].equivalent_diameter_px * a.mm_per_px / d_mm, 1.0, 0.02) << dpi << " dpi";
  }
}

TEST(ShapeAccuracy, feret_diameters_of_a_rectangle_are_its_sides) {
  const auto a = analyze_scan(scan_of({rectangle_outline({200, 200}, 150, 60, 0.3)}),
                              options_at(600), "rectangle");
  const auto g = measured(a);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NEAR(g[0].feret_min_px, 60, 1.0);
  EXPECT_NEAR(g[0].feret_max_px / std::hypot(150, 60), 1.0, 0.01);  // blurred corners
  EXPECT_NEAR(g[0].aspect_ratio, 60 / std::hypot(150, 60), 0.02);
  EXPECT_NEAR(g[0].convexity, 1.0, 0.01);
}

TEST(ShapeAccuracy, measures_do_not_change_with_grain_rotation_beyond_2_percent) {
  Rng rng(7);
  const Polygon base = angular_outline(rng, {0, 0}, 45, 1.6, 7);
  GrainMeasurement ref;
  for (int k = 0; k < 8; ++k) {
    const double t = k * kPi / 7.3;
    Polygon p;
    for (const auto& v : base)
      p.push_back({200.4 + std::cos(t) * v.x - std::sin(t) * v.y,
                   199.8 + std::sin(t) * v.x + std::cos(t) * v.y});
    const auto g = measured(analyze_scan(scan_of({p}, {400, 400}, k + 1), options_at(600), "rot"));
    ASSERT_EQ(g.size(), 1u);
    if (k == 0) {
      ref = g[0];
      continue;
    }
    for (auto [name, v, r] : {std::tuple{"area", g[0].area_px, ref.area_px},
                              {"perimeter", g[0].perimeter_px, ref.perimeter_px},
                              {"S_P", g[0].perimeter_sphericity, ref.perimeter_sphericity},
                              {"feret_min", g[0].feret_min_px, ref.feret_min_px},
                              {"feret_max", g[0].feret_max_px, ref.feret_max_px}}) {
      EXPECT_NEAR(v / r, 1.0, 0.02) << name << " at rotation " << k;
    }
  }
}

TEST(ShapeAccuracy, uneven_illumination_across_the_scan_does_not_move_the_edges) {
  std::vector<Polygon> discs;
  for (int k = 0; k < 5; ++k) discs.push_back(ellipse_outline({70.0 + 130 * k, 100.3}, 30, 30, 0));
  cv::Mat3b scan = scan_of(discs, {660, 200});
  for (int j = 0; j < scan.cols; ++j) {  // 40 % less light on the left than on the right
    const double k = 0.6 + 0.4 * j / (scan.cols - 1);
    for (int i = 0; i < scan.rows; ++i)
      for (int c = 0; c < 3; ++c) scan(i, j)[c] = cv::saturate_cast<uchar>(scan(i, j)[c] * k);
  }
  const auto g = measured(analyze_scan(scan, options_at(600), "ramp"));
  ASSERT_EQ(g.size(), 5u);
  for (const auto& m : g) {
    EXPECT_NEAR(m.equivalent_diameter_px / 60, 1.0, 0.01) << "at x = " << m.centroid.x;
    EXPECT_NEAR(m.perimeter_sphericity, 1.0, 0.01) << "at x = " << m.centroid.x;
  }
}
