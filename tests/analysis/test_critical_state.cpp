// Critical state line (paper eq. 1) and end-state detection against synthetic data with
// known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/critical_state.h"
#include "analysis/state_parameter.h"
#include "core/errors.h"

using namespace shearlab::analysis;

namespace {
// The paper's DEM values (sec. 3.2) as the truth behind the synthetic end states.
constexpr double kGamma = 0.805;
constexpr double kSlope = -0.0108;

std::vector<CslPoint> end_states(double noise_sd, unsigned seed, double exponent = 0.7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  std::vector<CslPoint> pts;
  for (double s : {50.0, 100.0, 150.0, 200.0, 300.0, 400.0}) {
    for (int k = 0; k < 2; ++k) {
      const double e = kGamma + kSlope * std::pow(s / 100.0, exponent) + noise(rng);
      CslPoint p;
      p.test_id = std::to_string(pts.size());
      p.sigma_z_kPa = s;
      p.e = e;
      pts.push_back(p);
    }
  }
  return pts;
}
}  // namespace

TEST(CriticalStateLine, fit_of_exact_end_states_recovers_Gamma_and_gamma) {
  const auto fit = fit_critical_state_line(end_states(0.0, 1));
  EXPECT_NEAR(fit.line.Gamma, kGamma, 1e-12);
  EXPECT_NEAR(fit.line.gamma, kSlope, 1e-12);
  EXPECT_EQ(fit.n, 12);
  for (double r : fit.residuals) EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(CriticalStateLine, fit_of_noisy_end_states_is_within_three_standard_errors) {
  const auto fit = fit_critical_state_line(end_states(0.002, 7));
  EXPECT_GT(fit.se_Gamma, 0.0);
  EXPECT_GT(fit.se_gamma, 0.0);
  EXPECT_LT(std::abs(fit.line.Gamma - kGamma), 3 * fit.se_Gamma);
  EXPECT_LT(std::abs(fit.line.gamma - kSlope), 3 * fit.se_gamma);
  EXPECT_NEAR(fit.residual_sd, 0.002, 0.0015);
}

TEST(CriticalStateLine, standard_errors_cover_the_truth_at_the_nominal_rate) {
  // 400 replicates: with 10 degrees of freedom, |error| <= 1 se about 66 % of the time,
  // <= 2 se about 93 %; the bands below are 4 binomial sigmas wide.
  int in1_G = 0, in1_g = 0, in2_G = 0, in2_g = 0;
  const int reps = 400;
  for (int r = 0; r < reps; ++r) {
    const auto fit = fit_critical_state_line(end_states(0.002, 100 + static_cast<unsigned>(r)));
    const double zG = std::abs(fit.line.Gamma - kGamma) / fit.se_Gamma;
    const double zg = std::abs(fit.line.gamma - kSlope) / fit.se_gamma;
    in1_G += zG <= 1, in1_g += zg <= 1, in2_G += zG <= 2, in2_g += zg <= 2;
  }
  for (int c : {in1_G, in1_g}) {
    EXPECT_GT(c, 0.56 * reps);
    EXPECT_LT(c, 0.76 * reps);
  }
  for (int c : {in2_G, in2_g}) {
    EXPECT_GT(c, 0.88 * reps);
    EXPECT_LT(c, 0.98 * reps);
  }
}

TEST(CriticalStateLine, free_exponent_fit_recovers_the_exponent) {
  const auto exact = fit_critical_state_line_free_exponent(end_states(0.0, 1, 0.7), 1.0);
  EXPECT_NEAR(exact.line.exponent, 0.7, 1e-6);
  EXPECT_NEAR(exact.line.Gamma, kGamma, 1e-6);
  EXPECT_NEAR(exact.line.gamma, kSlope, 1e-6);
  const auto noisy = fit_critical_state_line_free_exponent(end_states(0.0005, 3, 0.7));
  EXPECT_TRUE(noisy.free_exponent);
  EXPECT_LT(std::abs(noisy.line.exponent - 0.7), 3 * noisy.se_exponent);
}

TEST(CriticalStateLine, fit_needs_two_distinct_stresses) {
  std::vector<CslPoint> pts{{"a", 100, 0.79}, {"b", 100, 0.80}};
  EXPECT_THROW(fit_critical_state_line(pts), shearlab::RuntimeError);
  pts.push_back({"c", 200, 0.78});
  EXPECT_NO_THROW(fit_critical_state_line(pts));
  EXPECT_THROW(fit_critical_state_line_free_exponent(pts), shearlab::RuntimeError);
}

TEST(StateParameter, is_e0_minus_the_critical_void_ratio_at_sigma_z0) {
  const CriticalStateLine csl{kGamma, kSlope, 0.7};
  // e_cs(200) = 0.805 - 0.0108 * 2^0.7 = 0.787454...
  EXPECT_NEAR(state_parameter(0.74, 200.0, csl), 0.74 - (0.805 - 0.0108 * std::pow(2.0, 0.7)),
              1e-15);
  EXPECT_NEAR(state_parameter(0.75, 100.0, csl), 0.75 - 0.805 + 0.0108, 1e-15);
}

namespace {
struct Path {
  std::vector<double> gamma, tau, sigma, e;
};
// Drained monotonic path that approaches a steady state exponentially in gamma.
Path drained_path(double gamma_end, double e_rate = 0.0) {
  Path p;
  for (int i = 0; i <= 400; ++i) {
    const double g = gamma_end * i / 400.0;
    p.gamma.push_back(g);
    p.sigma.push_back(100.0);
    p.tau.push_back(100.0 * 0.6 * (1 - std::exp(-g / 0.02)));
    p.e.push_back(0.70 + 0.05 * (1 - std::exp(-g / 0.03)) + e_rate * g);
  }
  return p;
}
}  // namespace

TEST(EndState, steady_tail_is_detected_with_its_mean_state) {
  const auto p = drained_path(0.25);
  const auto s = detect_end_state(p.gamma, p.tau, p.sigma, p.e);
  EXPECT_TRUE(s.reached) << s.reason;
  EXPECT_NEAR(s.e, 0.75, 1e-4);
  EXPECT_NEAR(s.stress_ratio, 0.6, 1e-4);
  EXPECT_NEAR(s.sigma_z_kPa, 100.0, 1e-12);
  EXPECT_NEAR(s.gamma_from, 0.20, 1e-3);
}

TEST(EndState, still_hardening_path_is_not_critical_and_says_why) {
  const auto p = drained_path(0.06);
  const auto s = detect_end_state(p.gamma, p.tau, p.sigma, p.e);
  EXPECT_FALSE(s.reached);
  EXPECT_NE(s.reason.find("stress ratio"), std::string::npos) << s.reason;
  const auto dilating = drained_path(0.25, 0.1);  // e still rising by 0.005 over the window
  const auto d = detect_end_state(dilating.gamma, dilating.tau, dilating.sigma, dilating.e);
  EXPECT_FALSE(d.reached);
  EXPECT_NE(d.reason.find("void ratio"), std::string::npos) << d.reason;
  EXPECT_EQ(d.reason.find("stress ratio"), std::string::npos) << d.reason;
}

TEST(EndState, test_shorter_than_the_window_is_not_critical) {
  const auto p = drained_path(0.03);
  const auto s = detect_end_state(p.gamma, p.tau, p.sigma, p.e);
  EXPECT_FALSE(s.reached);
  EXPECT_NE(s.reason.find("window"), std::string::npos) << s.reason;
}

TEST(CriticalStateLine, stresses_a_round_off_apart_are_not_distinct) {
  // window means at 199.9 and 200.1 kPa would give a line of pure noise
  const std::vector<CslPoint> pts{{"a", 199.9, 0.80}, {"b", 200.1, 0.79}};
  EXPECT_THROW(fit_critical_state_line(pts), shearlab::RuntimeError);
}

TEST(EndState, a_series_ending_on_a_gap_is_judged_up_to_its_last_strain) {
  auto p = drained_path(0.25);
  const auto whole = detect_end_state(p.gamma, p.tau, p.sigma, p.e);
  for (auto* v : {&p.gamma, &p.tau, &p.sigma, &p.e}) v->push_back(std::nan(""));
  const auto s = detect_end_state(p.gamma, p.tau, p.sigma, p.e);
  EXPECT_TRUE(s.reached) << s.reason;
  EXPECT_DOUBLE_EQ(s.e, whole.e);
  EXPECT_DOUBLE_EQ(s.gamma_to, whole.gamma_to);
  std::vector<double> gaps(5, std::nan(""));
  EXPECT_FALSE(detect_end_state(gaps, gaps, gaps, gaps).reached);
}
