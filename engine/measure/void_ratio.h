#pragma once
#include <numbers>
#include <span>

namespace shearlab::engine {

// Volume of the solids: the sum of the sphere volumes (overlaps neglected; they are
// below 1e-3 of a radius at the paper's stiffness and stresses).
inline double solid_volume(std::span<const double> radii) {
  double v = 0;
  for (double r : radii) v += r * r * r;
  return 4.0 / 3.0 * std::numbers::pi * v;
}

// e = V_box / V_solids - 1 (physics reference section 3).
inline double void_ratio(double box_volume, double solids_volume) {
  return box_volume / solids_volume - 1.0;
}

// The box volume that gives a void ratio e with these solids.
inline double box_volume_for_void_ratio(double e, double solids_volume) {
  return (1.0 + e) * solids_volume;
}

}  // namespace shearlab::engine
