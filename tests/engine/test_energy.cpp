// Energy balance: work in = change of kinetic + elastic energy + everything dissipated.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "tests/engine/dense_packing.h"

using namespace shearlab::engine;

namespace {

double imbalance(const EnergyReport& e0, const EnergyReport& e1) {
  const double stored = (e1.kinetic + e1.elastic) - (e0.kinetic + e0.elastic);
  const double dissipated = e1.dissipated() - e0.dissipated();
  const double work = e1.work_in() - e0.work_in();
  return (work - stored - dissipated) / work;
}

}  // namespace

TEST(EnergyBalance, closes_within_one_percent_over_a_dense_shear_run) {
  Simulation sim = test::dense_periodic_packing(500, 0.62, 1);
  test::start_simple_shear(sim, 10.0);
  const EnergyReport e0 = sim.energy();
  sim.step(6000);
  const EnergyReport e1 = sim.energy();
  ASSERT_GT(sim.contact_count(), 1000u);  // dense: several contacts per particle
  const double work = e1.work_in() - e0.work_in();
  ASSERT_GT(work, 0.0);
  // Friction, rolling and dashpot dissipation all take part.
  EXPECT_GT(e1.ledger.friction_dissipated, 0.0);
  EXPECT_GT(e1.ledger.rolling_dissipated, 0.0);
  EXPECT_GT(e1.ledger.dashpot_dissipated, 0.0);
  EXPECT_LT(std::abs(imbalance(e0, e1)), 0.01) << "work " << work;  // 1 % (issue 3)
}

TEST(EnergyBalance, closes_with_gravity_local_damping_and_a_moving_wall) {
  // Spheres settle under gravity on a floor while a side wall pushes in.
  SimulationSettings s = test::bench_like_settings(1);
  s.gravity = Vec3(0, 0, -9.81);
  s.local_damping = 0.3;
  s.timestep = 2.5e-7;  // about tc / 50: the balance is only as good as the integration
  PeriodicCell cell;
  cell.hi = Vec3(0.02, 0.01, 0.05);
  cell.periodic = {false, true, false};
  Simulation sim(s, cell);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int iz = 0; iz < 3; ++iz)
    for (int iy = 0; iy < 4; ++iy)
      for (int ix = 0; ix < 8; ++ix)
        sim.add_particle({.position = Vec3(1.05e-3 + 2.2e-3 * ix + 1e-4 * u(rng), 1.25e-3 + 2.5e-3 * iy,
                                           1.0e-3 + 2.0e-3 * iz),
                          .radius = 0.9e-3 + 0.05e-3 * u(rng), .rolling_friction = 0.1});
  Wall floor;
  floor.normal = Vec3::UnitZ();
  floor.friction = 0.5;
  sim.add_wall(floor);
  Wall left;
  left.point = Vec3(0, 0.005, 0.025);
  left.normal = Vec3::UnitX();
  left.axis_u = Vec3::UnitY();
  left.friction = 0.2;
  sim.add_wall(left);
  Wall right = left;
  right.point = Vec3(0.02, 0.005, 0.025);
  right.normal = -Vec3::UnitX();
  sim.add_wall(right);
  sim.step(10000);  // falling and settling
  const EnergyReport e0 = sim.energy();
  sim.set_wall_velocity(1, Vec3(0.05, 0, 0));
  sim.step(30000);
  const EnergyReport e1 = sim.energy();
  EXPECT_GT(e1.ledger.boundary_work - e0.ledger.boundary_work, 0.0);
  EXPECT_GT(e1.ledger.damping_dissipated - e0.ledger.damping_dissipated, 0.0);
  EXPECT_LT(std::abs(imbalance(e0, e1)), 0.01)  // 1 %
      << "kin " << e0.kinetic << " -> " << e1.kinetic << ", el " << e0.elastic << " -> " << e1.elastic
      << ", bnd " << e1.ledger.boundary_work - e0.ledger.boundary_work << ", body "
      << e1.ledger.body_work - e0.ledger.body_work << ", damp "
      << e1.ledger.damping_dissipated - e0.ledger.damping_dissipated << ", fric "
      << e1.ledger.friction_dissipated - e0.ledger.friction_dissipated << ", roll "
      << e1.ledger.rolling_dissipated - e0.ledger.rolling_dissipated << ", dash "
      << e1.ledger.dashpot_dissipated - e0.ledger.dashpot_dissipated;
}

