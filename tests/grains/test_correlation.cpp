// The S = f(S_P) correlation and the synthetic 3D grains it is fitted on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/grains/analysis_options.h"
#include "analysis/grains/correlation_fit.h"
#include "analysis/grains/grain_shapes_3d.h"
#include "analysis/grains/sphericity_correlation.h"
#include "core/errors.h"

using namespace shearlab::grains;
constexpr double kPi = std::numbers::pi;

TEST(Shapes3d, a_sphere_has_true_and_perimeter_sphericity_1) {
  const Ellipsoid sphere{2, 2, 2};
  EXPECT_NEAR(wadell_sphericity(volume(sphere), surface_area(sphere)), 1.0, 1e-12);
  for (const Vec3& n : {Vec3{0, 0, 1}, Vec3{0.6, 0, 0.8}, Vec3{0.48, 0.6, 0.64}})
    EXPECT_NEAR(projected_perimeter_sphericity(sphere, n), 1.0, 1e-12);
}

TEST(Shapes3d, ellipsoid_surface_matches_the_closed_form_of_spheroids) {
  // Prolate a > b = c: A = 2 pi b^2 (1 + a / (b e) asin e), e^2 = 1 - b^2 / a^2.
  const double a = 2, b = 1, e = std::sqrt(1 - b * b / (a * a));
  EXPECT_NEAR(surface_area(Ellipsoid{a, b, b}), 2 * kPi * b * b * (1 + a / (b * e) * std::asin(e)),
              1e-9);
  // Oblate a = b > c: A = 2 pi a^2 (1 + (1 - e^2) / e atanh e), e^2 = 1 - c^2 / a^2.
  const double c = 0.5, eo = std::sqrt(1 - c * c / (b * b));
  EXPECT_NEAR(surface_area(Ellipsoid{b, b, c}),
              2 * kPi * b * b * (1 + (1 - eo * eo) / eo * std::atanh(eo)), 1e-9);
}

TEST(Shapes3d, hull_of_a_cube_has_the_cube_sphericity_and_square_shadows) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const auto cube = convex_hull_3d(corners);
  EXPECT_NEAR(volume(cube), 1.0, 1e-12);
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-12);
  EXPECT_NEAR(wadell_sphericity(volume(cube), surface_area(cube)), std::cbrt(kPi / 6),
              1e-12);  // 0.806
  EXPECT_NEAR(projected_perimeter_sphericity(cube, {0, 0, 1}), std::sqrt(kPi) / 2, 1e-12);
}

TEST(Shapes3d, projected_ellipse_of_an_ellipsoid_along_an_axis_has_its_two_other_axes) {
  const Ellipsoid e{3, 2, 1};
  const double expected = perimeter_sphericity(kPi * 3 * 2, ellipse_perimeter(3, 2));
  EXPECT_NEAR(projected_perimeter_sphericity(e, {0, 0, 1}), expected, 1e-12);
}

TEST(Correlation, the_default_is_what_the_seeded_fit_gives) {
  const auto fit = fit_power_gap(correlation_samples(CorrelationSampleOptions{}));
  EXPECT_NEAR(fit.fit.alpha, kSyntheticConvexAlpha, 1e-9);
  EXPECT_NEAR(fit.fit.beta, kSyntheticConvexBeta, 1e-9);
  EXPECT_LT(fit.rms, 0.07);  // the scatter that docs/grains.md quotes
}

TEST(Correlation, the_same_seed_gives_bit_identical_samples) {
  CorrelationSampleOptions o;
  o.ellipsoids = 50;
  o.polyhedra = 50;
  const auto a = correlation_samples(o), b = correlation_samples(o);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].sphericity, b[i].sphericity);
    EXPECT_EQ(a[i].perimeter_sphericity, b[i].perimeter_sphericity);
  }
}

TEST(Correlation, the_default_maps_1_to_1_and_is_monotone_on_its_range) {
  const auto& c = find_sphericity_correlation(kDefaultSphericityCorrelation, "--correlation");
  EXPECT_EQ(c.true_sphericity(1.0), 1.0);
  double previous = 0;
  for (double s_p = 0.45; s_p <= 1.0; s_p += 0.001) {
    const double s = c.true_sphericity(s_p);
    EXPECT_GT(s, previous) << s_p;
    EXPECT_LE(s, 1.0);
    previous = s;
  }
}

TEST(Correlation, correlations_are_found_by_name_and_unknown_names_are_input_errors) {
  EXPECT_EQ(find_sphericity_correlation("identity", "f").true_sphericity(0.8), 0.8);
  EXPECT_THROW(find_sphericity_correlation("rorato2019", "--correlation"), shearlab::InputError);
}
