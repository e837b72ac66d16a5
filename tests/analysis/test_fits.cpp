// Failure line and CSR-N fits against synthetic data with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/csr_n.h"
#include "analysis/failure_line.h"
#include "core/errors.h"

using namespace shearlab::analysis;

namespace {
std::vector<StressPoint> points_on_line(double phi_deg, double noise_kPa, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_kPa);
  const double t = std::tan(phi_deg * std::numbers::pi / 180);
  std::vector<StressPoint> pts;
  for (double s : {20.0, 50.0, 80.0, 100.0, 140.0, 200.0, 260.0})
    pts.push_back({"x", "peak", s, t * s + noise(rng)});
  return pts;
}

std::vector<CsrPoint> csr_points(double a, double b, double ln_noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, ln_noise);
  std::vector<CsrPoint> pts;
  for (double n : {2.5, 4.0, 7.0, 12.0, 25.0, 48.0})
    pts.push_back({"c", n, a * std::pow(n, -b) * std::exp(noise(rng))});
  return pts;
}
}  // namespace

TEST(FailureLine, exact_points_give_phi) {
  const auto fit = fit_failure_line(points_on_line(31.0, 0.0, 1));
  EXPECT_NEAR(fit.phi_deg, 31.0, 1e-10);
  EXPECT_NEAR(fit.se_phi_deg, 0.0, 1e-8);
}

TEST(FailureLine, noisy_points_give_phi_within_three_standard_errors) {
  const auto fit = fit_failure_line(points_on_line(31.0, 2.0, 5));
  EXPECT_GT(fit.se_phi_deg, 0.0);
  EXPECT_LT(std::abs(fit.phi_deg - 31.0), 3 * fit.se_phi_deg);
  EXPECT_EQ(fit.n, 7);
}

TEST(FailureLine, peak_is_the_largest_stress_ratio_away_from_zero_stress) {
  // an undrained path that liquefies: the ratio at sigma ~ 0 must not count as the peak
  const std::vector<double> sigma{200, 150, 100, 60, 1.0};
  const std::vector<double> tau{0, 60, 55, 36, 0.9};
  const auto p = peak_point(tau, sigma);
  EXPECT_DOUBLE_EQ(p.sigma_z_kPa, 60);
  EXPECT_DOUBLE_EQ(p.tau_kPa, 36);
}

TEST(CsrN, exact_points_recover_a_and_b) {
  const auto fit = fit_csr_n(csr_points(0.25, 0.34, 0.0, 1));
  EXPECT_NEAR(fit.a, 0.25, 1e-12);
  EXPECT_NEAR(fit.b, 0.34, 1e-12);
  EXPECT_NEAR(fit.cycles_at(fit.csr_at(9.0)), 9.0, 1e-9);
}

TEST(CsrN, noisy_points_recover_a_and_b_within_three_standard_errors) {
  const auto fit = fit_csr_n(csr_points(0.25, 0.34, 0.04, 11));
  EXPECT_LT(std::abs(fit.a - 0.25), 3 * fit.se_a);
  EXPECT_LT(std::abs(fit.b - 0.34), 3 * fit.se_b);
  EXPECT_NEAR(fit.residual_sd, 0.04, 0.035);
}

TEST(CsrN, standard_error_of_b_covers_the_truth_at_the_nominal_rate) {
  int within = 0;
  const int reps = 400;
  for (int r = 0; r < reps; ++r) {
    const auto fit = fit_csr_n(csr_points(0.25, 0.34, 0.04, 1000 + static_cast<unsigned>(r)));
    within += std::abs(fit.b - 0.34) <= fit.se_b;
  }
  // 4 degrees of freedom: P(|t| <= 1) = 0.626; band of 4 binomial sigmas
  EXPECT_GT(within, 0.53 * reps);
  EXPECT_LT(within, 0.73 * reps);
}

TEST(CsrN, needs_two_distinct_cycle_counts) {
  std::vector<CsrPoint> pts{{"a", 5, 0.12}, {"b", 5, 0.10}};
  EXPECT_THROW(fit_csr_n(pts), shearlab::RuntimeError);
  pts[0].n_liq = 0;
  EXPECT_THROW(fit_csr_n(pts), shearlab::RuntimeError);
}
