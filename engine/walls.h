#pragma once
// Finite planar walls: a rectangle (or an unbounded plane) with its own sliding friction
// and rolling-friction rule, that can translate and rotate about a hinge axis. Walls are
// one-sided: particles live on the side the normal points to.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/vec.h"

namespace shearlab::engine {

struct Wall {
  std::string name;
  Vec3 point = Vec3::Zero();            // centre of the rectangle, on the plane
  Vec3 normal = Vec3::UnitZ();          // unit, towards the particles
  Vec3 axis_u = Vec3::UnitX();          // unit, in the plane: first side of the rectangle
  double half_u = std::numeric_limits<double>::infinity();  // half extents along axis_u
  double half_v = std::numeric_limits<double>::infinity();  // and along normal x axis_u
  double friction = 0.5;                // sliding friction mu of ball-wall contacts
  double rolling_friction = -1.0;       // < 0: the contacting particle's mu_r (paper Table 2)
  Vec3 velocity = Vec3::Zero();         // m/s, of the hinge point (the wall translates rigidly)
  Vec3 angular_velocity = Vec3::Zero(); // rad/s, rotation about `hinge`
  Vec3 hinge = Vec3::Zero();            // a point on the rotation axis; moves with `velocity`

  Vec3 axis_v() const { return normal.cross(axis_u); }
  // Velocity of the wall material at point p.
  Vec3 velocity_at(const Vec3& p) const { return velocity + angular_velocity.cross(p - hinge); }
};

// Where a sphere centred at x meets a finite wall: the nearest point of the rectangle
// (on its face when x projects inside it, else on its nearest edge or corner), the unit
// normal from the centre towards that point, and the distance to it. in_front is false
// for a centre on or behind the plane (walls are one-sided).
struct WallGap {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  double gap = 0.0;
  bool in_front = false;
};
WallGap wall_gap(const Wall& w, const Vec3& x);

// What the walls felt in the last step.
struct WallLoad {
  Vec3 force = Vec3::Zero();   // N, total force of the particles on the wall
  Vec3 torque = Vec3::Zero();  // N m, about the wall's hinge
  std::size_t contacts = 0;    // touching particles
};

// Rigid motion of a wall over dt: translate, then rotate about the (moved) hinge.
void move_wall(Wall& w, double dt);

// Throws InputError if the wall is malformed.
void validate_wall(const Wall& w, const std::string& source);

}  // namespace shearlab::engine
