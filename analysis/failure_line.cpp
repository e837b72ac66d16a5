#include "analysis/failure_line.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.h"

namespace shearlab::analysis {

FailureLineFit fit_failure_line(std::span<const StressPoint> points) {
  double sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& p : points) {
    if (!(p.sigma_z_kPa > 0) || !std::isfinite(p.tau_kPa)) continue;
    sxx += p.sigma_z_kPa * p.sigma_z_kPa;
    sxy += p.sigma_z_kPa * p.tau_kPa;
    ++n;
  }
  if (n == 0) throw RuntimeError("failure line fit: no stress point with sigma'_z > 0");
  FailureLineFit fit;
  fit.n = n;
  fit.tan_phi = sxy / sxx;
  double rss = 0;
  for (const auto& p : points) {
    const double r = p.tau_kPa - p.sigma_z_kPa * fit.tan_phi;
    fit.residuals.push_back(r);
    if (p.sigma_z_kPa > 0 && std::isfinite(p.tau_kPa)) rss += r * r;
  }
  const int dof = n - 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  fit.residual_sd = dof > 0 ? std::sqrt(rss / dof) : nan;
  fit.se_tan_phi = dof > 0 ? fit.residual_sd / std::sqrt(sxx) : nan;
  constexpr double deg = 180.0 / std::numbers::pi;
  fit.phi_deg = std::atan(fit.tan_phi) * deg;
  fit.se_phi_deg = fit.se_tan_phi / (1.0 + fit.tan_phi * fit.tan_phi) * deg;
  return fit;
}

StressPoint peak_point(std::span<const double> tau_kPa, std::span<const double> sigma_z_kPa,
                       double min_sigma_fraction) {
  StressPoint best;
  best.kind = "peak";
  const size_t n = std::min(tau_kPa.size(), sigma_z_kPa.size());
  double s_max = 0;
  for (size_t i = 0; i < n; ++i) s_max = std::max(s_max, sigma_z_kPa[i]);
  double best_ratio = -1;
  for (size_t i = 0; i < n; ++i) {
    if (!(sigma_z_kPa[i] > 0) || sigma_z_kPa[i] < min_sigma_fraction * s_max) continue;
    const double ratio = std::abs(tau_kPa[i]) / sigma_z_kPa[i];
    if (ratio > best_ratio) {
      best_ratio = ratio;
      best.sigma_z_kPa = sigma_z_kPa[i];
      best.tau_kPa = std::abs(tau_kPa[i]);
    }
  }
  return best;
}

}  // namespace shearlab::analysis
