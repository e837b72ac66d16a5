#include <gtest/gtest.h>

#include <numbers>

#include "engine/protocols/loading_rate.h"

using namespace shearlab::engine;

TEST(LoadingRate, inertial_number_matches_its_definition) {
  // I = gamma_dot d50 sqrt(rho / sigma): 0.1 * 1.5e-3 * sqrt(2650 / 2e5)
  EXPECT_NEAR(inertial_number(0.1, 1.5e-3, 2650, 2e5), 0.1 * 1.5e-3 * std::sqrt(2650.0 / 2e5), 1e-18);
}

TEST(LoadingRate, automatic_drained_rate_sits_at_half_the_limit) {
  const double rate = automatic_strain_rate(1e-4, 1.5e-3, 2650, 2e5, false);
  EXPECT_NEAR(inertial_number(rate, 1.5e-3, 2650, 2e5), 0.5e-4, 1e-15);
}

TEST(LoadingRate, automatic_undrained_rate_keeps_the_limit_down_to_the_stress_floor) {
  const double rate = automatic_strain_rate(1e-4, 1.5e-3, 2650, 2e5, true);
  EXPECT_NEAR(inertial_number(rate, 1.5e-3, 2650, 0.25 * 2e5), 0.5e-4, 1e-15);
}

TEST(LoadingRate, cyclic_period_gives_the_peak_rate_for_the_expected_amplitude) {
  const double g = 50e6;
  const double t = automatic_cyclic_period(1e-4, 1.5e-3, 2650, 2e5, 0.12, g);
  const double amplitude = 4.0 * 0.12 * 2e5 / g;
  const double peak_rate = 2 * std::numbers::pi * amplitude / t;
  EXPECT_NEAR(inertial_number(peak_rate, 1.5e-3, 2650, 0.25 * 2e5), 0.5e-4, 1e-15);
}
