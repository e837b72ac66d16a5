#pragma once
#include <cstdint>
#include <vector>

#include "engine/simulation.h"

namespace shearlab::engine {

// Radius expansion (Ciantia et al. 2018, as the physics reference recalls it): particles
// are placed at random without overlap at a fraction of their radii, then all radii grow
// by a common factor, in steps separated by relaxation cycles, until they reach their
// sampled sizes (hence the target void ratio in the given volume); the specimen is then
// cycled to equilibrium. Friction may be reduced while the radii grow to reach dense states.
struct GrowthSettings {
  double initial_radius_factor = 0.6;  // radii start at this fraction of their final size
  int increments = 40;                 // growth steps from the initial to the final radii
  int relax_steps = 200;               // cycles after each growth step
  double settle_ratio = 1e-2;          // equilibrium: unbalanced-force ratio below this
  int settle_max_steps = 40000;
};

// Places spheres of the given radii without overlap, uniformly in the box [lo, hi]
// (periodic along y: overlaps are checked through that boundary), reproducibly from a
// seed. Throws RuntimeError if a sphere finds no room after many tries.
std::vector<Vec3> place_without_overlap(const std::vector<double>& radii, const Vec3& lo, const Vec3& hi,
                                        bool periodic_x, bool periodic_y, bool periodic_z, std::uint64_t seed);

// Radius factor after growth increment k of n (linear in the radius).
inline double growth_factor(const GrowthSettings& g, int k) {
  return g.initial_radius_factor + (1.0 - g.initial_radius_factor) * static_cast<double>(k) / g.increments;
}

// Mean unbalanced force over the particles divided by the mean normal contact force:
// the usual equilibrium measure; 0 without contacts.
double unbalanced_force_ratio(const Simulation& sim);

}  // namespace shearlab::engine
