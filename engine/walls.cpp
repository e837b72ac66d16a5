#include "engine/walls.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace shearlab::engine {

WallGap wall_gap(const Wall& w, const Vec3& x) {
  WallGap g;
  const Vec3 rel = x - w.point;
  const double h = rel.dot(w.normal);
  const Vec3 axis_v = w.axis_v();
  const double u = rel.dot(w.axis_u), v = rel.dot(axis_v);
  g.in_front = h > 0.0;
  g.point = x - h * w.normal;
  g.normal = -w.normal;
  g.gap = h;
  if (std::abs(u) > w.half_u || std::abs(v) > w.half_v) {
    g.point += (std::clamp(u, -w.half_u, w.half_u) - u) * w.axis_u + (std::clamp(v, -w.half_v, w.half_v) - v) * axis_v;
    const Vec3 d = g.point - x;
    g.gap = d.norm();
    if (g.gap > 0.0) g.normal = d / g.gap;
  }
  return g;
}

void move_wall(Wall& w, double dt) {
  w.point += w.velocity * dt;
  w.hinge += w.velocity * dt;
  const double rate = w.angular_velocity.norm();
  if (rate == 0.0) return;
  const Eigen::AngleAxisd rot(rate * dt, w.angular_velocity / rate);
  const Eigen::Matrix3d r = rot.toRotationMatrix();
  w.point = w.hinge + r * (w.point - w.hinge);
  w.normal = (r * w.normal).normalized();
  w.axis_u = r * w.axis_u;
  // Keep the frame orthonormal against round-off.
  w.axis_u = (w.axis_u - w.axis_u.dot(w.normal) * w.normal).normalized();
}

void validate_wall(const Wall& w, const std::string& source) {
  if (!(std::abs(w.normal.norm() - 1.0) < 1e-9))
    throw InputError(source, "normal", "must be a unit vector");
  if (!(std::abs(w.axis_u.norm() - 1.0) < 1e-9) || std::abs(w.axis_u.dot(w.normal)) > 1e-9)
    throw InputError(source, "axis_u", "must be a unit vector in the wall's plane");
  if (!(w.half_u > 0.0) || !(w.half_v > 0.0))
    throw InputError(source, "half_u/half_v", "half extents must be > 0 (inf for unbounded)");
  if (!(w.friction >= 0.0) || !std::isfinite(w.friction))
    throw InputError(source, "friction", "must be in [0, inf)");
}

}  // namespace shearlab::engine
