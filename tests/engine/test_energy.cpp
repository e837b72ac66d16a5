// Energy balance: work in = change of kinetic + elastic energy + everything dissipated.
#include <gtest/gtest.h>

#include <cmath>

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
