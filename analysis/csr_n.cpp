#include "analysis/csr_n.h"

#include <cmath>

#include "analysis/least_squares.h"
#include "core/errors.h"

namespace shearlab::analysis {

double CsrNFit::csr_at(double n_cycles) const { return a * std::pow(n_cycles, -b); }
double CsrNFit::cycles_at(double csr) const { return std::pow(csr / a, -1.0 / b); }

CsrNFit fit_csr_n(std::span<const CsrPoint> points) {
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = points[i];
    if (!(p.n_liq > 0) || !(p.csr > 0))
      throw RuntimeError("CSR-N fit: " + p.test_id + " has N_liq or CSR <= 0");
    X(i, 0) = 1.0;
    X(i, 1) = -std::log(p.n_liq);
    y(i) = std::log(p.csr);
  }
  const LinearFit lf = linear_least_squares(X, y, "CSR-N fit");
  CsrNFit fit;
  fit.a = std::exp(lf.coef(0));
  fit.b = lf.coef(1);
  fit.se_ln_a = lf.standard_error(0);
  fit.se_a = fit.a * fit.se_ln_a;
  fit.se_b = lf.standard_error(1);
  fit.n = static_cast<int>(n);
  fit.residuals.assign(lf.residuals.data(), lf.residuals.data() + n);
  fit.residual_sd = lf.residual_sd;
  return fit;
}

}  // namespace shearlab::analysis
