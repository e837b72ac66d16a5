#pragma once
#include <span>
#include <string>
#include <vector>

namespace shearlab::analysis {

// When a monotonic test counts as having reached its end (critical) state: over the last
// `window_gamma` of shear strain the stress ratio, the void ratio and sigma'_z change by
// less than these amounts (the change is the least-squares slope times the window, so
// that scatter from particle rearrangements does not decide it).
struct SteadyStateCriteria {
  double window_gamma = 0.05;
  double max_stress_ratio_change = 0.02;
  double max_e_change = 0.002;
  double max_sigma_z_relative_change = 0.05;
  int min_samples = 5;
};

struct EndState {
  bool reached = false;
  std::string reason;  // why not reached (empty when reached)
  double gamma_from = 0, gamma_to = 0;
  // means over the window
  double e = 0, sigma_z_kPa = 0, tau_kPa = 0, stress_ratio = 0;
  // changes over the window (what the criteria compare)
  double stress_ratio_change = 0, e_change = 0, sigma_z_relative_change = 0;
};

// The end state of one monotonic test from its series (gamma may run either way).
EndState detect_end_state(std::span<const double> gamma, std::span<const double> tau_kPa,
                          std::span<const double> sigma_z_kPa, std::span<const double> e,
                          const SteadyStateCriteria& criteria = {});

// Paper eq. 1: e_cs = Gamma + gamma (sigma'_z / 100 kPa)^exponent, exponent 0.7 in the paper.
struct CriticalStateLine {
  double Gamma = 0;
  double gamma = 0;  // the paper's slope symbol (not the shear strain)
  double exponent = 0.7;
  double e_cs(double sigma_z_kPa) const;
};

struct CslPoint {
  std::string test_id;
  double sigma_z_kPa = 0;
  double e = 0;
};

struct CslFit {
  CriticalStateLine line;
  double se_Gamma = 0, se_gamma = 0;
  double se_exponent = 0;  // NaN when the exponent was held fixed
  bool free_exponent = false;
  int n = 0;
  std::vector<double> residuals;  // e - e_cs(sigma'_z), in input order
  double residual_sd = 0;
};

// Linear least squares in (Gamma, gamma) with the exponent fixed (0.7 by default).
// Throws RuntimeError when fewer than two distinct stresses are given.
CslFit fit_critical_state_line(std::span<const CslPoint> points, double exponent = 0.7);

// Gauss-Newton/Levenberg-Marquardt in (Gamma, gamma, exponent), started from the
// fixed-exponent fit. Needs at least three distinct stresses (throws otherwise).
CslFit fit_critical_state_line_free_exponent(std::span<const CslPoint> points,
                                             double start_exponent = 0.7);

}  // namespace shearlab::analysis
