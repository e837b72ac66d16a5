#include "analysis/grains/grain_shapes_3d.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

namespace shearlab::grains {

namespace {
constexpr double kPi = std::numbers::pi;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// An orthonormal pair spanning the plane normal to unit n.
std::pair<Vec3, Vec3> plane_basis(const Vec3& n) {
  const Vec3 helper = std::abs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 u = cross(n, helper);
  const double lu = norm(u);
  u = {u[0] / lu, u[1] / lu, u[2] / lu};
  return {u, cross(n, u)};
}
}  // namespace

double wadell_sphericity(double v, double s) {
  return std::cbrt(kPi) * std::pow(6 * v, 2.0 / 3.0) / s;
}

double volume(const Ellipsoid& e) { return 4.0 / 3.0 * kPi * e.a * e.b * e.c; }

double surface_area(const Ellipsoid& e) {
  std::array<double, 3> s{e.a, e.b, e.c};
  std::sort(s.begin(), s.end(), std::greater<>());
  const double a = s[0], b = s[1], c = s[2];
  if (a - c < 1e-12 * a) return 4 * kPi * a * a;
  const double phi = std::acos(c / a);
  const double k2 = a * a * (b * b - c * c) / (b * b * (a * a - c * c));
  const double k = std::sqrt(std::min(1.0, k2));
  const double sp = std::sin(phi), cp = std::cos(phi);
  return 2 * kPi * c * c +
         2 * kPi * a * b / sp * (std::ellint_2(k, phi) * sp * sp + std::ellint_1(k, phi) * cp * cp);
}

double projected_perimeter_sphericity(const Ellipsoid& e, const Vec3& n) {
  // The shadow of {x : sum (x_k / a_k)^2 <= 1} on the plane (u, v) is the ellipse with
  // shape matrix Q = P diag(a^2) P^T; its semi-axes are the square roots of Q's eigenvalues.
  const auto [u, v] = plane_basis(n);
  const Vec3 a2{e.a * e.a, e.b * e.b, e.c * e.c};
  double quu = 0, quv = 0, qvv = 0;
  for (int k = 0; k < 3; ++k) {
    quu += a2[k] * u[k] * u[k];
    quv += a2[k] * u[k] * v[k];
    qvv += a2[k] * v[k] * v[k];
  }
  const double mean = (quu + qvv) / 2, diff = std::hypot((quu - qvv) / 2, quv);
  const double p = std::sqrt(mean + diff), q = std::sqrt(std::max(0.0, mean - diff));
  return perimeter_sphericity(kPi * p * q, ellipse_perimeter(p, q));
}

ConvexPolyhedron convex_hull_3d(const std::vector<Vec3>& pts) {
  if (pts.size() < 4) throw std::invalid_argument("convex_hull_3d: fewer than 4 points");
  // A first tetrahedron from points 0, 1, the farthest from their line, the farthest from
  // their plane.
  const int i0 = 0;
  int i1 = 1, i2 = -1, i3 = -1;
  double best = 0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const double d = norm(cross(sub(pts[k], pts[i0]), sub(pts[i1], pts[i0])));
    if (d > best) best = d, i2 = int(k);
  }
  best = 0;
  const Vec3 n0 = cross(sub(pts[i1], pts[i0]), sub(pts[i2], pts[i0]));
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const double d = std::abs(dot(n0, sub(pts[k], pts[i0])));
    if (d > best) best = d, i3 = int(k);
  }
  if (i2 < 0 || i3 < 0) throw std::invalid_argument("convex_hull_3d: degenerate points");
  ConvexPolyhedron h;
  h.vertices = pts;
  if (dot(n0, sub(pts[i3], pts[i0])) > 0) std::swap(i1, i2);  // i3 below face (i0, i1, i2)
  h.faces = {{i0, i1, i2}, {i0, i3, i1}, {i1, i3, i2}, {i2, i3, i0}};
  auto outside = [&](const std::array<int, 3>& f, const Vec3& p) {
    const Vec3 n = cross(sub(pts[f[1]], pts[f[0]]), sub(pts[f[2]], pts[f[0]]));
    return dot(n, sub(p, pts[f[0]])) > 1e-12 * norm(n);
  };
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (int(k) == i0 || int(k) == i1 || int(k) == i2 || int(k) == i3) continue;
    std::vector<std::array<int, 3>> kept;
    std::map<std::pair<int, int>, int> edges;  // directed edges of the visible faces
    for (const auto& f : h.faces) {
      if (outside(f, pts[k])) {
        for (int e = 0; e < 3; ++e) edges[{f[e], f[(e + 1) % 3]}] = 1;
      } else {
        kept.push_back(f);
      }
    }
    if (kept.size() == h.faces.size()) continue;  // inside
    for (const auto& [e, unused] : edges)         // horizon: an edge whose twin is not visible
      if (!edges.count({e.second, e.first})) kept.push_back({e.first, e.second, int(k)});
    h.faces = std::move(kept);
  }
  return h;
}

double volume(const ConvexPolyhedron& p) {
  double v = 0;
  for (const auto& f : p.faces)
    v += dot(p.vertices[f[0]], cross(p.vertices[f[1]], p.vertices[f[2]]));
  return v / 6;
}

double surface_area(const ConvexPolyhedron& p) {
  double s = 0;
  for (const auto& f : p.faces)
    s += norm(
        cross(sub(p.vertices[f[1]], p.vertices[f[0]]), sub(p.vertices[f[2]], p.vertices[f[0]])));
  return s / 2;
}

Polygon projection(const ConvexPolyhedron& p, const Vec3& n) {
  const auto [u, v] = plane_basis(n);
  Polygon pts;
  for (const auto& x : p.vertices) pts.push_back({dot(x, u), dot(x, v)});
  return convex_hull(pts);
}

double projected_perimeter_sphericity(const ConvexPolyhedron& p, const Vec3& n) {
  const Polygon shadow = projection(p, n);
  return perimeter_sphericity(polygon_area(shadow), polygon_perimeter(shadow));
}

}  // namespace shearlab::grains
