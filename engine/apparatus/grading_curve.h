#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace shearlab::engine {

// A particle size distribution as a cumulative curve by mass (sieve table or the image
// analysis' output): passing[i] is the mass fraction of grains with diameter <= d[i].
// Piecewise linear between points, so the mass is uniform in d inside each interval.
struct GradingCurve {
  std::vector<double> d_m;      // strictly increasing diameters [m]
  std::vector<double> passing;  // non-decreasing, from >= 0 to exactly 1

  // ASSUMPTION (the paper gives the decogravel PSD only in a figure): uniform by mass
  // between d_min and d_max, default 1.0-2.0 mm.
  static GradingCurve uniform_by_mass(double d_min_m, double d_max_m);

  double d_min() const { return d_m.front(); }
  double d_max() const { return d_m.back(); }
  // Diameter with the given mass fraction passing (d50 for 0.5), by linear interpolation.
  double diameter_at_passing(double fraction) const;
};

// Checks the curve; throws InputError(source, field, ...) naming what is wrong
// (not increasing sizes, non-monotone passing, not ending at 100 %).
void validate_grading_curve(const GradingCurve& curve, const std::string& source,
                            const std::string& field);

// Reads a CSV with the header `d_mm,passing` (the image analysis' output).
GradingCurve read_grading_csv(const std::string& path);

// Radii of particles whose total solid volume is about `solid_volume` [m^3], distributed
// by mass as the curve says. Each interval receives its mass share; inside an interval
// the number density goes as d^-3 (mass uniform in d). Same curve, volume and seed ->
// the same radii, in the same order.
std::vector<double> sample_radii(const GradingCurve& curve, double solid_volume,
                                 std::uint64_t seed);

}  // namespace shearlab::engine
