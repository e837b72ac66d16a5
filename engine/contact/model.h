#pragma once
#include "engine/vec.h"
// The contact model as the user states it, and the mixing of it into per-contact
// parameters (kept apart from the law, style.md habit 2).
#include <cmath>
#include <string>

#include "engine/contact/linear.h"
#include "engine/contact/mixing.h"

namespace shearlab::engine {

enum class StiffnessRule {
  deformability,  // kn = A E* / L, ks = kn / kratio (PFC "deformability")
  given           // kn, ks given directly (N/m)
};

struct ContactModel {
  StiffnessRule stiffness_rule = StiffnessRule::deformability;
  double e_star = 4.0e8;  // Pa (paper Table 2)
  double kratio = 2.0;    // kn / ks
  double kn = 0.0;        // N/m, for StiffnessRule::given
  double ks = 0.0;        // N/m, for StiffnessRule::given
  double friction = 0.575;  // ball-ball mu (paper Table 2)
  double normal_damping_ratio = 0.0;  // critical-damping ratio beta_n: c_n = 2 beta sqrt(m* kn)
  double shear_damping_ratio = 0.0;   // beta_s: c_s = 2 beta sqrt(m* ks)
  double normal_viscosity = 0.0;  // 1/s, adds c_n = gamma_n m* (LAMMPS gran/hooke convention)
  bool rolling_resistance = true;
  RollingMixing rolling_mixing = RollingMixing::mean;
  bool no_tension = true;  // the dashpot may not make Fn attractive; false = LAMMPS gran/hooke
                           // (Fn may pull, Coulomb limit on |Fn|)

  // Throws InputError naming the field; source is where the model came from.
  void validate(const std::string& source = "contact model") const;
};

// Parameters of a ball-ball contact from the model and the two particles.
SHEARLAB_INLINE contact::Params ball_ball_params(const ContactModel& m, double r1, double r2, double m1,
                                        double m2, double mu_r1, double mu_r2) {
  contact::Params p;
  if (m.stiffness_rule == StiffnessRule::deformability) {
    p.kn = normal_stiffness_ball_ball(m.e_star, r1, r2);
    p.ks = p.kn / m.kratio;
  } else {
    p.kn = m.kn;
    p.ks = m.ks;
  }
  if (m.normal_damping_ratio > 0.0 || m.shear_damping_ratio > 0.0 || m.normal_viscosity > 0.0) {
    const double meff = effective_mass(m1, m2);
    if (m.normal_damping_ratio > 0.0) p.normal_damping = 2.0 * m.normal_damping_ratio * std::sqrt(meff * p.kn);
    p.normal_damping += m.normal_viscosity * meff;
    if (m.shear_damping_ratio > 0.0) p.shear_damping = 2.0 * m.shear_damping_ratio * std::sqrt(meff * p.ks);
  }
  p.friction = m.friction;
  p.no_tension = m.no_tension;
  if (m.rolling_resistance) {
    const double rbar = effective_radius(r1, r2);
    p.kr = p.ks * rbar * rbar;
    p.rolling_limit_per_fn = mix_rolling_friction(mu_r1, mu_r2, m.rolling_mixing) * rbar;
  }
  return p;
}

// Ball-wall: R2 -> infinity, m2 -> infinity; the wall's friction, and the particle's mu_r
// unless the wall states its own (wall_mu_r >= 0).
SHEARLAB_INLINE contact::Params ball_wall_params(const ContactModel& m, double r, double mass, double mu_r,
                                        double wall_friction, double wall_mu_r) {
  contact::Params p;
  if (m.stiffness_rule == StiffnessRule::deformability) {
    p.kn = normal_stiffness_ball_wall(m.e_star, r);
    p.ks = p.kn / m.kratio;
  } else {
    p.kn = m.kn;
    p.ks = m.ks;
  }
  if (m.normal_damping_ratio > 0.0) p.normal_damping = 2.0 * m.normal_damping_ratio * std::sqrt(mass * p.kn);
  p.normal_damping += m.normal_viscosity * mass;
  if (m.shear_damping_ratio > 0.0) p.shear_damping = 2.0 * m.shear_damping_ratio * std::sqrt(mass * p.ks);
  p.friction = wall_friction;
  p.no_tension = m.no_tension;
  if (m.rolling_resistance) {
    p.kr = p.ks * r * r;
    p.rolling_limit_per_fn = (wall_mu_r >= 0.0 ? wall_mu_r : mu_r) * r;
  }
  return p;
}

}  // namespace shearlab::engine
