#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace shearlab::engine {

// Distribution of true sphericity S over the grains: a cumulative curve S -> F(S)
// (constant and uniform are the two-point special cases).
struct SphericityDistribution {
  std::vector<double> s;    // increasing, in (0, 1]
  std::vector<double> cdf;  // non-decreasing, ends at 1

  static SphericityDistribution constant(double value);
  static SphericityDistribution uniform(double min, double max);
};

void validate_sphericity(const SphericityDistribution& dist, const std::string& source,
                         const std::string& field);

// Reads a CSV with the header `s,cdf` (the image analysis' output).
SphericityDistribution read_sphericity_csv(const std::string& path);

// One S per particle by inverse-CDF sampling; reproducible from the seed.
std::vector<double> sample_sphericity(const SphericityDistribution& dist, std::size_t count,
                                      std::uint64_t seed);

// paper eq. 3 (Rorato et al. 2021): mu_r = 0.1963 S^-8.982.
inline double rolling_friction_from_sphericity(double s) { return 0.1963 * std::pow(s, -8.982); }

}  // namespace shearlab::engine
