#pragma once
// Random packings of spheres in a periodic cube, for tests, benchmarks and scenes.
#include <cstdint>
#include <vector>

#include "engine/particles.h"

namespace shearlab::engine {

class Simulation;

// Random sequential addition without overlap in the periodic cube [0, side)^3; diameters
// uniform in [d_min, d_max]; reproducible from `seed`. Gives up (throws RuntimeError) if
// the solid fraction asked for is too high for sequential addition (above ~0.35).
std::vector<ParticleSpec> random_periodic_gas(std::size_t n, double d_min, double d_max, double solid_fraction,
                                              double density, std::uint64_t seed, double& side);

// Shrinks a fully periodic box isotropically by `strain_per_step` each step until the
// solid fraction reaches `target`; then lets it settle for `settle_steps`. Velocities
// are zeroed at the end. Returns the steps taken.
std::uint64_t compress_periodic(Simulation& sim, double target, std::uint64_t settle_steps,
                                double strain_per_step = 1e-5);

double solid_fraction(const Simulation& sim);

// n x n x n periodic copies of a packing in the box [lo, lo + length): each particle is
// first wrapped into the box, then shifted by whole box lengths. The same local structure
// everywhere, n^3 times the particles, in a box n times as long each way.
std::vector<ParticleSpec> periodic_tiling(const std::vector<ParticleSpec>& specs, const Vec3& lo, const Vec3& length,
                                          int n);

}  // namespace shearlab::engine
