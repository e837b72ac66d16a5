#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/huge_pages.h"
#include "engine/vec.h"

namespace shearlab::engine {

// What a caller gives to create one sphere. SI units.
struct ParticleSpec {
  Vec3 position = Vec3::Zero();
  double radius = 0.0;
  double density = 2650.0;
  double rolling_friction = 0.0;  // mu_r of this particle (paper eq. 3 or a constant)
  double sphericity = 1.0;        // true sphericity S, kept for the record and analysis
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  std::int64_t id = -1;  // caller's label; -1 = the index
};

// The three constants of a particle that the pair loop reads for both bodies of every
// contact, side by side: a particle met by index then costs one cache line for them instead
// of one in each of three arrays (past the caches: 1.4 % faster at 135,000 particles,
// docs/performance.md, thirteenth round). A copy of radius, mass and rolling_friction, kept
// in step by Particles::sync_pair_body wherever those change.
struct alignas(32) PairBody {
  double radius = 0.0;
  double mass = 0.0;
  double rolling_friction = 0.0;
};

// Spheres in structure-of-arrays storage. Indices are stable: the engine never
// reorders particles, so index i is the same sphere for the whole run. The arrays the
// step reads go on huge pages once they are that large (engine/huge_pages.h).
struct Particles {
  HugePageVector<Vec3> position;          // m; unwrapped between neighbour rebuilds
  HugePageVector<Vec3> velocity;          // m/s (at the half step of the leapfrog scheme)
  HugePageVector<Vec3> angular_velocity;  // rad/s
  HugePageVector<Vec3> rotation;          // accumulated rotation vector sum(omega dt), rad
  HugePageVector<Vec3> force;             // N, total of the last step (contacts + body + damping excluded)
  HugePageVector<Vec3> torque;            // N m, contacts of the last step
  HugePageVector<double> radius;          // m
  std::vector<double> density;         // kg/m^3, true (unscaled) density
  HugePageVector<double> mass;            // kg, includes density scaling
  HugePageVector<double> inv_mass;        // 1/kg
  HugePageVector<double> inv_inertia;     // 1/(kg m^2), I = 2/5 m R^2
  HugePageVector<double> rolling_friction;  // mu_r
  std::vector<double> sphericity;        // S
  std::vector<std::int64_t> id;
  HugePageVector<PairBody> pair_body;  // derived: radius, mass, rolling_friction (above)
  // The wall each particle is attached to (moved rigidly with it, its loads the wall's:
  // engine/attached_particles.h), -1 for a free particle. Empty while none is attached, so
  // a run without attached particles holds and stores nothing more.
  std::vector<std::int32_t> driver_wall;

  std::size_t size() const { return radius.size(); }
  void sync_pair_body(std::size_t i) { pair_body.at(i) = {radius[i], mass[i], rolling_friction[i]}; }
  // Gives back what push_back's doubling left unused (up to as much again as is used)
  // once that is more than an eighth, so that a specimen added one particle at a time
  // holds what it uses.
  void shrink_to_fit() {
    if (position.capacity() <= size() + size() / 8) return;
    auto fit = [](auto&... v) { (v.shrink_to_fit(), ...); };
    fit(position, velocity, angular_velocity, rotation, force, torque, radius, density, mass, inv_mass, inv_inertia,
        rolling_friction, sphericity, id, driver_wall, pair_body);
  }
  void sync_pair_body() {
    pair_body.resize(size());
    for (std::size_t i = 0; i < size(); ++i) sync_pair_body(i);
  }
  bool attached(std::size_t i) const { return !driver_wall.empty() && driver_wall[i] >= 0; }
  bool empty() const { return radius.empty(); }
};

}  // namespace shearlab::engine
