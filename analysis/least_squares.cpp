#include "analysis/least_squares.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"

namespace shearlab::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd scaled_inverse(const Eigen::MatrixXd& normal, double s2, int dof) {
  const auto p = normal.rows();
  if (dof <= 0) return Eigen::MatrixXd::Constant(p, p, kNaN);
  return s2 * normal.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
}
}  // namespace

double LinearFit::standard_error(int i) const { return std::sqrt(covariance(i, i)); }
double NonlinearFit::standard_error(int i) const { return std::sqrt(covariance(i, i)); }

LinearFit linear_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                               const char* what) {
  if (X.rows() < X.cols()) {
    throw RuntimeError(std::string(what) + ": needs at least " + std::to_string(X.cols()) +
                       " points, got " + std::to_string(X.rows()));
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < X.cols()) {
    throw RuntimeError(std::string(what) + ": the points do not determine the fit (rank " +
                       std::to_string(qr.rank()) + " < " + std::to_string(X.cols()) + ")");
  }
  LinearFit fit;
  fit.coef = qr.solve(y);
  fit.residuals = y - X * fit.coef;
  fit.rss = fit.residuals.squaredNorm();
  fit.dof = static_cast<int>(X.rows() - X.cols());
  const double s2 = fit.dof > 0 ? fit.rss / fit.dof : kNaN;
  fit.residual_sd = std::sqrt(s2);
  fit.covariance = scaled_inverse(X.transpose() * X, s2, fit.dof);
  return fit;
}

NonlinearFit levenberg_marquardt(const ResidualFunction& residual, const JacobianFunction& jacobian,
                                 Eigen::VectorXd p, const char* what, int max_iterations) {
  Eigen::VectorXd r = residual(p);
  if (r.size() < p.size()) {
    throw RuntimeError(std::string(what) + ": needs at least " + std::to_string(p.size()) +
                       " points, got " + std::to_string(r.size()));
  }
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  NonlinearFit fit;
  for (int it = 0; it < max_iterations; ++it) {
    fit.iterations = it + 1;
    const Eigen::MatrixXd J = jacobian(p);
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    // Marquardt's scaling by diag(A) keeps the step sensible when parameters differ in scale.
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      Eigen::MatrixXd damped = A;
      damped.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = damped.ldlt().solve(-g);
      const Eigen::VectorXd trial = p + step;
      const Eigen::VectorXd r_trial = residual(trial);
      const double c_trial = r_trial.squaredNorm();
      if (std::isfinite(c_trial) && c_trial < cost) {
        const bool small =
            step.norm() <= 1e-12 * (p.norm() + 1e-12) || cost - c_trial <= 1e-15 * (cost + 1e-300);
        p = trial;
        r = r_trial;
        cost = c_trial;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        if (small) fit.converged = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) {
      fit.converged = true;  // no downhill step left: a (local) minimum
    }
    if (fit.converged) break;
    if (g.lpNorm<Eigen::Infinity>() < 1e-14) {
      fit.converged = true;
      break;
    }
  }
  fit.params = p;
  fit.residuals = r;
  fit.rss = cost;
  fit.dof = static_cast<int>(r.size() - p.size());
  const Eigen::MatrixXd J = jacobian(p);
  const double s2 = fit.dof > 0 ? cost / fit.dof : kNaN;
  fit.covariance = scaled_inverse(J.transpose() * J, s2, fit.dof);
  return fit;
}

}  // namespace shearlab::analysis
