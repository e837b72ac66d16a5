#include "analysis/critical_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/least_squares.h"
#include "core/errors.h"

namespace shearlab::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0 ? sxy / sxx : 0.0;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? kNaN : s / static_cast<double>(v.size());
}

double normalised_stress(double sigma_z_kPa) { return sigma_z_kPa / 100.0; }

// End states are window means, never exactly equal: two stresses count as one unless they
// differ by more than kDistinctStress of the lower (a line through 199.9 and 200.1 kPa
// would be all round-off).
constexpr double kDistinctStress = 0.05;

int distinct_stresses(std::span<const CslPoint> points) {
  std::vector<double> s;
  for (const auto& p : points) s.push_back(p.sigma_z_kPa);
  std::sort(s.begin(), s.end());
  int n = 0;
  double from = 0;
  for (double x : s) {
    if (n == 0 || x > from * (1 + kDistinctStress)) {
      ++n;
      from = x;
    }
  }
  return n;
}

void check_points(std::span<const CslPoint> points, int min_distinct, const char* what) {
  for (const auto& p : points) {
    if (!(p.sigma_z_kPa > 0) || !std::isfinite(p.e)) {
      throw RuntimeError(std::string(what) + ": end state of " + p.test_id +
                         " has sigma'_z <= 0 or no void ratio");
    }
  }
  if (distinct_stresses(points) < min_distinct) {
    throw RuntimeError(std::string(what) + ": needs end states at " + std::to_string(min_distinct) +
                       " or more distinct sigma'_z (more than 5 % apart), got " +
                       std::to_string(distinct_stresses(points)));
  }
}
}  // namespace

double CriticalStateLine::e_cs(double sigma_z_kPa) const {
  return Gamma + gamma * std::pow(normalised_stress(sigma_z_kPa), exponent);  // paper eq. 1
}

EndState detect_end_state(std::span<const double> gamma, std::span<const double> tau_kPa,
                          std::span<const double> sigma_z_kPa, std::span<const double> e,
                          const SteadyStateCriteria& c) {
  EndState s;
  const size_t n = gamma.size();
  if (n == 0 || tau_kPa.size() != n || sigma_z_kPa.size() != n || e.size() != n) {
    s.reason = "series empty or of unequal length";
    return s;
  }
  // The window ends at the last sample with a strain: a series may end on a gap (NaN).
  size_t last = n;
  while (last > 0 && !std::isfinite(gamma[last - 1])) --last;
  if (last == 0) {
    s.reason = "no finite shear strain in the series";
    return s;
  }
  const double g_end = std::abs(gamma[last - 1]);
  double g_max = 0;
  for (double g : gamma)
    if (std::isfinite(g)) g_max = std::max(g_max, std::abs(g));
  if (g_max < c.window_gamma) {
    std::ostringstream m;
    m << "sheared only to gamma = " << g_max << ", less than the window " << c.window_gamma;
    s.reason = m.str();
    return s;
  }
  std::vector<double> g, ratio, ez, sz, tz;
  for (size_t i = 0; i < last; ++i) {
    if (std::abs(gamma[i]) >= g_end - c.window_gamma) {  // false for a NaN strain
      g.push_back(std::abs(gamma[i]));
      ratio.push_back(sigma_z_kPa[i] > 0 ? std::abs(tau_kPa[i]) / sigma_z_kPa[i] : kNaN);
      ez.push_back(e[i]);
      sz.push_back(sigma_z_kPa[i]);
      tz.push_back(std::abs(tau_kPa[i]));
    }
  }
  s.gamma_from = g.front();
  s.gamma_to = g.back();
  if (static_cast<int>(g.size()) < c.min_samples) {
    s.reason = "only " + std::to_string(g.size()) + " samples in the last strain window";
    return s;
  }
  s.e = mean(ez);
  s.sigma_z_kPa = mean(sz);
  s.tau_kPa = mean(tz);
  s.stress_ratio = mean(ratio);
  const double width = s.gamma_to - s.gamma_from;
  s.stress_ratio_change = std::abs(slope(g, ratio)) * width;
  s.e_change = std::abs(slope(g, ez)) * width;
  s.sigma_z_relative_change =
      s.sigma_z_kPa > 0 ? std::abs(slope(g, sz)) * width / s.sigma_z_kPa : kNaN;
  std::ostringstream why;
  if (!std::isfinite(s.stress_ratio) || !(s.sigma_z_kPa > 0)) why << "sigma'_z reached zero; ";
  if (!(s.stress_ratio_change <= c.max_stress_ratio_change))
    why << "stress ratio still changing by " << s.stress_ratio_change << " (> "
        << c.max_stress_ratio_change << "); ";
  if (!(s.e_change <= c.max_e_change))
    why << "void ratio still changing by " << s.e_change << " (> " << c.max_e_change << "); ";
  if (!(s.sigma_z_relative_change <= c.max_sigma_z_relative_change))
    why << "sigma'_z still changing by " << 100 * s.sigma_z_relative_change << " % (> "
        << 100 * c.max_sigma_z_relative_change << " %); ";
  s.reason = why.str();
  if (!s.reason.empty()) s.reason.resize(s.reason.size() - 2);
  s.reached = s.reason.empty();
  return s;
}

