#pragma once
// Plates roughened with glued grains (docs/apparatus.md, Critical state): a flat plate,
// even with mu = 1, lets the grain layer against it slide over the next, and that band
// keeps loosening; grains fixed to the plate make the specimen's first layer interlock.
// Each plate carries one layer of equal spheres on a square lattice, their centres just
// behind the plate's plane (half embedded: the plate's own contact never sees them), moved
// rigidly with the plate (engine/attached_particles.h).
#include <cstddef>
#include <string>
#include <vector>

#include "engine/apparatus/simple_shear_box.h"

namespace shearlab::engine {

// Where the grains of one plate sit, relative to the plate's centre on its plane (x along
// the box's length, y across its periodic thickness); the same pattern on both plates.
struct PlateGrainLayout {
  double radius = 0;         // m, of every glued grain
  double embedding = 0;      // m, how far each centre lies behind the plane
  std::vector<double> x, y;  // m, one row along x, one along y: the lattice is x * y
  std::size_t count() const { return x.size() * y.size(); }
  // Volume of one grain in front of its plane (the part inside the box), m^3.
  double protruding_volume() const;
  // How far a grain reaches into the box from its plane, m.
  double protrusion() const { return radius - embedding; }
};

// Pitch of the lattice, in glued-grain diameters. 1.5 leaves gaps of half a diameter: a
// specimen grain of up to 1.75 times the glued size drops between four glued grains onto
// the plate, so the first layer is locked in the lattice rather than riding over it
// (measured, docs/apparatus.md: at 1.0 and 1.2 the band next to the plate keeps loosening or
// the stress ratio stays noisy). The glued grains never touch each other. Their centres lie
// 1 % of a radius behind the plane.
constexpr double kPlateGrainPitch = 1.5;
constexpr double kPlateGrainEmbedding = 0.01;

// Clearance between a side wall and the nearest glued grain's centre, in glued-grain radii.
// Glued grains in the acute corners lock the specimen's grains there, and as the corner closes
// they are crushed against the side wall, which then takes a growing share of the load
// (measured at 1.5 radii: the bottom plate's sigma_z up to 3 x the top's by gamma 0.5, the top's
// stress ratio falling to 0.12; docs/apparatus.md). At 6 radii (3 d50) the corners stay flat
// plate, where the grains slide out. A corner grain at x0 is x0 cos(theta) from a side wall
// tilted by theta: clear of it at any tilt a test reaches.
constexpr double kPlateGrainSideClearance = 6.0;

// The lattice for a box: rows along the length kept kPlateGrainSideClearance radii from the
// side walls, centred; across the periodic thickness the pitch is stretched so that a whole
// number of grains fits (at least one).
PlateGrainLayout plate_grain_layout(const ShearBoxGeometry& g, double radius,
                                    const std::string& source);

// Adds the grains of both plates to the simulation (bottom plate first, then top, each row by
// row along x), attached to their plates; returns the index of the first one. Properties as
// `grain`'s (density, rolling friction, sphericity); its position and radius are ignored.
std::size_t add_plate_grains(Simulation& sim, const ShearBox& box, const PlateGrainLayout& layout,
                             const ParticleSpec& grain);

}  // namespace shearlab::engine
