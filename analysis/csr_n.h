#pragma once
#include <span>
#include <string>
#include <vector>

namespace shearlab::analysis {

struct CsrPoint {
  std::string test_id;
  double n_liq = 0;  // cycles to liquefaction (> 0)
  double csr = 0;    // cyclic stress ratio tau_cyc / sigma'_z0
};

// CSR = a N^-b, fitted as ln CSR = ln a - b ln N by linear least squares (paper Fig. 9).
struct CsrNFit {
  double a = 0, b = 0;
  double se_ln_a = 0, se_a = 0, se_b = 0;  // se_a = a se_ln_a (delta method)
  int n = 0;
  std::vector<double> residuals;  // ln CSR - ln(a N^-b)
  double residual_sd = 0;         // in ln CSR
  double csr_at(double n_cycles) const;
  double cycles_at(double csr) const;
};

// Throws RuntimeError with fewer than two points of distinct N or non-positive values.
CsrNFit fit_csr_n(std::span<const CsrPoint> points);

}  // namespace shearlab::analysis
