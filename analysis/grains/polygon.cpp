#include "analysis/grains/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace shearlab::grains {

namespace {
double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
double distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
}  // namespace

double polygon_area(const Polygon& p) {
  double s = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Point2& a = p[i];
    const Point2& b = p[(i + 1) % n];
    s += a.x * b.y - b.x * a.y;
  }
  return std::abs(s) / 2;
}

double polygon_perimeter(const Polygon& p) {
  double s = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) s += distance(p[i], p[(i + 1) % n]);
  return s;
}

Point2 polygon_centroid(const Polygon& p) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Point2& u = p[i];
    const Point2& v = p[(i + 1) % n];
    const double w = u.x * v.y - v.x * u.y;
    a += w;
    cx += (u.x + v.x) * w;
    cy += (u.y + v.y) * w;
  }
  if (a == 0) return p.empty() ? Point2{} : p.front();
  return {cx / (3 * a), cy / (3 * a)};
}

Polygon convex_hull(Polygon pts) {
  std::sort(pts.begin(), pts.end(), [](const Point2& a, const Point2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; }),
            pts.end());
  if (pts.size() < 3) return pts;
  Polygon h(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {  // lower hull
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

Feret feret_diameters(const Polygon& hull) {
  const std::size_t n = hull.size();
  if (n == 0) return {};
  if (n == 1) return {0, 0};
  if (n == 2) return {0, distance(hull[0], hull[1])};
  Feret f{std::numeric_limits<double>::infinity(), 0};
  std::size_t j = 1;  // the vertex antipodal to edge (i, i+1)
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % n];
    while (cross(a, b, hull[(j + 1) % n]) > cross(a, b, hull[j])) j = (j + 1) % n;
    const double len = distance(a, b);
    f.min = std::min(f.min, cross(a, b, hull[j]) / len);
    f.max = std::max({f.max, distance(a, hull[j]), distance(b, hull[j])});
  }
  return f;
}

double perimeter_sphericity(double area, double perimeter) {
  return 2.0 * std::sqrt(std::numbers::pi * area) / perimeter;
}

double ellipse_perimeter(double a, double b) {
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  return std::numbers::pi * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
}

}  // namespace shearlab::grains
