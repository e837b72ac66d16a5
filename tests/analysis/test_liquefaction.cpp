// Cycles to liquefaction per criterion on synthetic histories whose answer is analytic.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/liquefaction.h"
#include "core/errors.h"

using namespace shearlab::analysis;

namespace {
constexpr int kPerCycle = 100;  // samples per cycle
constexpr double kSpacing = 1.0 / kPerCycle;

// Triangle-wave strain whose extremes sit at N_j = 0.25 + 0.5 j with value (-1)^j A_j and
// amplitude growing linearly, A_j = 0.005 + 0.003 j; r_u = min(1, (N / 8)^2).
struct Synthetic {
  std::vector<double> cycle, gamma, r_u, tau, sigma;
  CyclicHistory history() const { return {cycle, gamma, r_u, tau, sigma}; }
};

double amplitude(int j) { return 0.005 + 0.003 * j; }
double extreme(int j) { return (j % 2 == 0 ? 1.0 : -1.0) * amplitude(j); }

double triangle_gamma(double n) {
  if (n < 0.25) return extreme(0) * n / 0.25;
  const int j = static_cast<int>(std::floor((n - 0.25) / 0.5));
  const double nj = 0.25 + 0.5 * j;
  return extreme(j) + (extreme(j + 1) - extreme(j)) * (n - nj) / 0.5;
}

// Stress-controlled path: tau = 24 sin(2 pi N) kPa, sigma'_z = 200 (1 - N / 10) kPa.
Synthetic make(int cycles = 20) {
  Synthetic s;
  for (int i = 0; i <= cycles * kPerCycle; ++i) {
    const double n = i * kSpacing;
    s.cycle.push_back(n);
    s.gamma.push_back(triangle_gamma(n));
    s.r_u.push_back(std::min(1.0, (n / 8) * (n / 8)));
    s.tau.push_back(24.0 * std::sin(2 * std::numbers::pi * n));
    s.sigma.push_back(200.0 * (1 - n / 10));
  }
  return s;
}
}  // namespace

TEST(CyclesToLiquefaction, double_amplitude_gives_the_analytic_fractional_cycle) {
  // A_10 + A_11 = 0.073 < 7.5 % <= A_11 + A_12 = 0.079: reached on the half cycle that
  // leaves the trough -A_11 at N = 5.75, after 0.075 / 0.079 of it. Tolerance: one sample.
  const auto s = make();
  const auto n = cycles_to_liquefaction(s.history(), LiquefactionCriterion::gamma_da_7_5);
  ASSERT_TRUE(n);
  EXPECT_NEAR(*n, 5.75 + 0.5 * 0.075 / 0.079, kSpacing);
}

TEST(CyclesToLiquefaction, single_amplitude_gives_the_analytic_fractional_cycle) {
  // |gamma| first reaches 3.75 % going from +A_10 = 0.035 down to -A_11 = -0.038.
  const auto s = make();
  const auto n = cycles_to_liquefaction(s.history(), LiquefactionCriterion::gamma_sa_3_75);
  ASSERT_TRUE(n);
  EXPECT_NEAR(*n, 5.25 + 0.5 * (0.035 + 0.0375) / 0.073, 1e-9);  // piecewise linear: exact
}

TEST(CyclesToLiquefaction, pore_pressure_ratio_gives_the_analytic_fractional_cycle) {
  const auto s = make();
  const auto n = cycles_to_liquefaction(s.history(), LiquefactionCriterion::ru_0_95);
  ASSERT_TRUE(n);
  EXPECT_NEAR(*n, 8 * std::sqrt(0.95), 1e-4);  // chord error of a parabola at this spacing
}

TEST(CyclesToLiquefaction, failure_line_gives_the_first_touch_of_the_line) {
  // g(N) = 24 sin(2 pi N) - 0.6 * 200 (1 - N/10) first crosses zero in (8, 8.25);
  // the reference root is found by bisection on the analytic g.
  auto g = [](double n) {
    return 24.0 * std::sin(2 * std::numbers::pi * n) - 120.0 * (1 - n / 10);
  };
  double lo = 8.0, hi = 8.25;
  for (int i = 0; i < 100; ++i) (g(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const auto s = make();
  LiquefactionOptions opt;
  opt.tan_phi = 0.6;
  const auto n = cycles_to_liquefaction(s.history(), LiquefactionCriterion::failure_line, opt);
  ASSERT_TRUE(n);
  EXPECT_NEAR(*n, lo, 1e-3);
}

TEST(CyclesToLiquefaction, criterion_never_met_gives_no_cycle_count) {
  const auto s = make(4);  // amplitude stays below 3.75 % and r_u below 0.95
  for (auto c : {LiquefactionCriterion::gamma_da_7_5, LiquefactionCriterion::gamma_sa_3_75,
                 LiquefactionCriterion::ru_0_95}) {
    EXPECT_FALSE(cycles_to_liquefaction(s.history(), c)) << criterion_name(c);
  }
}

TEST(CyclesToLiquefaction, failure_line_without_a_fitted_line_is_an_input_error) {
  const auto s = make(2);
  EXPECT_THROW(cycles_to_liquefaction(s.history(), LiquefactionCriterion::failure_line),
               shearlab::InputError);
}

TEST(LiquefactionCriterion, names_round_trip_and_unknown_names_list_the_allowed) {
  for (const auto& info : kLiquefactionCriteria)
    EXPECT_EQ(parse_criterion(info.name, "campaign.json", "analysis.liquefaction"), info.criterion);
  try {
    parse_criterion("gamma_da_5", "campaign.json", "analysis.liquefaction");
    FAIL();
  } catch (const shearlab::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("campaign.json"), std::string::npos) << m;
    EXPECT_NE(m.find("ru_0.95"), std::string::npos) << m;
  }
}

TEST(DoubleAmplitude, is_peak_to_peak_over_the_last_cycle) {
  const std::vector<double> cyc{0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5};
  const std::vector<double> g{0, 1, 0, -2, 0, 3, 0};
  const auto da = double_amplitude_strain(cyc, g);
  EXPECT_DOUBLE_EQ(da[3], 3.0);
  EXPECT_DOUBLE_EQ(da[5], 5.0);
  EXPECT_DOUBLE_EQ(da[6], 5.0);  // window (0.5, 1.5]: -2 .. 3
}

TEST(DoubleAmplitude, a_gap_in_the_strain_does_not_hide_the_window_extremes) {
  // gamma = 0.05 sin(2 pi N), 20 samples a cycle, one sample lost (NaN): the window's
  // peak to peak stays 0.1 once a cycle has passed, the gap itself reads NaN.
  std::vector<double> cyc, g;
  for (int i = 0; i <= 60; ++i) {
    cyc.push_back(i / 20.0);
    g.push_back(i == 3 ? std::nan("") : 0.05 * std::sin(2 * std::numbers::pi * i / 20.0));
  }
  const auto da = double_amplitude_strain(cyc, g);
  EXPECT_TRUE(std::isnan(da[3]) || da[3] >= 0);
  for (int i = 20; i <= 60; ++i) EXPECT_NEAR(da[i], 0.1, 1e-12) << "sample " << i;
}
