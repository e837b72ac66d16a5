#pragma once
#include "engine/vec.h"
#include <algorithm>
#include <numbers>
#include <string>

namespace shearlab::engine {

// How a ball-ball contact takes its rolling friction from its two particles.
// The paper averages (mean); some PFC-derived codes take the minimum.
enum class RollingMixing { mean, min };

SHEARLAB_INLINE RollingMixing rolling_mixing_from_name(const std::string& name, bool& ok) {
  ok = true;
  if (name == "mean") return RollingMixing::mean;
  if (name == "min") return RollingMixing::min;
  ok = false;
  return RollingMixing::mean;
}

SHEARLAB_INLINE const char* rolling_mixing_name(RollingMixing m) {
  return m == RollingMixing::mean ? "mean" : "min";
}

SHEARLAB_INLINE double mix_rolling_friction(double mu_r1, double mu_r2, RollingMixing rule) {
  return rule == RollingMixing::mean ? 0.5 * (mu_r1 + mu_r2) : std::min(mu_r1, mu_r2);
}

// R_bar = R1 R2 / (R1 + R2); ball-wall: R1 (physics.md section 1).
SHEARLAB_INLINE double effective_radius(double r1, double r2) { return r1 * r2 / (r1 + r2); }

SHEARLAB_INLINE double effective_mass(double m1, double m2) { return m1 * m2 / (m1 + m2); }

// "Deformability" rule: kn = A E* / L, A = pi min(R1,R2)^2, L = R1 + R2.
SHEARLAB_INLINE double normal_stiffness_ball_ball(double e_star, double r1, double r2) {
  const double rmin = std::min(r1, r2);
  return std::numbers::pi * rmin * rmin * e_star / (r1 + r2);
}

// Ball-wall: A = pi R^2, L = R, so kn = pi R E*.
SHEARLAB_INLINE double normal_stiffness_ball_wall(double e_star, double r) {
  return std::numbers::pi * r * e_star;
}

}  // namespace shearlab::engine