// Density scaling slows the motion down (a larger mass to move): the weight stays that of
// the true density, or the floor under a settled sphere would carry S times its weight.
TEST(DensityScaling, leaves_the_weight_that_of_the_true_density) {
  const double r = 1e-3, g = 9.81, rho = 2650.0, scaling = 100.0;
  SimulationSettings s = test::plain_linear_settings(1e5);
  s.gravity = Vec3(0, 0, -g);
  s.density_scaling = scaling;
  s.local_damping = 0.7;  // settles within the run
  Simulation sim(s, PeriodicCell{});
  sim.add_particle({.position = Vec3(0, 0, 1.01 * r), .radius = r, .density = rho});  // falls 10 um
  Wall floor;
  floor.normal = Vec3::UnitZ();
  sim.add_wall(floor);
  const double true_weight = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r * g;
  EXPECT_NEAR(sim.particles().mass[0] * g, scaling * true_weight, 1e-12 * true_weight);  // the inertia is scaled
  sim.step(40000);
  // Settled: the floor carries the true weight (0.1 %), and gravity's work is that weight
  // times the sphere's drop.
  EXPECT_NEAR(-sim.wall_load(0).force.z(), true_weight, 1e-3 * true_weight);
  const double drop = 1.01 * r - sim.particles().position[0].z();
  EXPECT_NEAR(sim.energy().ledger.body_work, true_weight * drop, 1e-3 * true_weight * std::abs(drop));
}

// Measurements before the first step see the contacts the particles start with; and
// evaluating them changes nothing that follows.
TEST(EvaluateContacts, shows_the_starting_contacts_and_leaves_the_run_bit_for_bit) {
  const double r = 1e-3, kn = 1e5, overlap = 1e-5;
  auto make = [&] {
    Simulation sim(test::plain_linear_settings(kn), PeriodicCell{});
    sim.add_particle({.position = Vec3(0, 0, 0), .radius = r, .velocity = Vec3(0.01, 0, 0)});
    sim.add_particle({.position = Vec3(2 * r - overlap, 0, 0), .radius = r});
    return sim;
  };
  Simulation a = make(), b = make();
  EXPECT_EQ(a.contact_count(), 0u);  // the lists are built by the first step
  a.evaluate_contacts();
  ASSERT_EQ(a.contact_count(), 1u);
  EXPECT_NEAR(a.energy().elastic, 0.5 * kn * overlap * overlap, 1e-9 * kn * overlap * overlap);
  EXPECT_EQ(a.energy().ledger.dashpot_dissipated, 0.0);
  EXPECT_EQ(a.particles().position[0], b.particles().position[0]);  // nothing moved
  a.step(500);
  b.step(500);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.particles().position[i], b.particles().position[i]) << i;
    EXPECT_EQ(a.particles().velocity[i], b.particles().velocity[i]) << i;
  }
  EXPECT_EQ(a.energy().elastic, b.energy().elastic);
}

// A step that went non-finite (here two spheres at one point: no contact normal) is a
// blow-up, not a result.
TEST(BlowUp, a_non_finite_state_stops_the_run) {
  Simulation sim(test::plain_linear_settings(1e5), PeriodicCell{});
  sim.add_particle({.position = Vec3(0, 0, 0), .radius = 1e-3});
  sim.add_particle({.position = Vec3(0, 0, 0), .radius = 1e-3});
  EXPECT_THROW(sim.step(10), shearlab::RuntimeError);
}

// Consolidating a periodic specimen rescales its box: the contacts the rescale strains
// store the box's work, which the ledger counts as boundary work.
TEST(EnergyBalance, closes_over_a_compression_by_rescaling_the_periodic_box) {
  Simulation sim = test::dense_periodic_packing(500, 0.62, 1);
  sim.step(200);
  const EnergyReport e0 = sim.energy();
  for (int k = 0; k < 300; ++k) {
    for (int a = 0; a < 3; ++a) sim.scale_box(a, 1.0 - 2e-5);
    sim.step(10);
  }
  const EnergyReport e1 = sim.energy();
  const double work = e1.ledger.boundary_work - e0.ledger.boundary_work;
  ASSERT_GT(work, 0.0);
  EXPECT_GT(e1.elastic, e0.elastic);
  EXPECT_LT(std::abs(imbalance(e0, e1)), 0.01)  // 1 %
      << "kin " << e0.kinetic << " -> " << e1.kinetic << ", el " << e0.elastic << " -> " << e1.elastic
      << ", bnd " << work << ", dissipated " << e1.dissipated() - e0.dissipated();
}
