// The PSD (by mass) and sphericity (by number) curves a campaign reads.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/grains/distributions.h"
#include "analysis/grains/scan_outputs.h"
#include "tests/grains/scene.h"

using namespace shearlab::grains;

TEST(Distributions, mass_passing_weights_each_grain_by_its_mass) {
  // Grains of 1 and 2 mm with masses 1 and 8: 1/9 of the mass passes at 1 mm.
  const auto c = mass_passing({2.0, 1.0}, {8.0, 1.0}, 11);
  EXPECT_EQ(c.fraction.front(), 0.0);
  EXPECT_EQ(c.fraction.back(), 1.0);
  EXPECT_EQ(c.x.back(), 2.0);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const double expected = c.x[i] < 1.0 ? 0 : (c.x[i] < 2.0 ? 1.0 / 9 : 1);
    EXPECT_DOUBLE_EQ(c.fraction[i], expected) << c.x[i];
  }
  // The curve steps at each grain; quantiles interpolate within one grid step (7 % here).
  EXPECT_GT(quantile(c, 1.0 / 9), 0.99);
  EXPECT_LE(quantile(c, 1.0 / 9), 1.0 * std::pow(2.0 / 0.99, 0.1));
}

TEST(Distributions, number_cdf_counts_grains_and_stays_within_0_and_1) {
  const auto c = number_cdf({0.8, 0.9, 0.9, 1.0}, 1.0, 21);
  EXPECT_EQ(c.fraction.front(), 0.0);
  EXPECT_EQ(c.fraction.back(), 1.0);
  EXPECT_EQ(c.x.back(), 1.0);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const double expected = c.x[i] < 0.8 ? 0 : c.x[i] < 0.9 ? 0.25 : c.x[i] < 1.0 ? 0.75 : 1;
    EXPECT_DOUBLE_EQ(c.fraction[i], expected) << c.x[i];
    if (i > 0) {
      EXPECT_GT(c.x[i], c.x[i - 1]);
    }
  }
}

TEST(Distributions, psd_of_a_synthetic_scan_matches_the_one_of_its_drawn_grains) {
  SynthOptions o;
  o.width_px = 1200;
  o.height_px = 900;
  o.n_grains = 60;
  o.dpi = 600;
  o.border_grains = 0;
  o.seed = 8;
  const SynthScan scan = synthesize_scan(o);
  const auto a = analyze_scan(scan.image, test::options_at(o.dpi), "synthetic");
  const auto measured = scan_distributions(a, PsdDiameter::equivalent);
  std::vector<double> sizes, masses;
  for (const auto& g : scan.grains) {
    const double d = 2 * std::sqrt(polygon_area(g.outline) / std::numbers::pi) * 25.4 / o.dpi;
    sizes.push_back(d);
    masses.push_back(d * d * d);
  }
  const auto truth = mass_passing(sizes, masses);
  for (double f : {0.1, 0.5, 0.9})
    EXPECT_NEAR(quantile(measured.psd, f) / quantile(truth, f), 1, 0.02) << f;
}

TEST(Distributions, rolling_friction_follows_paper_eq_3) {
  EXPECT_DOUBLE_EQ(rolling_friction(1.0), 0.1963);
  EXPECT_NEAR(rolling_friction(0.8), 0.1963 * std::pow(0.8, -8.982), 1e-12);
}
