#pragma once
#include <span>
#include <string>
#include <vector>

namespace shearlab::analysis {

// One point of a stress path in the tau - sigma'_z plane used for the failure line.
struct StressPoint {
  std::string test_id;
  std::string kind;  // "peak" or "critical"
  double sigma_z_kPa = 0;
  double tau_kPa = 0;  // magnitude
};

// tau = sigma'_z tan(phi) through the origin (the paper's Mohr-Coulomb line, sec. 2.2).
struct FailureLineFit {
  double tan_phi = 0, se_tan_phi = 0;
  double phi_deg = 0, se_phi_deg = 0;  // se by the delta method: se(tan) / (1 + tan^2)
  int n = 0;
  std::vector<double> residuals;  // tau - sigma'_z tan(phi)
  double residual_sd = 0;
};

// Least squares through the origin; throws RuntimeError with no point of sigma'_z > 0.
FailureLineFit fit_failure_line(std::span<const StressPoint> points);

// The peak of a stress path: the largest |tau| / sigma'_z among samples whose sigma'_z is
// at least `min_sigma_fraction` of the path's largest (the ratio of a path that has
// liquefied to sigma'_z ~ 0 is noise, not strength). Returns kind "peak".
StressPoint peak_point(std::span<const double> tau_kPa, std::span<const double> sigma_z_kPa,
                       double min_sigma_fraction = 0.1);

}  // namespace shearlab::analysis
