#pragma once
#include <cstddef>

#include "engine/simulation.h"

namespace shearlab::engine {

// The simple shear box of the paper (Fig. 6): a bottom plate (fixed in shear; consolidation
// lets it slide to release its shear stress), a top plate (servo-controlled vertically,
// driven or servo-controlled horizontally) and two side walls hinged at the bottom corners
// that turn with the top's displacement, in a cell periodic along y. All four walls are
// unbounded planes parallel to y.
struct ShearBoxGeometry {
  double length = 0.070;     // x [m]
  double height = 0.030;     // z [m], initial
  double thickness = 0.005;  // y [m], periodic
};

struct ShearBox {
  std::size_t bottom = 0, top = 0, left = 0, right = 0;  // wall indices in the Simulation
  double length = 0, thickness = 0;
  double top_x0 = 0;  // top plate x when the walls were built: u counts from here

  double area() const { return length * thickness; }
  double height(const Simulation& sim) const { return sim.wall(top).point.z() - sim.wall(bottom).point.z(); }
  double top_displacement(const Simulation& sim) const { return sim.wall(top).point.x() - top_x0; }
  double volume(const Simulation& sim) const { return area() * height(sim); }  // parallelogram
  double shear_strain(const Simulation& sim) const { return top_displacement(sim) / height(sim); }
};

// The periodic cell (y only) and the four walls with their frictions (Table 2).
PeriodicCell shear_box_cell(const ShearBoxGeometry& g, double margin);
ShearBox add_shear_box_walls(Simulation& sim, const ShearBoxGeometry& g, double side_wall_friction,
                             double plate_friction);

// Stresses on the plates from the walls' loads [Pa]: tau positive along +x on the
// specimen's top (the direction the top moves), sigma compression positive.
struct PlateStresses {
  double tau_top = 0, tau_bottom = 0, sigma_top = 0, sigma_bottom = 0;
};
PlateStresses plate_stresses(const Simulation& sim, const ShearBox& box);

// Moves the top plate at (vx, vz) for the next step and turns the side walls so that,
// after it, they still pass through their hinges with tan(angle) = u / H.
void drive_top_plate(Simulation& sim, const ShearBox& box, double vx, double vz);

// Sum of the normal stiffnesses of the contacts on a wall, estimated as the number of
// touching particles times pi R E* at the given radius (no allocation in the step loop).
double wall_contact_stiffness(const Simulation& sim, std::size_t wall, double radius);

}  // namespace shearlab::engine
