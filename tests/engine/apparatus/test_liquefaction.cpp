#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/measure/liquefaction.h"

using namespace shearlab::engine;

TEST(Liquefaction, double_amplitude_is_detected_in_the_cycle_it_is_reached) {
  // Strain amplitude grows by 0.5 % per cycle: gamma_DA = 2 * 0.005 * N >= 7.5 % at N = 7.5,
  // i.e. at the trough of cycle 8 where the window holds the peak of 7.25 and the trough of 7.75.
  LiquefactionTracker t;
  for (int k = 0; k <= 12 * 64; ++k) {
    const double n = k / 64.0;
    t.add(n, 0.005 * n * std::sin(2 * std::numbers::pi * n), 0.0, 1.0, 0.0);
  }
  const auto n_da = t.cycles_to_liquefaction(LiquefactionCriterion::gamma_da_7_5);
  ASSERT_TRUE(n_da.has_value());
  EXPECT_GT(*n_da, 7.4);
  EXPECT_LT(*n_da, 8.0);
  const auto n_sa = t.cycles_to_liquefaction(LiquefactionCriterion::gamma_sa_3_75);
  ASSERT_TRUE(n_sa.has_value());
  // |gamma| = 0.005 N |sin| first reaches 0.0375 on the way to the trough at N = 7.75.
  EXPECT_GT(*n_sa, 7.5);
  EXPECT_LT(*n_sa, 7.76);
}

TEST(Liquefaction, pore_pressure_and_failure_line_criteria) {
  LiquefactionTracker t;
  t.add(0.5, 0.0, 10.0, 100.0, 0.5);
  EXPECT_FALSE(t.any_reached());
  t.add(1.0, 0.0, 10.0, 15.0, 0.85);  // |tau| / sigma'_z = 0.67 >= 0.6
  EXPECT_EQ(t.cycles_to_liquefaction(LiquefactionCriterion::failure_line), 1.0);
  EXPECT_FALSE(t.reached(LiquefactionCriterion::ru_0_95));
  t.add(1.5, 0.0, 1.0, 4.0, 0.96);
  EXPECT_EQ(t.cycles_to_liquefaction(LiquefactionCriterion::ru_0_95), 1.5);
  EXPECT_EQ(t.cycles_to_liquefaction(LiquefactionCriterion::failure_line), 1.0);  // first time kept
}

TEST(Liquefaction, state_round_trip_continues_identically) {
  LiquefactionTracker a, b;
  for (int k = 0; k < 100; ++k) a.add(k / 64.0, 0.02 * std::sin(k * 0.1), 0, 1, 0);
  b.restore(a.state());
  for (int k = 100; k < 700; ++k) {
    const double n = k / 64.0, g = 0.006 * n * std::sin(2 * std::numbers::pi * n);
    a.add(n, g, 0, 1, 0);
    b.add(n, g, 0, 1, 0);
  }
  EXPECT_EQ(a.cycles_to_liquefaction(LiquefactionCriterion::gamma_da_7_5),
            b.cycles_to_liquefaction(LiquefactionCriterion::gamma_da_7_5));
  EXPECT_TRUE(a.reached(LiquefactionCriterion::gamma_da_7_5));
}

TEST(Liquefaction, names_map_to_criteria) {
  EXPECT_EQ(liquefaction_criterion_from_name("ru_0.95"), LiquefactionCriterion::ru_0_95);
  EXPECT_FALSE(liquefaction_criterion_from_name("ru_0.9").has_value());
}

// gamma_DA is max - min over a whole cycle however densely the rows come: at 500 rows a
// cycle, a steady amplitude of 4 % (DA 8 %) is met once the window holds the peak at 0.25
// and gamma has fallen to -3.5 % (sin = -0.875, N = 0.5 + asin(0.875) / 2 pi). A window
// of 128 rows (a quarter cycle) never saw more than 5.8 %.
TEST(Liquefaction, double_amplitude_spans_a_whole_cycle_at_many_rows_a_cycle) {
  LiquefactionTracker t;
  const int rows = 500;
  for (int k = 0; k <= 3 * rows; ++k) {
    const double n = static_cast<double>(k) / rows;
    t.add(n, 0.04 * std::sin(2 * std::numbers::pi * n), 0.0, 1.0, 0.0);
  }
  const auto n_da = t.cycles_to_liquefaction(LiquefactionCriterion::gamma_da_7_5);
  ASSERT_TRUE(n_da.has_value());
  EXPECT_NEAR(*n_da, 0.5 + std::asin(0.875) / (2 * std::numbers::pi), 1.0 / rows);
  // The state carries the whole window: a tracker restored from it continues the same.
  LiquefactionTracker a, b;
  for (int k = 0; k < rows / 2; ++k) a.add(static_cast<double>(k) / rows, 0.04 * std::sin(2 * std::numbers::pi * k / rows), 0, 1, 0);
  EXPECT_GT(a.state().window_cycles.size(), 128u);
  b.restore(a.state());
  for (int k = rows / 2; k <= rows; ++k) {
    const double n = static_cast<double>(k) / rows, g = 0.04 * std::sin(2 * std::numbers::pi * n);
    a.add(n, g, 0, 1, 0);
    b.add(n, g, 0, 1, 0);
  }
  ASSERT_TRUE(a.reached(LiquefactionCriterion::gamma_da_7_5));
  EXPECT_EQ(a.cycles_to_liquefaction(LiquefactionCriterion::gamma_da_7_5),
            b.cycles_to_liquefaction(LiquefactionCriterion::gamma_da_7_5));
}
