#pragma once
// True (Wadell) sphericity S from the perimeter sphericity S_P of a grain's projection.
// Rorato et al. (2019) give such a correlation, but its coefficients are not available to
// this project; the default is fitted here on synthetic 3D grains (docs/grains.md,
// "Correlation"). Correlations are rows of a table: adding one is adding a row.
#include <string>
#include <string_view>
#include <vector>

namespace shearlab::grains {

struct SphericityCorrelation {
  std::string_view name;
  std::string_view description;
  double (*true_sphericity)(double s_p);  // defined for s_p in (0, 1]; 1 above
};

const std::vector<SphericityCorrelation>& sphericity_correlations();

// The named correlation; throws InputError naming `field` and the known names otherwise.
const SphericityCorrelation& find_sphericity_correlation(std::string_view name,
                                                         const std::string& field);

// The default's functional form, S = 1 - alpha (1 - S_P)^beta, with its fitted
// coefficients (correlation_fit.h reproduces them from the seeded synthetic grains).
struct PowerGapFit {
  double alpha = 0;
  double beta = 0;
  double operator()(double s_p) const;
};
// From `shearlab grains fit-correlation` with its defaults (seed 1, 1500 ellipsoids, 1500
// polyhedra, 8 projections each): rms residual 0.056 in S over 24000 projections.
inline constexpr double kSyntheticConvexAlpha = 0.5651053335100262;
inline constexpr double kSyntheticConvexBeta = 0.5130839733775526;

}  // namespace shearlab::grains
