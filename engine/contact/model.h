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

// The model's choices for ball-ball contacts, decided once (per step) and turned into
// 0/1 weights, so that mixing a contact's parameters is straight-line arithmetic that
// vectorises across contacts (x + 0 y and 1 x are exact: the same bits as choosing).
struct PairMixing {
  double kn = 0.0, ks = 0.0;   // given stiffnesses (0 under the deformability rule)
  double e_star = 0.0;         // deformability: kn = pi min(R)^2 E* / (R1 + R2) (0 if given)
  double kratio = 1.0;
  double deformability = 0.0;  // 1 under the deformability rule
  double two_beta_n = 0.0, two_beta_s = 0.0;  // 2 x critical-damping ratios
  double viscosity = 0.0;                     // gamma_n, c_n += gamma_n m*
  double rolling = 0.0;                       // 1 with rolling resistance
  double mean_mixing = 1.0, min_mixing = 0.0;
  double friction = 0.0;
  bool no_tension = true;

  explicit PairMixing(const ContactModel& m) {
    const bool given = m.stiffness_rule == StiffnessRule::given;
    kn = given ? m.kn : 0.0;
    ks = given ? m.ks : 0.0;
    e_star = given ? 0.0 : m.e_star;
    kratio = m.kratio;
    deformability = given ? 0.0 : 1.0;
    two_beta_n = 2.0 * m.normal_damping_ratio;
    two_beta_s = 2.0 * m.shear_damping_ratio;
    viscosity = m.normal_viscosity;
    rolling = m.rolling_resistance ? 1.0 : 0.0;
    mean_mixing = m.rolling_mixing == RollingMixing::mean ? 1.0 : 0.0;
    min_mixing = 1.0 - mean_mixing;
    friction = m.friction;
    no_tension = m.no_tension;
  }
  bool ratio_damping() const { return two_beta_n > 0.0 || two_beta_s > 0.0; }
};

// Parameters of a ball-ball contact from the model and the two particles. Without
// branches on the contact (see PairMixing); RatioDamping = mix.ratio_damping(), decided
// by the caller, keeps two square roots out of the loop when no damping ratio is set.
template <bool RatioDamping>
SHEARLAB_INLINE contact::Params mix_ball_ball(const PairMixing& m, double r1, double r2, double m1, double m2,
                                              double mu_r1, double mu_r2) {
  contact::Params p;
  const double rmin = r1 < r2 ? r1 : r2;
  const double kn_deformability = std::numbers::pi * rmin * rmin * m.e_star / (r1 + r2);
  p.kn = m.kn + kn_deformability;
  p.ks = m.ks + m.deformability * (kn_deformability / m.kratio);
  const double meff = effective_mass(m1, m2);
  p.normal_damping = m.viscosity * meff;
  if constexpr (RatioDamping) {
    p.normal_damping = m.two_beta_n * std::sqrt(meff * p.kn) + p.normal_damping;
    p.shear_damping = m.two_beta_s * std::sqrt(meff * p.ks);
  }
  p.friction = m.friction;
  p.no_tension = m.no_tension;
  const double rbar = effective_radius(r1, r2);
  const double mu_r = m.mean_mixing * (0.5 * (mu_r1 + mu_r2)) + m.min_mixing * (mu_r1 < mu_r2 ? mu_r1 : mu_r2);
  p.kr = m.rolling * (p.ks * rbar * rbar);
  p.rolling_limit_per_fn = m.rolling * (mu_r * rbar);
  return p;
}

SHEARLAB_INLINE contact::Params ball_ball_params(const ContactModel& m, double r1, double r2, double m1,
                                                 double m2, double mu_r1, double mu_r2) {
  const PairMixing mix(m);
  return mix.ratio_damping() ? mix_ball_ball<true>(mix, r1, r2, m1, m2, mu_r1, mu_r2)
                             : mix_ball_ball<false>(mix, r1, r2, m1, m2, mu_r1, mu_r2);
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