CslFit fit_critical_state_line(std::span<const CslPoint> points, double exponent) {
  const char* what = "critical state line fit";
  check_points(points, 2, what);
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    X(i, 0) = 1.0;
    X(i, 1) = std::pow(normalised_stress(points[i].sigma_z_kPa), exponent);
    y(i) = points[i].e;
  }
  const LinearFit lf = linear_least_squares(X, y, what);
  CslFit fit;
  fit.line = {lf.coef(0), lf.coef(1), exponent};
  fit.se_Gamma = lf.standard_error(0);
  fit.se_gamma = lf.standard_error(1);
  fit.se_exponent = kNaN;
  fit.n = static_cast<int>(n);
  fit.residuals.assign(lf.residuals.data(), lf.residuals.data() + n);
  fit.residual_sd = lf.residual_sd;
  return fit;
}

CslFit fit_critical_state_line_free_exponent(std::span<const CslPoint> points,
                                             double start_exponent) {
  const char* what = "critical state line fit with a free exponent";
  check_points(points, 3, what);
  const CslFit start = fit_critical_state_line(points, start_exponent);
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::VectorXd x(n), e(n);
  for (Eigen::Index i = 0; i < n; ++i)
    x(i) = normalised_stress(points[i].sigma_z_kPa), e(i) = points[i].e;
  auto residual = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
    return (p(0) + p(1) * x.array().pow(p(2))).matrix() - e;
  };
  auto jacobian = [&](const Eigen::VectorXd& p) -> Eigen::MatrixXd {
    Eigen::MatrixXd J(n, 3);
    const Eigen::ArrayXd xp = x.array().pow(p(2));
    J.col(0).setOnes();
    J.col(1) = xp.matrix();
    J.col(2) = (p(1) * xp * x.array().log()).matrix();
    return J;
  };
  Eigen::VectorXd p0(3);
  p0 << start.line.Gamma, start.line.gamma, start_exponent;
  const NonlinearFit nf = levenberg_marquardt(residual, jacobian, p0, what);
  if (!nf.converged) throw RuntimeError(std::string(what) + ": did not converge");
  CslFit fit;
  fit.line = {nf.params(0), nf.params(1), nf.params(2)};
  fit.se_Gamma = nf.standard_error(0);
  fit.se_gamma = nf.standard_error(1);
  fit.se_exponent = nf.standard_error(2);
  fit.free_exponent = true;
  fit.n = static_cast<int>(n);
  fit.residuals.assign(nf.residuals.data(), nf.residuals.data() + n);
  for (double& r : fit.residuals) r = -r;  // e - e_cs, as for the fixed-exponent fit
  fit.residual_sd = nf.dof > 0 ? std::sqrt(nf.rss / nf.dof) : kNaN;
  return fit;
}

}  // namespace shearlab::analysis
