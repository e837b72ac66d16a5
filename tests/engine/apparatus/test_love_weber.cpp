#include <gtest/gtest.h>

#include <vector>

#include "engine/measure/love_weber.h"
#include "engine/measure/void_ratio.h"

using namespace shearlab::engine;

TEST(LoveWeber, a_compressed_pair_gives_positive_normal_stress) {
  // Two particles 2 mm apart along x pushing each other with 10 N, in 1e-6 m^3:
  // sigma_xx = F L / V = 10 * 2e-3 / 1e-6 = 2e4 Pa; nothing else.
  const std::vector<ContactForce> c = {{{10, 0, 0}, {2e-3, 0, 0}}};
  const auto s = average_stress(c, 1e-6);
  EXPECT_NEAR(s(0, 0), 2e4, 1e-9);
  EXPECT_NEAR(s.norm() - s(0, 0), 0, 1e-9);
}

TEST(LoveWeber, wall_contacts_give_the_boundary_traction) {
  // One particle of radius R between two plates pressed with F along z: the two wall
  // contacts (branch = centre - contact point) give sigma_zz = 2 F R / V, the average
  // of F / A over a cell of height 2R and area A = V / (2R).
  const double f = 5, r = 1e-3, v = 2e-9;
  const std::vector<ContactForce> c = {{{0, 0, f}, {0, 0, r}}, {{0, 0, -f}, {0, 0, -r}}};
  const auto s = average_stress(c, v);
  EXPECT_NEAR(s(2, 2), f / (v / (2 * r)), 1e-6);
}

TEST(LoveWeber, tau_is_positive_when_the_top_drags_the_specimen_forward) {
  // The top plate pulls the particle below it in +x: force +x, branch (centre - contact) -z.
  const std::vector<ContactForce> c = {{{3, 0, -10}, {0, 0, -1e-3}}, {{-3, 0, 10}, {0, 0, 1e-3}}};
  const auto s = average_stress(c, 1e-6);
  EXPECT_GT(simple_shear_tau(s), 0);
  EXPECT_NEAR(simple_shear_tau(s), 0.5 * 2 * 3 * 1e-3 / 1e-6, 1e-9);
  EXPECT_GT(s(2, 2), 0);
}

TEST(VoidRatio, box_and_solids_volumes_give_e) {
  const std::vector<double> radii = {1e-3, 1e-3};
  const double vs = solid_volume(radii);
  EXPECT_NEAR(vs, 2 * 4.0 / 3.0 * M_PI * 1e-9, 1e-20);
  EXPECT_NEAR(void_ratio(box_volume_for_void_ratio(0.75, vs), vs), 0.75, 1e-12);
}
