#pragma once
// Particles attached to a wall: grains glued to a plate to make it rough, as DEM simple
// shear boxes commonly do. An attached particle is part of its wall, not of the specimen:
// it is not integrated from its forces (the integrator skips it); each step it takes its
// wall's velocity, moves rigidly with it, and the contact forces and torques it receives
// are added to the wall's load, so whatever reads the wall (servos, plate stresses, the
// boundary work) sees the glued grains as the plate's surface.
//
// Kept apart from the force loop and the integrator: a run without attached particles
// calls none of this and takes exactly the path (and gives exactly the bits) it always did.
// Particles::driver_wall says which particles are attached; the Simulation keeps their
// indices in ascending order, which fixes the order of every sum below.
#include <cstdint>
#include <vector>

#include "engine/contacts.h"
#include "engine/particles.h"
#include "engine/walls.h"

namespace shearlab::engine {

// Before the forces of a step: each attached particle takes its wall's velocity at its
// centre and the wall's spin (the contact law then sees the plate's motion).
void prescribe_attached_velocities(Particles& p, const std::vector<std::uint32_t>& attached,
                                   const std::vector<Wall>& walls);

// After the integration (p.force / p.torque hold this step's contact sums, pairs and walls),
// before the walls move: adds each attached particle's force, and its torque moved to the
// wall's hinge, to its wall's load; counts its touching pairs as the wall's contacts (a pair
// of two particles on the same wall is inside the wall and counts for neither). Returns the
// work the walls did on the rest through their attached particles this step [J]:
// -(F . v + T . omega) dt per attached particle, the power of the opposite loads it puts on
// what touches it (as compute_wall_forces counts a wall's own contacts).
double load_walls_from_attached(const Particles& p, const std::vector<std::uint32_t>& attached,
                                const std::vector<Wall>& walls, const PairList& pairs,
                                std::vector<WallLoad>& loads, double dt);

// Moves each attached particle with its wall's rigid motion over dt (translation, then the
// rotation about the moved hinge, as move_wall; called before the walls move) and turns its
// accumulated rotation with the wall's spin. Returns the largest distance of an attached
// particle from its `reference` position (the neighbour list's staleness test needs it),
// and the largest step of one less the cell's affine shear over the step (step_shear about
// z0; the pairs' approach bound, NeighborList::close_in).
struct CarriedMotion {
  double max_displacement = 0.0;   // m, from the reference
  double max_step_nonaffine = 0.0;  // m, this step
};
CarriedMotion carry_attached_particles(Particles& p, const std::vector<std::uint32_t>& attached,
                                       const std::vector<Wall>& walls, double dt,
                                       const HugePageVector<Vec3>& reference, double step_shear, double z0);

}  // namespace shearlab::engine
