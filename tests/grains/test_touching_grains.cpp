// The watershed splits grains in contact: counts are exact for pairs and clusters of up to
// five (issue 6, Done when).
#include <gtest/gtest.h>

#include <numbers>

#include "tests/grains/scene.h"

using namespace shearlab::grains;
using namespace shearlab::grains::test;
constexpr double kPi = std::numbers::pi;

namespace {
// A cluster of `n` grains, each new one brought into contact (1 px deep) with the previous
// one from a fresh direction, kept only when it does not overlap the others.
std::vector<Polygon> cluster(Rng& rng, int n, bool angular) {
  std::vector<Polygon> members;
  Point2 centre{300, 300};
  auto make = [&] {
    const double r = rng.uniform(22, 40);
    return angular ? angular_outline(rng, centre, r, rng.uniform(1, 1.6), rng.integer(5, 9))
                   : ellipse_outline(centre, r * 1.2, r / 1.2, rng.uniform(0, kPi), 360);
  };
  members.push_back(make());
  while (static_cast<int>(members.size()) < n) {
    Polygon g = place_in_contact(members.back(), make(), rng.uniform(0, 2 * kPi), 1.0);
    const double small = std::min(feret_diameters(convex_hull(g)).min,
                                  feret_diameters(convex_hull(members.back())).min);
    // Outlines grown by 0.75 px: blur and anti-aliasing also join edges a pixel apart; the
    // neck stays under half the smaller grain's width (as synthesize_scan does).
    auto grown = [](const Polygon& p) {
      const Point2 c = polygon_centroid(p);
      const double f = 1 + 1.5 / feret_diameters(convex_hull(p)).min;
      Polygon out;
      for (const auto& v : p) out.push_back({c.x + f * (v.x - c.x), c.y + f * (v.y - c.y)});
      return out;
    };
    const Polygon neck =
        convex_intersection(grown(convex_hull(members.back())), grown(convex_hull(g)));
    if (neck.size() >= 3 && feret_diameters(convex_hull(neck)).max > small / 2) continue;
    bool clear = true;
    for (const auto& v : g)  // well inside the 600 x 600 scan
      if (v.x < 20 || v.y < 20 || v.x > 580 || v.y > 580) clear = false;
    for (std::size_t k = 0; k + 1 < members.size(); ++k)
      if (convex_overlap(grown(members[k]), grown(g))) clear = false;  // apart from the others
    if (clear) members.push_back(std::move(g));
  }
  return members;
}
}  // namespace

TEST(TouchingGrains, a_touching_pair_of_discs_counts_as_two) {
  const Polygon a = ellipse_outline({200, 200}, 30, 30, 0);
  const Polygon b = place_in_contact(a, ellipse_outline({0, 0}, 30, 30, 0), 0.3, 1.0);
  const auto g = measured(analyze_scan(scan_of({a, b}), options_at(600), "pair"));
  ASSERT_EQ(g.size(), 2u);
  for (const auto& m : g) EXPECT_NEAR(m.equivalent_diameter_px / 60, 1.0, 0.04);
}

TEST(TouchingGrains, a_big_and_a_small_grain_in_contact_part_at_the_neck) {
  const Polygon a = ellipse_outline({200, 200}, 50, 50, 0);
  const Polygon b = place_in_contact(a, ellipse_outline({0, 0}, 20, 20, 0), 1.0, 1.0);
  const auto g = measured(analyze_scan(scan_of({a, b}), options_at(600), "pair"));
  ASSERT_EQ(g.size(), 2u);
  const auto& big = g[0].area_px > g[1].area_px ? g[0] : g[1];
  const auto& small = g[0].area_px > g[1].area_px ? g[1] : g[0];
  EXPECT_NEAR(big.equivalent_diameter_px / 100, 1.0, 0.03);
  EXPECT_NEAR(small.equivalent_diameter_px / 40, 1.0, 0.05);
}

TEST(TouchingGrains, counts_are_exact_for_clusters_of_two_to_five_grains) {
  Rng rng(11);
  for (int n = 2; n <= 5; ++n) {
    for (bool angular : {false, true}) {
      for (int rep = 0; rep < 3; ++rep) {
        const auto members = cluster(rng, n, angular);
        const auto a =
            analyze_scan(scan_of(members, {600, 600}, 100 * n + rep), options_at(600), "cluster");
        EXPECT_EQ(static_cast<int>(measured(a).size()), n)
            << n << (angular ? " angular" : " elliptic") << " grains, repetition " << rep;
        EXPECT_EQ(a.grains.size(), measured(a).size()) << "nothing excluded";
      }
    }
  }
}

TEST(TouchingGrains, a_synthetic_scan_yields_every_grain_it_was_drawn_with) {
  SynthOptions o;
  o.width_px = 900;
  o.height_px = 700;
  o.n_grains = 40;
  o.dpi = 600;
  o.border_grains = 3;
  o.seed = 5;
  const SynthScan scan = synthesize_scan(o);
  int inside = 0, border = 0;
  for (const auto& t : scan.grains) (t.touches_border ? border : inside)++;
  const auto a = analyze_scan(scan.image, options_at(o.dpi), "synthetic");
  EXPECT_EQ(a.count(GrainStatus::measured), inside);
  EXPECT_EQ(a.count(GrainStatus::touches_border), border);
  EXPECT_EQ(a.count(GrainStatus::too_small), 0);
}
