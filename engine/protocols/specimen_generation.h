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
//
// Two ways to grow (docs/apparatus.md, Generation):
// - automatic (the default): the radii grow under a stress servo in the fixed box (the
//   specimen's height) with the material's friction until the packing carries the
//   generation pressure; then the friction is lowered step by step, the servo keeping
//   the pressure, so the skeleton densifies, until the radii reach their sampled sizes:
//   the box then holds exactly e0, as a jammed, stressed packing.
// - a given generation friction: the radii grow on a fixed schedule to their sampled
//   sizes (a loose target stays an unjammed "gas" until consolidation locks it).
struct GrowthSettings {
  double initial_radius_factor = 0.6;  // radii start at this fraction of their final size
  int increments = 40;                 // fixed schedule: growth steps to the final radii
  int relax_steps = 200;               // fixed schedule: cycles after each growth step
  double settle_ratio = 1e-2;          // equilibrium: unbalanced-force ratio below this
  int settle_max_steps = 40000;
  // Automatic growth.
  double pressure_fraction = 0.5;       // generation pressure = this x sigma_z0 (mean stress)
  double pressure_tolerance = 0.05;     // |p / p_gen - 1| below this counts as reached
  int servo_interval = 20;              // steps between radius updates
  double max_growth_per_update = 1e-3;  // largest relative radius change per update
  double servo_gain = 0.5;              // fraction of the pressure error closed per update
  double friction_step = 0.7;           // first friction reduction: mu <- 0.7 mu
  double radius_tolerance = 1e-3;       // radii within this of their size: e0 reached (de ~ 0.005)
  int level_max_steps = 20000;          // at most this long at one friction before lowering it
  // e0 is the void ratio after K0 consolidation: a specimen that consolidates further than
  // this from it is generated again, aimed looser (or denser) by the miss.
  double e0_tolerance = 0.005;
  int max_generation_passes = 3;
  // A consolidated e0 within this of the target is accepted when no further pass can do
  // better (the last pass done, or the next one's target out of the grains' reach).
  double e0_acceptance = 0.05;
};

// The generation target of the next pass, from the passes so far (aimed, reached after
// consolidation): the first correction assumes the same compression, later ones follow
// the secant through the last two passes (its slope kept within [0.3, 1.5]).
double next_generation_target(double e0, double aimed, double reached, double aimed_before,
                              double reached_before, int passes_done);

// Places spheres of the given radii without overlap, uniformly in the box [lo, hi]
// (periodic along y: overlaps are checked through that boundary), reproducibly from a
// seed. Throws RuntimeError if a sphere finds no room after many tries.
std::vector<Vec3> place_without_overlap(const std::vector<double>& radii, const Vec3& lo,
                                        const Vec3& hi, bool periodic_x, bool periodic_y,
                                        bool periodic_z, std::uint64_t seed);

// Radius factor after growth increment k of n (linear in the radius).
inline double growth_factor(const GrowthSettings& g, int k) {
  return g.initial_radius_factor +
         (1.0 - g.initial_radius_factor) * static_cast<double>(k) / g.increments;
}

// Void ratio of the box when the radii are `factor` times their final size, the final
// ones filling it at e0: V / (f^3 V_s) - 1.
inline double void_ratio_at_radius_factor(double e0, double factor) {
  return (1.0 + e0) / (factor * factor * factor) - 1.0;
}

// Mean stress of the contacts in `volume` (Love-Weber trace / 3, walls included) and its
// rate with a common relative radius growth, dp/d(ln R) = (1/3V) sum_c kn |l|^2 (each
// overlap grows by |l| dlnR; the affine upper bound: the packing relaxes some of it).
struct GrowthResponse {
  double pressure = 0;   // [Pa]
  double stiffness = 0;  // [Pa] per unit relative growth
};
GrowthResponse growth_response(const Simulation& sim, double volume);

// Relative radius change for one servo update toward the pressure target: a fraction
// `gain` of the error over the stiffness, at most `max_step` either way (full speed
// while nothing touches).
inline double growth_step(const GrowthResponse& r, double target, double gain, double max_step) {
  if (!(r.stiffness > 0)) return max_step;
  const double step = gain * (target - r.pressure) / r.stiffness;
  return step < -max_step ? -max_step : (step > max_step ? max_step : step);
}

// Mean unbalanced force over the particles divided by the mean normal contact force:
// the usual equilibrium measure; 0 without contacts.
double unbalanced_force_ratio(const Simulation& sim);

}  // namespace shearlab::engine
