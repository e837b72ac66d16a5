#pragma once
// Plane polygons and their measures: the geometry every grain measurement rests on.
#include <vector>

namespace shearlab::grains {

struct Point2 {
  double x = 0;
  double y = 0;
};

using Polygon = std::vector<Point2>;  // closed implicitly: the last vertex joins the first

double polygon_area(const Polygon& p);       // absolute shoelace area
double polygon_perimeter(const Polygon& p);  // sum of edge lengths
Point2 polygon_centroid(const Polygon& p);

// Convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
Polygon convex_hull(Polygon points);

struct Feret {
  double min = 0;  // minimum caliper width
  double max = 0;  // maximum caliper width (the diameter)
};

// Rotating calipers on a convex hull (counter-clockwise, as convex_hull returns it): the
// minimum width is attained with one caliper flush with a hull edge, the maximum at an
// antipodal vertex pair.
Feret feret_diameters(const Polygon& hull);

// Perimeter sphericity (Rorato et al. 2019, paper section 2.1): the perimeter of the circle
// of equal area divided by the perimeter.
double perimeter_sphericity(double area, double perimeter);

// Ramanujan's second approximation of an ellipse's perimeter (relative error below 1e-9
// for axis ratios above 0.1): the analytic reference for the ellipse tests.
double ellipse_perimeter(double a, double b);

}  // namespace shearlab::grains
