// summary.json's peak and critical states on made-up stress paths.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/measure/path_states.h"

using namespace shearlab::engine;

namespace {
// A path to gamma 0.25 whose specimen stress ratio settles at 0.55 and whose e and sigma'_z
// follow the functions given.
template <class E, class S>
std::vector<SeriesRow> path(E e_of, S sigma_of) {
  std::vector<SeriesRow> rows;
  for (int i = 0; i <= 250; ++i) {
    SeriesRow r;
    r.gamma = 0.001 * i;
    r.sigma_z_specimen_kPa = r.sigma_z_top_kPa = sigma_of(r.gamma);
    r.tau_specimen_kPa = r.tau_top_kPa = 0.55 * r.sigma_z_specimen_kPa * (1 - std::exp(-r.gamma / 0.01));
    r.e = e_of(r.gamma);
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST(CriticalState, a_drained_path_steady_over_the_last_5_percent_is_critical) {
  const auto rows = path([](double g) { return 0.80 + 0.05 * (1 - std::exp(-g / 0.03)); },
                         [](double) { return 200.0; });
  const auto c = critical_state(rows);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->stress_ratio, 0.55, 1e-6);
  EXPECT_NEAR(c->e, 0.85, 1e-3);
  EXPECT_DOUBLE_EQ(c->sigma_z_kPa, 200.0);
}

TEST(CriticalState, a_constant_volume_path_whose_effective_stress_still_rises_is_not) {
  // e is flat by construction and the ratio steady, but sigma'_z climbs 19 % over the
  // window (the demo's SS-U-200 at gamma 0.2-0.25): no critical state yet.
  const auto rows = path([](double) { return 0.70; }, [](double g) { return 1000.0 * std::exp(3.5 * g); });
  EXPECT_FALSE(critical_state(rows));
  const auto levelled = path([](double) { return 0.70; }, [](double g) { return 4000.0 + 100 * g; });
  EXPECT_TRUE(critical_state(levelled));
}

TEST(PeakState, rows_near_zero_effective_stress_carry_no_peak) {
  // A cyclic path whose sigma'_z falls to 5 kPa near liquefaction: tau / sigma'_z there is
  // 0.86, the path's strength elsewhere 0.3.
  std::vector<SeriesRow> rows(3);
  rows[0].sigma_z_top_kPa = 200, rows[0].tau_top_kPa = 60, rows[0].gamma = 0.001;
  rows[1].sigma_z_top_kPa = 100, rows[1].tau_top_kPa = -24, rows[1].gamma = 0.002;
  rows[2].sigma_z_top_kPa = 5, rows[2].tau_top_kPa = 4.3, rows[2].gamma = 0.05;
  const PeakState p = peak_state(rows);
  EXPECT_DOUBLE_EQ(p.stress_ratio, 0.3);
  EXPECT_DOUBLE_EQ(p.gamma, 0.001);
}
