#pragma once
#include <cmath>
#include <numbers>

namespace shearlab::engine {

// Inertial number I = gamma_dot d50 sqrt(rho_s / sigma'_z) (physics reference section 2;
// the paper keeps I < 1e-4 in every test). rho_s is the (possibly density-scaled) grain
// density: inertia is what the quasi-static condition is about.
inline double inertial_number(double strain_rate, double d50, double rho_s, double sigma_z) {
  if (!(sigma_z > 0)) return INFINITY;
  return std::abs(strain_rate) * d50 * std::sqrt(rho_s / sigma_z);
}

// The strain rate that gives exactly the inertial number I at the stress sigma_z.
inline double strain_rate_at_inertial_number(double i, double d50, double rho_s, double sigma_z) {
  return i / d50 * std::sqrt(sigma_z / rho_s);
}

// How the automatic rates keep below the limit. Stated as data so docs and tests use
// the same numbers (these are choices of this project, not of the paper).
struct RateMargins {
  // The automatic rate aims at this fraction of the limit at sigma_z0.
  double fraction_of_limit = 0.5;
  // Undrained tests lose effective stress; the rate is chosen so that I stays under the
  // limit down to this fraction of sigma_z0 (I grows as 1/sqrt(sigma'_z)).
  double undrained_stress_floor = 0.25;
  // Cyclic: the strain amplitude at the onset of liquefaction, as a multiple of the
  // elastic estimate CSR sigma_z0 / G0 (strains grow as sigma'_z falls).
  double cyclic_strain_amplification = 4.0;
};

// Monotonic shear: the shear strain rate [1/s] for an inertial-number limit.
inline double automatic_strain_rate(double i_max, double d50, double rho_s, double sigma_z0,
                                    bool undrained, const RateMargins& m = {}) {
  const double sigma = undrained ? m.undrained_stress_floor * sigma_z0 : sigma_z0;
  return m.fraction_of_limit * strain_rate_at_inertial_number(i_max, d50, rho_s, sigma);
}

// Small-strain shear modulus from the constrained (oedometric) modulus measured at the end
// of K0 consolidation, for a Poisson's ratio nu: G = M (1 - 2 nu) / (2 (1 - nu)).
inline double shear_modulus_from_constrained(double constrained_modulus, double nu = 0.25) {
  return constrained_modulus * (1 - 2 * nu) / (2 * (1 - nu));
}

// Cyclic stress control tau = CSR sigma_z0 sin(2 pi t / T): the peak strain rate of a
// sinusoidal strain of amplitude gamma_a is 2 pi gamma_a / T, so T = 2 pi gamma_a / rate
// with gamma_a the expected amplitude at the onset of liquefaction (see RateMargins).
inline double automatic_cyclic_period(double i_max, double d50, double rho_s, double sigma_z0,
                                      double csr, double shear_modulus, const RateMargins& m = {}) {
  const double gamma_a = m.cyclic_strain_amplification * csr * sigma_z0 / shear_modulus;
  const double rate = automatic_strain_rate(i_max, d50, rho_s, sigma_z0, true, m);
  return 2 * std::numbers::pi * gamma_a / rate;
}

}  // namespace shearlab::engine
