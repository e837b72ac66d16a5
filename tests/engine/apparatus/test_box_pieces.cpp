#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/apparatus/hinged_side_wall.h"
#include "engine/apparatus/wall_servo.h"
#include "engine/measure/wall_profile.h"
#include "engine/protocols/blow_up.h"
#include "engine/protocols/specimen_generation.h"

using namespace shearlab::engine;

TEST(WallServo, closes_alpha_of_the_force_error_per_step_and_respects_the_cap) {
  const WallServo servo{0.5, 10.0};
  // 10 N short with 1e6 N/m of contacts: half of the 1e-5 m gap in one step of 1e-6 s.
  EXPECT_NEAR(servo.velocity(10.0, 1e6, 1e-6) * 1e-6, 0.5 * 10.0 / 1e6, 1e-18);
  EXPECT_DOUBLE_EQ(servo.velocity(1e9, 1e6, 1e-6), 10.0);
  EXPECT_DOUBLE_EQ(servo.velocity(-1e9, 1e6, 1e-6), -10.0);
  EXPECT_DOUBLE_EQ(servo.velocity(5.0, 0.0, 1e-6), 10.0);  // no contact: approach at the cap
}

TEST(HingedSideWall, normal_turns_with_the_top_displacement) {
  const HingedSideWall left{{0, 0, 0}, true}, right{{0.07, 0, 0}, false};
  const double h = 0.03, u = 0.003;  // gamma = 0.1
  const Eigen::Vector3d n = left.normal(u, h);
  EXPECT_NEAR(n.dot(Eigen::Vector3d(u, 0, h).normalized()), 0.0, 1e-15);  // perpendicular to the wall
  EXPECT_GT(n.x(), 0);
  EXPECT_NEAR(std::atan2(-n.z(), n.x()), std::atan(0.1), 1e-15);
  EXPECT_NEAR((right.normal(u, h) + n).norm(), 0.0, 1e-15);
  // d/dt atan(u / H) with H fixed: u_dot H / (u^2 + H^2).
  EXPECT_NEAR(left.angular_velocity_y(u, h, 0.01, 0.0), 0.01 * h / (u * u + h * h), 1e-15);
}

TEST(WallProfile, bins_forces_into_stresses_along_the_wall) {
  const std::vector<WallContactForce> c = {{0.001, 1.0, 10.0}, {0.0015, 1.0, 10.0}, {0.069, -2.0, 5.0}};
  const auto p = bin_wall_profile(c, 0.07, 0.005, 35);  // 2 mm bins, 1e-5 m^2 each
  ASSERT_EQ(p.x_mm.size(), 35u);
  EXPECT_NEAR(p.x_mm[0], 1.0, 1e-12);
  EXPECT_NEAR(p.sigma_z_kPa[0], 20.0 / 1e-5 * 1e-3, 1e-9);
  EXPECT_NEAR(p.tau_kPa[0], 2.0 / 1e-5 * 1e-3, 1e-9);
  EXPECT_NEAR(p.tau_kPa[34], -2.0 / 1e-5 * 1e-3, 1e-9);
  EXPECT_EQ(p.sigma_z_kPa[10], 0.0);
}

TEST(BlowUp, names_nan_escape_and_energy_growth) {
  BlowUpLimits l;
  l.escape_distance = 2e-3;
  StabilityProbe ok;
  ok.elastic_J = 1e-3;
  ok.kinetic_J = 1e-6;
  EXPECT_FALSE(blow_up_reason(ok, l).has_value());
  StabilityProbe nan = ok;
  nan.all_finite = false;
  EXPECT_NE(blow_up_reason(nan, l)->find("NaN"), std::string::npos);
  StabilityProbe escape = ok;
  escape.worst_escape = 5e-3;
  EXPECT_NE(blow_up_reason(escape, l)->find("escaped"), std::string::npos);
  StabilityProbe energy = ok;
  energy.kinetic_J = 1.0;
  EXPECT_NE(blow_up_reason(energy, l)->find("energy growth"), std::string::npos);
}

TEST(Generation, placed_spheres_do_not_overlap_even_across_the_periodic_side) {
  std::vector<double> radii(300, 0.4e-3);
  for (std::size_t i = 0; i < radii.size(); i += 3) radii[i] = 0.6e-3;
  const auto x = place_without_overlap(radii, {0, 0, 0}, {0.014, 0.005, 0.01}, false, true, false, 3);
  ASSERT_EQ(x.size(), radii.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i].x(), radii[i]);
    EXPECT_LE(x[i].z(), 0.01 - radii[i]);
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      Eigen::Vector3d d = x[j] - x[i];
      d.y() -= 0.005 * std::round(d.y() / 0.005);
      EXPECT_GE(d.norm(), radii[i] + radii[j]) << i << " " << j;
    }
  }
  EXPECT_EQ(x, place_without_overlap(radii, {0, 0, 0}, {0.014, 0.005, 0.01}, false, true, false, 3));
}
