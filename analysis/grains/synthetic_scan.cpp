#include "analysis/grains/synthetic_scan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"

namespace shearlab::grains {

namespace {
constexpr double kPi = std::numbers::pi;

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

Polygon scaled_about_centroid(Polygon p, double f) {
  const Point2 c = polygon_centroid(p);
  for (auto& v : p) v = {c.x + f * (v.x - c.x), c.y + f * (v.y - c.y)};
  return p;
}

// The outline scaled about its centroid so that its minimum width grows by 2 * by_px.
Polygon grown(const Polygon& p, double by_px) {
  const double w = feret_diameters(convex_hull(p)).min;
  return scaled_about_centroid(p, 1 + 2 * by_px / w);
}

// Two bounds per axis: [min, max] of the projections of p on (ux, uy).
std::pair<double, double> project(const Polygon& p, double ux, double uy) {
  double lo = 1e300, hi = -1e300;
  for (const auto& v : p) {
    const double s = v.x * ux + v.y * uy;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return {lo, hi};
}

bool boxes_apart(const Polygon& a, const Polygon& b) {
  auto box = [](const Polygon& p) {
    std::array<double, 4> r{1e300, -1e300, 1e300, -1e300};
    for (const auto& v : p)
      r = {std::min(r[0], v.x), std::max(r[1], v.x), std::min(r[2], v.y), std::max(r[3], v.y)};
    return r;
  };
  const auto ba = box(a), bb = box(b);
  return bb[1] <= ba[0] || ba[1] <= bb[0] || bb[3] <= ba[2] || ba[3] <= bb[2];
}

cv::Scalar random_dye(Rng& rng) {
  // Dyed decogravel: saturated hues, moderate value (HSV to BGR by hand, hue in degrees).
  const double h = rng.uniform(0, 360), s = rng.uniform(0.55, 0.9), v = rng.uniform(0.45, 0.85);
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h / 60, 2) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (h < 60)
    r = c, g = x;
  else if (h < 120)
    r = x, g = c;
  else if (h < 180)
    g = c, b = x;
  else if (h < 240)
    g = x, b = c;
  else if (h < 300)
    r = x, b = c;
  else
    r = c, b = x;
  return cv::Scalar(255 * (b + m), 255 * (g + m), 255 * (r + m));
}
}  // namespace

Polygon ellipse_outline(Point2 c, double a, double b, double angle, int n) {
  Polygon p(n);
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    const double x = a * std::cos(t), y = b * std::sin(t);
    p[k] = {c.x + ca * x - sa * y, c.y + sa * x + ca * y};
  }
  return p;
}

Polygon rectangle_outline(Point2 c, double w, double h, double angle) {
  Polygon p;
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (auto [x, y] : {std::pair{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}})
    p.push_back({c.x + ca * x - sa * y, c.y + sa * x + ca * y});
  return p;
}

Polygon angular_outline(Rng& rng, Point2 c, double r_eq, double elongation, int n) {
  Polygon pts;
  const double sx = std::sqrt(elongation), sy = 1 / sx;
  const double rot = rng.uniform(0, kPi);
  const double ca = std::cos(rot), sa = std::sin(rot);
  for (int k = 0; k < n; ++k) {
    // Evenly spread angles with jitter keep the hull from degenerating into slivers.
    const double t = 2 * kPi * (k + rng.uniform(-0.35, 0.35)) / n;
    const double rr = 1 + rng.uniform(-0.2, 0.2);
    const double x = rr * sx * std::cos(t), y = rr * sy * std::sin(t);
    pts.push_back({ca * x - sa * y, ca * y + sa * x});
  }
  Polygon hull = convex_hull(pts);
  const double f = r_eq * std::sqrt(kPi / polygon_area(hull));
  for (auto& v : hull) v = {c.x + f * v.x, c.y + f * v.y};
  return hull;
}

Polygon translated(Polygon p, double dx, double dy) {
  for (auto& v : p) v = {v.x + dx, v.y + dy};
  return p;
}

