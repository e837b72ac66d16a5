#pragma once
#include <span>
#include <vector>

namespace shearlab::engine {

// The distribution of shear and normal stress along the top wall (paper Fig. 11): the
// contact forces on the wall binned by their position from the wall's left end.
struct WallProfile {
  std::vector<double> x_mm, tau_kPa, sigma_z_kPa;  // bin centres and stresses
};

struct WallContactForce {
  double x;        // contact position from the wall's left end [m]
  double tau_force;    // force the wall transmits to the specimen along +x [N]
  double normal_force; // compressive force across the wall [N], >= 0
};

// `bins` equal bins over [0, length]; stress = summed force / (bin width * thickness).
inline WallProfile bin_wall_profile(std::span<const WallContactForce> contacts, double length,
                                    double thickness, int bins) {
  WallProfile p;
  const double width = length / bins;
  p.x_mm.resize(bins);
  p.tau_kPa.assign(bins, 0.0);
  p.sigma_z_kPa.assign(bins, 0.0);
  for (int b = 0; b < bins; ++b) p.x_mm[b] = (b + 0.5) * width * 1e3;
  const double to_kpa = 1e-3 / (width * thickness);
  for (const auto& c : contacts) {
    int b = static_cast<int>(c.x / width);
    if (b < 0) b = 0;
    if (b >= bins) b = bins - 1;
    p.tau_kPa[b] += c.tau_force * to_kpa;
    p.sigma_z_kPa[b] += c.normal_force * to_kpa;
  }
  return p;
}

}  // namespace shearlab::engine
