// Micromechanical measures of a snapshot (paper Figs. 11-12), on hand-made snapshots.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/micromechanics.h"

using namespace shearlab::analysis;

namespace {
// Three particles in a row along x at z = 5 mm; contacts 0-1, 1-2 and 2-wall.
Snapshot three_in_a_row() {
  Snapshot s;
  s.n_particles = 3;
  s.position = {0.001, 0.0, 0.005, 0.003, 0.0, 0.005, 0.005, 0.0, 0.005};
  s.radius = {0.001, 0.001, 0.001};
  s.rotation = {0, std::numbers::pi / 2, 0, 0, -std::numbers::pi, 0, 0, 0, 0};
  s.pair = {0, 1, 1, 2, 2, -1};
  s.n_contacts = 3;
  s.force = {3, 0, 4, 0, 0, 1, 9, 9, 9};
  s.sliding = {1, 0, 0};
  return s;
}
}  // namespace

TEST(Micromechanics, coordination_counts_particle_contacts_twice_per_particle) {
  EXPECT_DOUBLE_EQ(coordination_number(three_in_a_row()), 2.0 * 2 / 3);
}

TEST(Micromechanics, sliding_fraction_is_over_all_contacts) {
  EXPECT_DOUBLE_EQ(sliding_fraction(three_in_a_row()), 1.0 / 3);
}

TEST(Micromechanics, force_network_joins_centres_in_mm_and_leaves_out_walls) {
  const auto net = contact_force_network(three_in_a_row());
  ASSERT_EQ(net.force_N.size(), 2u);
  EXPECT_DOUBLE_EQ(net.x1_mm[0], 1.0);
  EXPECT_DOUBLE_EQ(net.x2_mm[0], 3.0);
  EXPECT_DOUBLE_EQ(net.z2_mm[1], 5.0);
  EXPECT_DOUBLE_EQ(net.force_N[0], 5.0);
  EXPECT_DOUBLE_EQ(net.force_N[1], 1.0);
}

TEST(Micromechanics, rotation_field_is_the_rotation_about_y_in_degrees) {
  const auto f = rotation_field(three_in_a_row());
  ASSERT_EQ(f.rotation_deg.size(), 3u);
  EXPECT_NEAR(f.rotation_deg[0], 90.0, 1e-12);
  EXPECT_NEAR(f.rotation_deg[1], -180.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.radius_mm[2], 1.0);
}

TEST(Micromechanics, snapshots_are_picked_nearest_to_the_targets_without_repeats) {
  const std::vector<SnapshotInfo> infos{
      {"0000", 0.0, 0, 0}, {"0001", 0.098, 0, 0}, {"0002", 0.21, 0, 0}};
  const std::vector<double> targets{0.0, 0.1, 0.2};
  EXPECT_EQ(pick_snapshots(infos, targets, false), (std::vector<size_t>{0, 1, 2}));
  const std::vector<double> twice{0.1, 0.1};
  EXPECT_EQ(pick_snapshots(infos, twice, false),
            (std::vector<size_t>{1, 0}));  // 0.0 is 0.1 away, 0.21 is 0.11
  EXPECT_TRUE(pick_snapshots({}, targets, false).empty());
}
