#include "analysis/grains/sphericity_correlation.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace shearlab::grains {

double PowerGapFit::operator()(double s_p) const {
  if (s_p >= 1) return 1;
  if (s_p <= 0) return std::max(0.0, 1 - alpha);
  return std::clamp(1 - alpha * std::pow(1 - s_p, beta), 0.0, 1.0);
}

namespace {
double synthetic_convex_v1(double s_p) {
  return PowerGapFit{kSyntheticConvexAlpha, kSyntheticConvexBeta}(s_p);
}
double identity(double s_p) { return std::clamp(s_p, 0.0, 1.0); }
}  // namespace

const std::vector<SphericityCorrelation>& sphericity_correlations() {
  static const std::vector<SphericityCorrelation> table = {
      {"synthetic_convex_v1",
       "S = 1 - alpha (1 - S_P)^beta fitted on seeded synthetic ellipsoids and convex "
       "polyhedra under random orthographic projection (docs/grains.md)",
       &synthetic_convex_v1},
      {"identity", "S = S_P: no 2D-to-3D correction, for comparison", &identity},
  };
  return table;
}

const SphericityCorrelation& find_sphericity_correlation(std::string_view name,
                                                         const std::string& field) {
  std::string known;
  for (const auto& c : sphericity_correlations()) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + std::string(c.name);
  }
  throw InputError(
      "command line", field,
      "unknown sphericity correlation '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace shearlab::grains
