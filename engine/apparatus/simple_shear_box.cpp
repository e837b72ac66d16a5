#include "engine/apparatus/simple_shear_box.h"

#include <cmath>

namespace shearlab::engine {

PeriodicCell shear_box_cell(const ShearBoxGeometry& g, double margin) {
  PeriodicCell cell;
  // Only y is periodic; x and z bounds just frame the region for the neighbour grid.
  cell.lo = {-margin, 0.0, -margin};
  cell.hi = {g.length + margin, g.thickness, g.height + margin};
  cell.periodic = {false, true, false};
  return cell;
}

ShearBox add_shear_box_walls(Simulation& sim, const ShearBoxGeometry& g, double side_wall_friction,
                             double plate_friction) {
  auto plane = [](const char* name, Vec3 point, Vec3 normal, Vec3 axis_u, double mu) {
    Wall w;
    w.name = name;
    w.point = point;
    w.hinge = point;
    w.normal = normal;
    w.axis_u = axis_u;
    w.friction = mu;
    w.rolling_friction = -1.0;  // Table 2: the contacting particle's mu_r
    return w;
  };
  ShearBox box;
  box.length = g.length;
  box.thickness = g.thickness;
  box.bottom = sim.add_wall(plane("bottom", {0.5 * g.length, 0, 0}, Vec3::UnitZ(), Vec3::UnitX(), plate_friction));
  box.top = sim.add_wall(plane("top", {0.5 * g.length, 0, g.height}, -Vec3::UnitZ(), Vec3::UnitX(), plate_friction));
  // Side walls: the point on the plane is the hinge (bottom corner), so rotation keeps it.
  box.left = sim.add_wall(plane("left", {0, 0, 0}, Vec3::UnitX(), Vec3::UnitZ(), side_wall_friction));
  box.right = sim.add_wall(plane("right", {g.length, 0, 0}, -Vec3::UnitX(), Vec3::UnitZ(), side_wall_friction));
  box.top_x0 = sim.wall(box.top).point.x();
  return box;
}

PlateStresses plate_stresses(const Simulation& sim, const ShearBox& box) {
  const Vec3& ft = sim.wall_load(box.top).force;     // of the particles on the top plate
  const Vec3& fb = sim.wall_load(box.bottom).force;  // and on the bottom plate
  const double a = box.area();
  PlateStresses s;
  s.sigma_top = ft.z() / a;      // particles push the top plate up
  s.sigma_bottom = -fb.z() / a;  // and the bottom plate down
  s.tau_top = -ft.x() / a;       // the top drags the specimen along +x: reaction on it is -x
  s.tau_bottom = fb.x() / a;     // the bottom holds the specimen back: it is pushed along +x
  return s;
}

void drive_top_plate(Simulation& sim, const ShearBox& box, double vx, double vz) {
  const double dt = sim.timestep();
  sim.set_wall_velocity(box.top, {vx, 0.0, vz});
  const double u_next = box.top_displacement(sim) + vx * dt;
  const double h_next = box.height(sim) + vz * dt;
  const double theta_target = std::atan2(u_next, h_next);  // from vertical toward +x
  // A rotation by +theta about +y takes +z to (sin, 0, cos): the walls' direction.
  const Vec3& nl = sim.wall(box.left).normal;   // (cos, 0, -sin)
  const Vec3& nr = sim.wall(box.right).normal;  // (-cos, 0, sin)
  const double theta_left = std::atan2(-nl.z(), nl.x());
  const double theta_right = std::atan2(nr.z(), -nr.x());
  sim.set_wall_angular_velocity(box.left, {0.0, (theta_target - theta_left) / dt, 0.0}, sim.wall(box.left).hinge);
  sim.set_wall_angular_velocity(box.right, {0.0, (theta_target - theta_right) / dt, 0.0},
                                sim.wall(box.right).hinge);
}

double wall_contact_stiffness(const Simulation& sim, std::size_t wall, double radius) {
  return static_cast<double>(sim.wall_load(wall).contacts) *
         normal_stiffness_ball_wall(sim.settings().contact.e_star, radius);
}

}  // namespace shearlab::engine
