#include "analysis/grains/correlation_fit.h"

#include <cmath>
#include <numbers>

#include "analysis/grains/grain_shapes_3d.h"
#include "analysis/grains/rng.h"

namespace shearlab::grains {

namespace {
Vec3 random_direction(Rng& rng) {
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * std::numbers::pi);
  const double r = std::sqrt(1 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}
}  // namespace

std::vector<CorrelationSample> correlation_samples(const CorrelationSampleOptions& o) {
  Rng rng(o.seed);
  std::vector<CorrelationSample> out;
  for (int g = 0; g < o.ellipsoids + o.polyhedra; ++g) {
    const bool is_ellipsoid = g < o.ellipsoids;
    const double ba = rng.uniform(o.min_axis_ratio, 1), cb = rng.uniform(o.min_axis_ratio, 1);
    const Ellipsoid e{1, ba, ba * cb};
    ConvexPolyhedron p;
    double s;
    if (is_ellipsoid) {
      s = wadell_sphericity(volume(e), surface_area(e));
    } else {
      // Few random vertices can make a sliver no sand grain looks like: such hulls (under
      // 30 % of the ellipsoid's volume) are drawn again.
      for (int attempt = 0; attempt < 100; ++attempt) {
        std::vector<Vec3> pts;
        const int n = rng.integer(o.min_vertices, o.max_vertices);
        for (int k = 0; k < n; ++k) {
          const Vec3 d = random_direction(rng);
          pts.push_back({e.a * d[0], e.b * d[1], e.c * d[2]});
        }
        p = convex_hull_3d(pts);
        if (volume(p) >= 0.3 * volume(e)) break;
      }
      s = wadell_sphericity(volume(p), surface_area(p));
    }
    for (int k = 0; k < o.projections; ++k) {
      const Vec3 n = random_direction(rng);
      CorrelationSample c;
      c.kind = is_ellipsoid ? "ellipsoid" : "polyhedron";
      c.grain = g + 1;
      c.b_over_a = ba;
      c.c_over_b = cb;
      c.sphericity = s;
      c.perimeter_sphericity = is_ellipsoid ? projected_perimeter_sphericity(e, n)
                                            : projected_perimeter_sphericity(p, n);
      out.push_back(c);
    }
  }
  return out;
}

CorrelationFit fit_power_gap(const std::vector<CorrelationSample>& samples) {
  CorrelationFit r;
  // Start: ln(1 - S) = ln alpha + beta ln(1 - S_P), over samples away from 1.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (const auto& c : samples) {
    if (c.perimeter_sphericity > 1 - 1e-4 || c.sphericity > 1 - 1e-6) continue;
    const double x = std::log(1 - c.perimeter_sphericity), y = std::log(1 - c.sphericity);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++m;
  }
  double beta = m > 1 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : 1;
  double la = m > 1 ? (sy - beta * sx) / m : 0;
  auto sse = [&](double la_, double b_) {
    double s = 0;
    for (const auto& c : samples) {
      const double res =
          c.sphericity -
          (1 - std::exp(la_) * std::pow(1 - std::min(c.perimeter_sphericity, 1.0), b_));
      s += res * res;
    }
    return s;
  };
  double lambda = 1e-3, current = sse(la, beta);
  for (int it = 0; it < 200; ++it) {
    // Gauss-Newton normal equations for f = 1 - exp(la) g^beta, g = 1 - S_P.
    double jtj[2][2] = {{0, 0}, {0, 0}}, jtr[2] = {0, 0};
    for (const auto& c : samples) {
      const double g = 1 - std::min(c.perimeter_sphericity, 1.0);
      if (g <= 0) continue;
      const double t = std::exp(la) * std::pow(g, beta);
      const double res = c.sphericity - (1 - t);
      const double j0 = -t, j1 = -t * std::log(g);  // d f / d la, d f / d beta
      jtj[0][0] += j0 * j0, jtj[0][1] += j0 * j1, jtj[1][1] += j1 * j1;
      jtr[0] += j0 * res, jtr[1] += j1 * res;
    }
    const double a00 = jtj[0][0] * (1 + lambda), a11 = jtj[1][1] * (1 + lambda), a01 = jtj[0][1];
    const double det = a00 * a11 - a01 * a01;
    if (det == 0) break;
    const double d0 = (a11 * jtr[0] - a01 * jtr[1]) / det, d1 = (a00 * jtr[1] - a01 * jtr[0]) / det;
    const double trial = sse(la + d0, beta + d1);
    if (trial < current) {
      la += d0, beta += d1, lambda /= 3;
      const bool converged = current - trial < 1e-15 * current;
      current = trial;
      if (converged) break;
    } else {
      lambda *= 4;
      if (lambda > 1e12) break;
    }
  }
  r.fit = PowerGapFit{std::exp(la), beta};
  double mean = 0;
  for (const auto& c : samples) mean += c.sphericity;
  mean /= samples.size();
  double sst = 0;
  for (const auto& c : samples) {
    const double res = c.sphericity - r.fit(c.perimeter_sphericity);
    r.max_abs_residual = std::max(r.max_abs_residual, std::abs(res));
    sst += (c.sphericity - mean) * (c.sphericity - mean);
    r.s_p_min = std::min(r.s_p_min, c.perimeter_sphericity);
    r.s_p_max = std::max(r.s_p_max, c.perimeter_sphericity);
  }
  r.n = static_cast<int>(samples.size());
  r.rms = std::sqrt(current / r.n);
  r.r_squared = 1 - current / sst;
  return r;
}

}  // namespace shearlab::grains
