#pragma once
// The two distributions a specimen takes from a scan: the PSD (cumulative by mass) and the
// sphericity distribution (cumulative by number), on grids that the campaign's "file"
// kinds read (docs/test-spec.md: CSV d_mm,passing and s,cdf).
#include <vector>

namespace shearlab::grains {

struct CumulativeCurve {
  std::vector<double> x;         // strictly increasing
  std::vector<double> fraction;  // non-decreasing, 0 at the first point, 1 at the last
};

// Mass passing at `points` log-spaced sizes from just below the smallest to the largest
// grain: passing(d) = sum of masses of grains of size <= d / total mass.
CumulativeCurve mass_passing(const std::vector<double>& sizes, const std::vector<double>& masses,
                             int points = 41);

// Number fraction at or below `points` evenly spaced values from just below the smallest
// to the largest, capped at `upper` (1 for sphericity).
CumulativeCurve number_cdf(const std::vector<double>& values, double upper, int points = 41);

// The size at which the curve reaches `fraction` (linear interpolation), e.g. d50.
double quantile(const CumulativeCurve& curve, double fraction);

}  // namespace shearlab::grains
