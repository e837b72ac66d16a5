#pragma once
#include <Eigen/Dense>
#include <functional>

namespace shearlab::analysis {

// Ordinary least squares y = X beta with the classical standard errors: the covariance is
// s^2 (X^T X)^-1 with s^2 = RSS / (n - p). With n == p the fit is exact and the
// covariance is NaN (no degrees of freedom left to estimate the scatter).
struct LinearFit {
  Eigen::VectorXd coef;
  Eigen::MatrixXd covariance;
  Eigen::VectorXd residuals;  // y - X beta
  double rss = 0.0;
  int dof = 0;
  double residual_sd = 0.0;  // sqrt(RSS / dof), NaN when dof == 0
  double standard_error(int i) const;
};

// Throws RuntimeError when X has fewer rows than columns or is rank deficient
// (`what` names the fit in the message).
LinearFit linear_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                               const char* what);

// Levenberg-Marquardt for r(p) = model(p) - data, with an analytic Jacobian.
// Standard errors from s^2 (J^T J)^-1 at the solution (the linearised covariance).
struct NonlinearFit {
  Eigen::VectorXd params;
  Eigen::MatrixXd covariance;
  Eigen::VectorXd residuals;
  double rss = 0.0;
  int dof = 0;
  int iterations = 0;
  bool converged = false;
  double standard_error(int i) const;
};

using ResidualFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& p)>;
using JacobianFunction = std::function<Eigen::MatrixXd(const Eigen::VectorXd& p)>;

NonlinearFit levenberg_marquardt(const ResidualFunction& residual, const JacobianFunction& jacobian,
                                 Eigen::VectorXd start, const char* what, int max_iterations = 200);

}  // namespace shearlab::analysis