bool convex_overlap(const Polygon& a, const Polygon& b) {
  if (boxes_apart(a, b)) return false;  // most pairs are far apart
  for (const Polygon* p : {&a, &b}) {
    for (std::size_t i = 0, n = p->size(); i < n; ++i) {
      const Point2& u = (*p)[i];
      const Point2& v = (*p)[(i + 1) % n];
      const double nx = v.y - u.y, ny = u.x - v.x;
      const auto [a0, a1] = project(a, nx, ny);
      const auto [b0, b1] = project(b, nx, ny);
      if (a1 <= b0 || b1 <= a0) return false;
    }
  }
  return true;
}

Polygon convex_intersection(const Polygon& a, const Polygon& b) {
  Polygon out = a;
  for (std::size_t i = 0, n = b.size(); i < n && !out.empty(); ++i) {
    const Point2& p = b[i];
    const Point2& q = b[(i + 1) % n];
    Polygon in = std::move(out);
    out.clear();
    for (std::size_t k = 0, m = in.size(); k < m; ++k) {
      const Point2& s = in[k];
      const Point2& e = in[(k + 1) % m];
      const double cs = cross(p, q, s), ce = cross(p, q, e);
      if (cs >= 0) out.push_back(s);
      if ((cs >= 0) != (ce >= 0)) {
        const double t = cs / (cs - ce);
        out.push_back({s.x + t * (e.x - s.x), s.y + t * (e.y - s.y)});
      }
    }
  }
  return out;
}

Polygon place_in_contact(const Polygon& fixed, const Polygon& mover, double dir, double depth) {
  const Point2 cf = polygon_centroid(fixed), cm = polygon_centroid(mover);
  const double ux = std::cos(dir), uy = std::sin(dir);
  const Polygon m0 = translated(mover, cf.x - cm.x, cf.y - cm.y);  // centroids together
  auto at = [&](double s) { return translated(m0, s * ux, s * uy); };
  double lo = 0, hi = 1;
  while (convex_overlap(fixed, at(hi))) hi *= 2;
  for (int it = 0; it < 40; ++it) {  // to 1e-12 of the first bracket
    const double mid = (lo + hi) / 2;
    (convex_overlap(fixed, at(mid)) ? lo : hi) = mid;
  }
  return at(hi - depth);
}

cv::Mat3b render_scan(cv::Size size, const std::vector<SceneGrain>& grains, const ScanStyle& st) {
  cv::Mat3f img(size,
                cv::Vec3f(float(st.paper_bgr[0]), float(st.paper_bgr[1]), float(st.paper_bgr[2])));
  cv::RNG noise(st.seed);
  const int F = st.supersampling;
  constexpr int kShift = 4;
  for (const auto& g : grains) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& v : g.outline) {
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x),
      y1 = std::max(y1, v.y);
    }
    const cv::Rect box(int(std::floor(x0)) - 1, int(std::floor(y0)) - 1,
                       int(std::ceil(x1) - std::floor(x0)) + 3,
                       int(std::ceil(y1) - std::floor(y0)) + 3);
    const cv::Rect clip = box & cv::Rect(0, 0, size.width, size.height);
    if (clip.empty()) continue;
    cv::Mat1b fine(box.height * F, box.width * F, uchar(0));
    std::vector<cv::Point> pts;
    for (const auto& v : g.outline) {
      // Fine-canvas pixel centres sit at integers: x_fine = (x - box.x) F + (F - 1) / 2.
      const double X = (v.x - box.x) * F + (F - 1) / 2.0, Y = (v.y - box.y) * F + (F - 1) / 2.0;
      pts.emplace_back(int(std::lround(X * (1 << kShift))), int(std::lround(Y * (1 << kShift))));
    }
    cv::fillPoly(fine, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8,
                 kShift);
    cv::Mat1f fine_f;
    fine.convertTo(fine_f, CV_32F, 1.0 / 255);
    cv::Mat1f coverage;
    cv::resize(fine_f, coverage, box.size(), 0, 0, cv::INTER_AREA);
    cv::Mat1f texture(box.size());
    noise.fill(texture, cv::RNG::NORMAL, 0.0, st.texture_sigma);
    for (int i = clip.y; i < clip.br().y; ++i) {
      for (int j = clip.x; j < clip.br().x; ++j) {
        const float a = coverage(i - box.y, j - box.x);
        if (a <= 0) continue;
        const float t = texture(i - box.y, j - box.x);
        cv::Vec3f& p = img(i, j);
        for (int c = 0; c < 3; ++c) p[c] = (1 - a) * p[c] + a * (float(g.bgr[c]) + t);
      }
    }
  }
  cv::Mat3f n(size);
  noise.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(st.noise_sigma));
  img += n;
  cv::Mat3b out;
  img.convertTo(out, CV_8UC3);  // saturating, rounding
  return out;
}

