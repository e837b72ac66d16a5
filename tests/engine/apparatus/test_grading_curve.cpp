#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "core/errors.h"
#include "engine/apparatus/grading_curve.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
using namespace shearlab::engine;

namespace {
double mass_passing(const std::vector<double>& radii, double d) {
  double below = 0, total = 0;
  for (double r : radii) {
    const double v = r * r * r;
    total += v;
    if (2 * r <= d) below += v;
  }
  return below / total;
}
}  // namespace

TEST(GradingCurve, sampled_radii_follow_the_curve_by_mass) {
  const GradingCurve curve{{1e-3, 1.5e-3, 2e-3}, {0.0, 0.2, 1.0}};
  const double vs = 2e-5;  // ~13000 grains
  const auto radii = sample_radii(curve, vs, 7);
  // Mass fraction within 1 % (absolute) of the curve at its points and between them.
  EXPECT_NEAR(mass_passing(radii, 1.5e-3), 0.2, 0.01);
  EXPECT_NEAR(mass_passing(radii, 1.25e-3), 0.1, 0.01);
  EXPECT_NEAR(mass_passing(radii, 1.75e-3), 0.6, 0.01);
  double v = 0;
  for (double r : radii) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(v / vs, 1.0, 1e-3);  // the solid volume is met to a grain or two
  for (double r : radii) {
    EXPECT_GE(2 * r, 1e-3);
    EXPECT_LE(2 * r, 2e-3);
  }
}

TEST(GradingCurve, same_seed_gives_identical_radii_and_another_seed_does_not) {
  const auto curve = GradingCurve::uniform_by_mass(1e-3, 2e-3);
  const auto a = sample_radii(curve, 5e-6, 3), b = sample_radii(curve, 5e-6, 3), c = sample_radii(curve, 5e-6, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(GradingCurve, d50_is_interpolated_by_mass) {
  EXPECT_DOUBLE_EQ(GradingCurve::uniform_by_mass(1e-3, 2e-3).diameter_at_passing(0.5), 1.5e-3);
  const GradingCurve curve{{1e-3, 1.5e-3, 2e-3}, {0.0, 0.2, 1.0}};
  EXPECT_NEAR(curve.diameter_at_passing(0.6), 1.75e-3, 1e-15);
}

TEST(GradingCurve, rejects_non_monotone_curve_naming_the_field) {
  const GradingCurve curve{{1e-3, 1.5e-3, 2e-3}, {0.0, 0.6, 0.5}};
  try {
    validate_grading_curve(curve, "spec.json", "psd");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "psd.passing[2]");
  }
}

TEST(GradingCurve, rejects_curve_not_ending_at_100_percent) {
  const GradingCurve curve{{1e-3, 2e-3}, {0.0, 0.9}};
  EXPECT_THROW(validate_grading_curve(curve, "spec.json", "psd"), InputError);
  const GradingCurve unsorted{{2e-3, 1e-3}, {0.0, 1.0}};
  EXPECT_THROW(validate_grading_curve(unsorted, "spec.json", "psd"), InputError);
}

TEST(GradingCurve, reads_the_image_analysis_csv) {
  test::TempDir dir;
  {
    std::ofstream out(dir / "psd.csv");
    out << "d_mm,passing\n1.0,0\n1.5,0.4\n2.0,1\n";
  }
  const auto curve = read_grading_csv((dir / "psd.csv").string());
  ASSERT_EQ(curve.d_m.size(), 3u);
  EXPECT_DOUBLE_EQ(curve.d_m[1], 1.5e-3);
  EXPECT_DOUBLE_EQ(curve.passing[1], 0.4);
  {
    std::ofstream out(dir / "bad.csv");
    out << "d,passing\n1.0,0\n";
  }
  EXPECT_THROW(read_grading_csv((dir / "bad.csv").string()), InputError);
}
