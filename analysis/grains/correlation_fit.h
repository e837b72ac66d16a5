#pragma once
// Derivation of the default S = f(S_P) correlation (docs/grains.md, "Correlation"):
// seeded synthetic 3D grains, their true sphericity, the perimeter sphericity of random
// orthographic projections, and a least-squares fit of S = 1 - alpha (1 - S_P)^beta.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/grains/sphericity_correlation.h"

namespace shearlab::grains {

struct CorrelationSampleOptions {
  std::uint64_t seed = 1;
  int ellipsoids = 1500;
  int polyhedra = 1500;
  int projections = 8;          // random directions per grain
  double min_axis_ratio = 0.4;  // b/a and c/b drawn uniformly in [min, 1]
  int min_vertices = 8;         // polyhedra: hull of this many ...
  int max_vertices = 30;        // ... to this many random points on an ellipsoid
};

struct CorrelationSample {
  std::string kind;  // ellipsoid | polyhedron
  int grain = 0;
  double b_over_a = 1, c_over_b = 1;
  double sphericity = 1;            // S (Wadell)
  double perimeter_sphericity = 1;  // S_P of one projection
};

std::vector<CorrelationSample> correlation_samples(const CorrelationSampleOptions& options);

struct CorrelationFit {
  PowerGapFit fit;
  int n = 0;
  double rms = 0;  // of S - f(S_P)
  double max_abs_residual = 0;
  double r_squared = 0;
  double s_p_min = 1, s_p_max = 0;
};

// Levenberg-Marquardt on (ln alpha, beta), started from the log-log regression.
CorrelationFit fit_power_gap(const std::vector<CorrelationSample>& samples);

}  // namespace shearlab::grains