void validate(const SynthOptions& o) {
  auto need = [](bool ok, const std::string& field, const std::string& range) {
    if (!ok) throw InputError("command line", field, "must be in " + range);
  };
  need(o.width_px >= 64 && o.width_px <= 20000, "--width", "[64, 20000] px");
  need(o.height_px >= 64 && o.height_px <= 20000, "--height", "[64, 20000] px");
  need(o.n_grains >= 1 && o.n_grains <= 100000, "--grains", "[1, 100000]");
  need(o.dpi > 0 && o.dpi <= 1e5, "--dpi", "(0, 100000]");
  need(o.d_min_mm > 0 && o.d_min_mm <= o.d_max_mm, "--d-min", "(0, d_max]");
  need(o.cluster_fraction >= 0 && o.cluster_fraction <= 1, "--cluster-fraction", "[0, 1]");
  need(o.max_cluster >= 2 && o.max_cluster <= 5, "--max-cluster", "[2, 5]");
  need(o.ellipse_fraction >= 0 && o.ellipse_fraction <= 1, "--ellipse-fraction", "[0, 1]");
  need(o.border_grains >= 0 && o.border_grains <= 1000, "--border-grains", "[0, 1000]");
  need(o.noise_sigma >= 0 && o.noise_sigma <= 50, "--noise", "[0, 50] levels");
  const double d_px = o.d_max_mm / 25.4 * o.dpi;
  need(d_px * 4 < std::min(o.width_px, o.height_px), "--d-max",
       "sizes that fit the image: d_max is " + std::to_string(d_px) + " px");
}

