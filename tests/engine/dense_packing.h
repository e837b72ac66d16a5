#pragma once
// A small dense periodic packing for the tests that need many contacts.
#include <algorithm>
#include <cmath>

#include "engine/packing.h"
#include "engine/simulation.h"

namespace shearlab::engine::test {

// Given stiffnesses kn and kn / 2, friction 0.5, no rolling resistance, no damping, one
// thread: the plainest contact law, for tests with analytic answers.
inline SimulationSettings plain_linear_settings(double kn) {
  SimulationSettings s;
  s.contact.stiffness_rule = StiffnessRule::given;
  s.contact.kn = kn;
  s.contact.ks = kn / 2;
  s.contact.friction = 0.5;
  s.contact.rolling_resistance = false;
  s.local_damping = 0.0;
  s.threads = 1;
  return s;
}

inline SimulationSettings bench_like_settings(int threads) {
  SimulationSettings s;
  s.contact.stiffness_rule = StiffnessRule::given;
  s.contact.kn = 5e5;
  s.contact.ks = 2.5e5;
  s.contact.friction = 0.5;
  s.contact.normal_damping_ratio = 0.1;
  s.contact.rolling_resistance = true;
  s.local_damping = 0.0;
  s.timestep = 3.3e-7;
  s.skin = 0.3e-3;
  s.threads = threads;
  return s;
}

// n spheres, d in [1, 2] mm, mu_r 0.1, compressed to solid fraction phi, at rest. In
// random order, or (layered) sorted by slabs of z, then y, then x, 2 mm thick: neighbours
// in space then sit near each other in the list, as in a spatially sorted input (the
// bench's order is of the same kind: slabs across z, cli/cmd_bench.cpp); the threaded tests
// want blocks owned whole and blocks shared in each thread's run.
inline Simulation dense_periodic_packing(std::size_t n, double phi, int threads, std::uint64_t seed = 7,
                                         bool layered = false) {
  double side = 0.0;
  auto specs = random_periodic_gas(n, 1e-3, 2e-3, 0.3, 2650, seed, side);
  if (layered) {
    const auto slab = [&](const ParticleSpec& p, int a) { return std::floor(p.position[a] / 2e-3); };
    std::stable_sort(specs.begin(), specs.end(), [&](const ParticleSpec& a, const ParticleSpec& b) {
      for (int ax = 2; ax >= 0; --ax)
        if (slab(a, ax) != slab(b, ax)) return slab(a, ax) < slab(b, ax);
      return false;
    });
  }
  SimulationSettings s = bench_like_settings(threads);
  s.local_damping = 0.7;  // compression only
  s.contact.friction = 0.2;
  PeriodicCell cell;
  cell.hi = Vec3::Constant(side);
  cell.periodic = {true, true, true};
  Simulation sim(s, cell);
  for (auto& p : specs) {
    p.rolling_friction = 0.1;
    sim.add_particle(p);
  }
  compress_periodic(sim, phi, 1000, 1e-4);
  s.local_damping = 0.0;
  s.contact.friction = 0.5;
  sim.set_local_damping(0.0);
  sim.set_contact_model(s.contact);
  return sim;
}

// Starts simple shear d(v_x)/dz = rate from the affine profile v_x = rate (z - L/2).
inline void start_simple_shear(Simulation& sim, double rate) {
  const double lz = sim.cell().length().z();
  for (std::size_t i = 0; i < sim.particle_count(); ++i)
    sim.set_velocity(i, Vec3(rate * (sim.particles().position[i].z() - sim.cell().lo.z() - 0.5 * lz), 0, 0));
  sim.set_shear_rate(rate);
}

// The dense packing sheared at 10 1/s for `steps` steps on `threads` threads.
inline Simulation sheared_dense_packing(std::size_t n, int threads, std::uint64_t steps) {
  Simulation sim = dense_periodic_packing(n, 0.58, threads);
  start_simple_shear(sim, 10.0);
  sim.step(steps);
  return sim;
}

}  // namespace shearlab::engine::test
