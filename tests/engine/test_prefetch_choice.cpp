// Whether the pair loop prefetches, chosen by timing the step both ways
// (engine/prefetch_choice.h): the faster way holds, for longer while trials keep it, and
// a trial that finds the other way faster switches at once. The step times here are made
// up, so that the test knows the answer; that the choice changes no bit is the
// determinism tests' (two threads, tuned, against one).
#include <gtest/gtest.h>

#include <cstdint>

#include "engine/prefetch_choice.h"

namespace shearlab::engine {
namespace {

// Runs `steps` steps whose time is `on` with prefetching and `off` without; returns how
// many of them prefetched.
std::uint64_t run(PrefetchChoice& c, std::uint64_t steps, double on, double off) {
  std::uint64_t fetched = 0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    fetched += c.prefetch() ? 1 : 0;
    c.record(c.prefetch() ? on : off);
  }
  return fetched;
}

constexpr std::uint64_t kTrial = 2 * PrefetchChoice::kTrialRounds * PrefetchChoice::kTrialSteps;

TEST(PrefetchChoice, untuned_keeps_its_way) {
  PrefetchChoice c;
  c.reset(false, true);
  EXPECT_EQ(run(c, 500, 2.0, 1.0), 500u);  // slower, but not tuned
  c.reset(false, false);
  EXPECT_EQ(run(c, 500, 1.0, 2.0), 0u);
  EXPECT_EQ(c.trials(), 0u);
}

TEST(PrefetchChoice, the_faster_way_holds_after_a_trial_of_both) {
  PrefetchChoice c;
  c.reset(true, false);
  // The trial runs half its steps each way, then the faster way holds.
  EXPECT_EQ(run(c, kTrial, 1.0, 1.05), kTrial / 2);
  EXPECT_EQ(c.trials(), 1u);
  EXPECT_TRUE(c.prefetch());
  EXPECT_EQ(run(c, PrefetchChoice::kFirstHold, 1.0, 1.05), PrefetchChoice::kFirstHold);
  // The next trial agrees: the hold doubles.
  run(c, kTrial, 1.0, 1.05);
  EXPECT_EQ(c.trials(), 2u);
  EXPECT_EQ(run(c, 2 * PrefetchChoice::kFirstHold, 1.0, 1.05), 2 * PrefetchChoice::kFirstHold);
  EXPECT_EQ(c.trials(), 2u);
}

TEST(PrefetchChoice, a_trial_that_finds_the_other_way_faster_switches) {
  PrefetchChoice c;
  c.reset(true, true);
  // On: two trials, held 1,000 then 2,000 steps (but the last).
  run(c, 2 * kTrial + 3 * PrefetchChoice::kFirstHold - 1, 1.0, 1.1);
  EXPECT_TRUE(c.prefetch());
  // The machine changes (the cores moved): the next trial finds off faster.
  const std::uint64_t fetched = run(c, 1 + kTrial + PrefetchChoice::kFirstHold, 1.1, 1.0);
  EXPECT_EQ(fetched, 1 + kTrial / 2);
  EXPECT_FALSE(c.prefetch());
  EXPECT_EQ(c.trials(), 3u);
}

// One slow step in each way's blocks (the host took the core) does not decide: the
// median does.
TEST(PrefetchChoice, an_outlier_step_does_not_decide) {
  PrefetchChoice c;
  c.reset(true, false);
  for (std::uint64_t s = 0; s < kTrial; ++s) c.record(c.prefetch() ? (s == 15 ? 50.0 : 1.0) : 1.05);
  EXPECT_TRUE(c.prefetch());
}

TEST(PrefetchChoice, the_hold_stops_doubling_at_the_longest) {
  PrefetchChoice c;
  c.reset(true, false);
  std::uint64_t hold = PrefetchChoice::kFirstHold;
  run(c, kTrial + hold, 1.0, 2.0);
  for (int t = 0; t < 8; ++t) {
    hold = std::min<std::uint64_t>(2 * hold, PrefetchChoice::kLongestHold);
    const std::uint64_t trials = c.trials();
    run(c, kTrial + hold - 1, 1.0, 2.0);
    EXPECT_EQ(c.trials(), trials + 1);
    run(c, 1, 1.0, 2.0);  // the hold's last step starts the next trial
  }
  EXPECT_EQ(hold, PrefetchChoice::kLongestHold);
  EXPECT_EQ(c.steps(), c.steps_prefetched() + c.trials() * kTrial / 2);
}

}  // namespace
}  // namespace shearlab::engine
