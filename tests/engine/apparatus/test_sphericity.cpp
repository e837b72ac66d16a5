#include <gtest/gtest.h>

#include <algorithm>

#include "core/errors.h"
#include "engine/apparatus/sphericity.h"

using namespace shearlab;
using namespace shearlab::engine;

TEST(Sphericity, rolling_friction_follows_paper_eq3) {
  // Tabulated values of mu_r = 0.1963 S^-8.982, given to 2-3 digits: within 1 %.
  EXPECT_NEAR(rolling_friction_from_sphericity(1.0), 0.1963, 1e-12);
  EXPECT_NEAR(rolling_friction_from_sphericity(0.95), 0.31, 0.01 * 0.31);
  EXPECT_NEAR(rolling_friction_from_sphericity(0.90), 0.51, 0.01 * 0.51);
  EXPECT_NEAR(rolling_friction_from_sphericity(0.85), 0.84, 0.01 * 0.84);
  EXPECT_NEAR(rolling_friction_from_sphericity(0.80), 1.46, 0.01 * 1.46);
}

TEST(Sphericity, constant_gives_the_value_to_every_particle) {
  const auto s = sample_sphericity(SphericityDistribution::constant(0.9), 50, 1);
  EXPECT_TRUE(std::all_of(s.begin(), s.end(), [](double v) { return v == 0.9; }));
}

TEST(Sphericity, uniform_samples_fill_the_range_with_the_right_mean) {
  const auto s = sample_sphericity(SphericityDistribution::uniform(0.8, 0.95), 20000, 2);
  double mean = 0;
  for (double v : s) {
    EXPECT_GE(v, 0.8);
    EXPECT_LE(v, 0.95);
    mean += v / s.size();
  }
  EXPECT_NEAR(mean, 0.875, 0.002);  // standard error ~3e-4
}

TEST(Sphericity, table_cdf_is_followed) {
  const SphericityDistribution d{{0.7, 0.8, 1.0}, {0.0, 0.5, 1.0}};
  const auto s = sample_sphericity(d, 20000, 3);
  const auto below = std::count_if(s.begin(), s.end(), [](double v) { return v <= 0.8; });
  EXPECT_NEAR(static_cast<double>(below) / s.size(), 0.5, 0.015);
}

TEST(Sphericity, rejects_values_outside_zero_one) {
  EXPECT_THROW(validate_sphericity(SphericityDistribution::constant(1.2), "x", "sphericity"), InputError);
  EXPECT_THROW(validate_sphericity({{0.8, 0.9}, {0.0, 0.7}}, "x", "sphericity"), InputError);
}
