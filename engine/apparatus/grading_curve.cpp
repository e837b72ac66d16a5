#include "engine/apparatus/grading_curve.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "core/errors.h"
#include "engine/apparatus/csv_columns.h"
#include "engine/apparatus/random.h"

namespace shearlab::engine {

GradingCurve GradingCurve::uniform_by_mass(double d_min_m, double d_max_m) {
  return GradingCurve{{d_min_m, d_max_m}, {0.0, 1.0}};
}

double GradingCurve::diameter_at_passing(double fraction) const {
  if (fraction <= passing.front()) return d_m.front();
  for (std::size_t i = 1; i < d_m.size(); ++i) {
    if (fraction <= passing[i]) {
      const double span = passing[i] - passing[i - 1];
      if (span <= 0) return d_m[i];
      return d_m[i - 1] + (fraction - passing[i - 1]) / span * (d_m[i] - d_m[i - 1]);
    }
  }
  return d_m.back();
}

void validate_grading_curve(const GradingCurve& curve, const std::string& source,
                            const std::string& field) {
  if (curve.d_m.size() != curve.passing.size())
    throw InputError(source, field + ".passing", "needs one value per diameter (d_mm)");
  if (curve.d_m.size() < 2) throw InputError(source, field + ".d_mm", "needs at least two points");
  for (std::size_t i = 0; i < curve.d_m.size(); ++i) {
    const std::string at = index_suffix(i);
    if (!(curve.d_m[i] > 0) || !std::isfinite(curve.d_m[i]))
      throw InputError(source, field + ".d_mm" + at, "diameters must be positive");
    if (i > 0 && !(curve.d_m[i] > curve.d_m[i - 1]))
      throw InputError(source, field + ".d_mm" + at, "diameters must be strictly increasing");
    if (!(curve.passing[i] >= 0.0 && curve.passing[i] <= 1.0))
      throw InputError(source, field + ".passing" + at, "passing fractions must lie in [0, 1]");
    if (i > 0 && curve.passing[i] < curve.passing[i - 1])
      throw InputError(source, field + ".passing" + at,
                       "the cumulative curve must be non-decreasing (monotone)");
  }
  if (curve.passing.back() != 1.0)
    throw InputError(source, field + ".passing", "the cumulative curve must end at 1.0 (100 % passing)");
}

GradingCurve read_grading_csv(const std::string& path) {
  auto [d_mm, passing] = read_two_column_csv(path, "d_mm", "passing");
  GradingCurve curve;
  for (double d : d_mm) curve.d_m.push_back(d * 1e-3);
  curve.passing = std::move(passing);
  validate_grading_curve(curve, path, "psd");
  return curve;
}

namespace {
double sphere_volume(double d) { return std::numbers::pi / 6.0 * d * d * d; }

// Inverse of the number CDF on [a, b] for a density proportional to d^-3.
double sample_d_inverse_cube(double a, double b, double u) {
  const double ia = 1.0 / (a * a), ib = 1.0 / (b * b);
  return 1.0 / std::sqrt(ia - u * (ia - ib));
}
}  // namespace

std::vector<double> sample_radii(const GradingCurve& curve, double solid_volume,
                                 std::uint64_t seed) {
  SeededRandom random(seed);
  std::vector<double> radii;
  auto fill = [&](double share, auto draw) {
    const double target = share * solid_volume;
    double volume = 0;
    for (;;) {
      const double d = draw();
      const double v = sphere_volume(d);
      // Stop when the next grain would overshoot the interval's mass share by more than half.
      if (volume + 0.5 * v > target) break;
      volume += v;
      radii.push_back(0.5 * d);
    }
  };
  // Mass below the first diameter (a curve not starting at 0) is lumped at that size.
  if (curve.passing.front() > 0) fill(curve.passing.front(), [&] { return curve.d_m.front(); });
  for (std::size_t i = 1; i < curve.d_m.size(); ++i) {
    const double share = curve.passing[i] - curve.passing[i - 1];
    if (share <= 0) continue;
    const double a = curve.d_m[i - 1], b = curve.d_m[i];
    fill(share, [&] { return sample_d_inverse_cube(a, b, random.uniform()); });
  }
  // Fisher-Yates with the same generator: sizes must not be sorted in space later.
  for (std::size_t i = radii.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(random.next_u64() % i);
    std::swap(radii[i - 1], radii[j]);
  }
  return radii;
}

}  // namespace shearlab::engine
