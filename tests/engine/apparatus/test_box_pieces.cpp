#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/apparatus/simple_shear_box.h"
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
  EXPECT_DOUBLE_EQ(servo.velocity(-5.0, 0.0, 1e-6), -10.0);
  // No contact and nothing to do (a plate's shear servo to zero force, the plate clear of
  // the grains): the wall stays.
  EXPECT_EQ(servo.velocity(0.0, 0.0, 1e-6), 0.0);
  EXPECT_EQ(servo.velocity(-0.0, 0.0, 1e-6), 0.0);
}

TEST(ShearBox, side_walls_stay_on_their_hinges_at_the_angle_of_the_top_displacement) {
  SimulationSettings settings;
  settings.timestep = 1e-6;
  Simulation sim(settings, shear_box_cell({0.07, 0.03, 0.005}, 0.015));
  ShearBox box = add_shear_box_walls(sim, {0.07, 0.03, 0.005}, 0.15, 1.0);
  // One grain far from every wall, so the engine has something to step.
  ParticleSpec p;
  p.position = {0.035, 0.0025, 0.015};
  p.radius = 1e-3;
  sim.add_particle(p);
  for (int k = 0; k < 2000; ++k) {
    drive_top_plate(sim, box, 1.5, k < 1000 ? 0.3 : -0.3);  // shear while the height changes
    sim.step(1);
  }
  const double u = box.top_displacement(sim), h = box.height(sim);
  EXPECT_NEAR(u, 2000 * 1.5e-6, 1e-12);
  EXPECT_NEAR(h, 0.03, 1e-12);
  EXPECT_NEAR(box.shear_strain(sim), 0.1, 1e-9);
  // Each side wall: through its hinge, perpendicular to the direction (u, 0, H).
  const Vec3 along = Vec3(u, 0, h).normalized();
  for (std::size_t w : {box.left, box.right}) {
    EXPECT_NEAR(sim.wall(w).normal.dot(along), 0.0, 1e-9) << w;
    EXPECT_NEAR((sim.wall(w).point - sim.wall(w).hinge).norm(), 0.0, 1e-12);
  }
  EXPECT_GT(sim.wall(box.left).normal.x(), 0.9);
  EXPECT_LT(sim.wall(box.right).normal.x(), -0.9);
  EXPECT_NEAR(sim.wall(box.left).point.x(), 0.0, 1e-15);
  EXPECT_NEAR(sim.wall(box.right).point.x(), 0.07, 1e-15);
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

TEST(Generation, the_next_pass_is_aimed_off_by_the_consolidation_miss) {
  // Pass 1 aimed at e0 0.95 and consolidated to 0.93: pass 2 aims at 0.97 (the same
  // compression assumed).
  EXPECT_NEAR(next_generation_target(0.95, 0.95, 0.93, 0.0, 0.0, 1), 0.97, 1e-12);
  // Pass 2 aimed at 0.97 and reached 0.945: the compression grew with the target, the secant
  // through both passes (slope 0.75) says 0.97 + 0.005 / 0.75.
  EXPECT_NEAR(next_generation_target(0.95, 0.97, 0.945, 0.95, 0.93, 2), 0.97 + 0.005 / 0.75, 1e-12);
  // A secant far from 1 (noise of two close passes) is held within [0.3, 1.5].
  EXPECT_NEAR(next_generation_target(0.95, 0.951, 0.94, 0.95, 0.93, 2), 0.951 + 0.01 / 1.5, 1e-12);
  // Too dense: aim denser.
  EXPECT_LT(next_generation_target(0.70, 0.70, 0.71, 0.0, 0.0, 1), 0.70);
}
