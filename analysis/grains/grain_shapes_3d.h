#pragma once
// Synthetic 3D grains for the S = f(S_P) correlation: ellipsoids and random convex
// polyhedra, their true (Wadell) sphericity, and the perimeter sphericity of their
// orthographic projections (docs/grains.md, "Correlation").
#include <array>
#include <vector>

#include "analysis/grains/polygon.h"

namespace shearlab::grains {

using Vec3 = std::array<double, 3>;

// Wadell's true sphericity: surface of the sphere of equal volume / surface.
double wadell_sphericity(double volume, double surface);

struct Ellipsoid {
  double a = 1, b = 1, c = 1;  // semi-axes, any order
};
double volume(const Ellipsoid& e);
double surface_area(const Ellipsoid& e);  // exact, by Legendre's elliptic integrals
// The perimeter sphericity of the ellipse the ellipsoid casts along unit `direction`
// (given in the ellipsoid's own axes).
double projected_perimeter_sphericity(const Ellipsoid& e, const Vec3& direction);

struct ConvexPolyhedron {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;  // outward (counter-clockwise seen from outside)
};
// Convex hull of points in general position (incremental; meant for tens of points).
ConvexPolyhedron convex_hull_3d(const std::vector<Vec3>& points);
double volume(const ConvexPolyhedron& p);
double surface_area(const ConvexPolyhedron& p);
// The shadow along `direction` is the 2D hull of the projected vertices.
Polygon projection(const ConvexPolyhedron& p, const Vec3& direction);
double projected_perimeter_sphericity(const ConvexPolyhedron& p, const Vec3& direction);

}  // namespace shearlab::grains