SynthScan synthesize_scan(const SynthOptions& o) {
  validate(o);
  Rng rng(o.seed);
  const double px_per_mm = o.dpi / 25.4;
  auto new_grain = [&](std::string& shape) {
    const double r = rng.uniform(o.d_min_mm, o.d_max_mm) * px_per_mm / 2;
    if (rng.uniform() < o.ellipse_fraction) {
      shape = "ellipse";
      const double e = rng.uniform(1.0, 2.0);
      return ellipse_outline({0, 0}, r * std::sqrt(e), r / std::sqrt(e), rng.uniform(0, kPi), 96);
    }
    shape = "angular";
    return angular_outline(rng, {0, 0}, r, rng.uniform(1.0, 1.8), rng.integer(5, 10));
  };

  SynthScan scan;
  scan.dpi = o.dpi;
  struct Placed {
    Point2 c;
    double radius;
  };
  std::vector<Placed> placed;
  std::vector<SceneGrain> scene;
  int cluster_id = 0;
  auto fits = [&](Point2 c, double radius, double gap) {
    for (const auto& p : placed)
      if (std::hypot(p.c.x - c.x, p.c.y - c.y) < p.radius + radius + gap) return false;
    return true;
  };
  int made = 0, misses = 0;  // placements in a row that found no room: the scan is full
  for (int attempt = 0; made < o.n_grains && attempt < 20 * o.n_grains && misses < 100; ++attempt) {
    int size = 1;
    if (rng.uniform() < o.cluster_fraction) size = rng.integer(2, o.max_cluster);
    size = std::min(size, o.n_grains - made);
    // Build the cluster around the origin, one grain in contact with an earlier one.
    std::vector<Polygon> members;
    std::vector<std::string> shapes;
    std::string shape;
    members.push_back(new_grain(shape));
    shapes.push_back(shape);
    for (int k = 1, tries = 0; k < size && tries < 50; ++tries) {
      Polygon g = new_grain(shape);
      const Polygon& anchor = members[rng.integer(0, int(members.size()) - 1)];
      const double feret_small =
          std::min(feret_diameters(convex_hull(g)).min, feret_diameters(convex_hull(anchor)).min);
      const double depth = std::max(0.75, 0.02 * feret_small);
      g = place_in_contact(anchor, g, rng.uniform(0, 2 * kPi), depth);
      // A point-like contact: the overlap stays narrow against the smaller grain, or the
      // pair would look like one grain to anybody, so no watershed could split it.
      // Measured on outlines grown by 0.75 px: blur and anti-aliasing join near-parallel
      // edges that a pixel-wide gap still separates.
      const Polygon neck =
          convex_intersection(grown(convex_hull(anchor), 0.75), grown(convex_hull(g), 0.75));
      if (neck.size() >= 3 && feret_diameters(convex_hull(neck)).max > feret_small / 2) continue;
      bool clear = true;
      for (const auto& m : members)
        if (&m != &anchor && convex_overlap(scaled_about_centroid(m, 1.15), g)) clear = false;
      if (!clear) continue;
      members.push_back(std::move(g));
      shapes.push_back(shape);
      ++k;
    }
    Point2 c{0, 0};
    double radius = 0;
    for (const auto& m : members)
      for (const auto& v : m) radius = std::max(radius, std::hypot(v.x, v.y));
    bool ok = false;
    for (int t = 0; t < 100 && !ok; ++t) {
      c = {rng.uniform(radius + 2, o.width_px - radius - 3),
           rng.uniform(radius + 2, o.height_px - radius - 3)};
      ok = fits(c, radius, o.min_gap_px);
    }
    if (!ok) {
      ++misses;
      continue;
    }
    misses = 0;
    placed.push_back({c, radius});
    ++cluster_id;
    for (std::size_t k = 0; k < members.size(); ++k) {
      SynthGrainTruth t;
      t.id = int(scan.grains.size()) + 1;
      t.cluster = members.size() > 1 ? cluster_id : 0;
      t.shape = shapes[k];
      t.outline = translated(members[k], c.x, c.y);
      scene.push_back({t.outline, random_dye(rng)});
      scan.grains.push_back(std::move(t));
      ++made;
    }
  }
  // Grains cut by the border, which the analysis must exclude and count.
  for (int b = 0, tries = 0; b < o.border_grains && tries < 100 * (o.border_grains + 1); ++tries) {
    std::string shape;
    Polygon g = new_grain(shape);
    const int side = rng.integer(0, 3);
    const double u = rng.uniform(0.1, 0.9);
    Point2 c = side == 0   ? Point2{u * o.width_px, 0}
               : side == 1 ? Point2{u * o.width_px, double(o.height_px - 1)}
               : side == 2 ? Point2{0, u * o.height_px}
                           : Point2{double(o.width_px - 1), u * o.height_px};
    double radius = 0;
    for (const auto& v : g) radius = std::max(radius, std::hypot(v.x, v.y));
    if (!fits(c, radius, o.min_gap_px)) continue;
    placed.push_back({c, radius});
    SynthGrainTruth t;
    t.id = int(scan.grains.size()) + 1;
    t.shape = shape;
    t.outline = translated(g, c.x, c.y);
    t.touches_border = true;
    scene.push_back({t.outline, random_dye(rng)});
    scan.grains.push_back(std::move(t));
    ++b;
  }
  ScanStyle style;
  style.seed = o.seed;
  style.noise_sigma = o.noise_sigma;
  scan.image = render_scan({o.width_px, o.height_px}, scene, style);
  return scan;
}

void write_truth_csv(const SynthScan& scan, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw RuntimeError("cannot write " + path.string());
  const double mm = 25.4 / scan.dpi;
  out << "id,cluster,shape,touches_border,x_px,y_px,area_px,perimeter_px,equivalent_diameter_mm,"
         "feret_min_mm,feret_max_mm,perimeter_sphericity\n";
  out.precision(10);
  for (const auto& g : scan.grains) {
    const double a = polygon_area(g.outline), p = polygon_perimeter(g.outline);
    const Point2 c = polygon_centroid(g.outline);
    const Feret f = feret_diameters(convex_hull(g.outline));
    out << g.id << ',' << g.cluster << ',' << g.shape << ',' << (g.touches_border ? 1 : 0) << ','
        << c.x << ',' << c.y << ',' << a << ',' << p << ',' << 2 * std::sqrt(a / kPi) * mm << ','
        << f.min * mm << ',' << f.max * mm << ',' << perimeter_sphericity(a, p) << '\n';
  }
  if (!out) throw RuntimeError("cannot write " + path.string());
}

}  // namespace shearlab::grains
