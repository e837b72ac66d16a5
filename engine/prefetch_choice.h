#pragma once
// Whether the pair loop prefetches (forces.cpp), where neither way is known to be faster:
// chosen by timing the step both ways as the run goes. The choice changes no bit, only
// the speed.
//
// Past the caches (kPrefetchFrom particles) prefetching is 15-20 % faster and stays on;
// one thread within the caches runs 2-3 % slower with it and goes without. Threaded runs
// within the caches depend on the machine: on two virtual cores that the host placed far
// apart (a cache line's round trip 420-480 ns) prefetching ran 4.6-5.2 % faster (medians
// of 12-16 paired rounds), and the host moves the cores between near and far while a run
// goes (docs/performance.md, thirteenth round). So those runs try both: kTrialRounds rounds
// of kTrialSteps steps each way (which goes first alternates), then the way whose median
// step was shorter holds for a while, doubling from kFirstHold to kLongestHold steps while
// the trials keep choosing the same way, back to kFirstHold when they change it. The
// steps spent the slower way cost about 1 % of a difference under 5 %. The threaded step's
// write prefetches (engine/write_prefetch.h) go with this choice: they too gained on far
// cores (4-9 %), and on near ones the build with them ran about 2 % behind the one
// without (5 rounds), as prefetching did there (4 %).
#include <array>
#include <cstddef>
#include <cstdint>

namespace shearlab::engine {

class PrefetchChoice {
 public:
  static constexpr std::uint32_t kTrialSteps = 10;
  static constexpr std::uint32_t kTrialRounds = 2;
  static constexpr std::uint64_t kFirstHold = 1000;
  static constexpr std::uint64_t kLongestHold = 16000;

  // `tuned`: try both ways (else `initial` always). A new choice starts with a trial.
  void reset(bool tuned, bool initial);
  // The way to run the next step.
  bool prefetch() const { return prefetch_; }
  // The last step, run the way prefetch() said, took this long.
  void record(double seconds);

  bool tuned() const { return tuned_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t steps_prefetched() const { return steps_prefetched_; }
  std::uint64_t trials() const { return trials_; }

 private:
  static constexpr std::uint32_t kTrialLength = 2 * kTrialRounds * kTrialSteps;
  // Which way trial step t runs: blocks of kTrialSteps, off then on, then on then off.
  static bool trial_way(std::uint32_t t) {
    const std::uint32_t block = t / kTrialSteps;
    return ((block % 2) != 0) != ((block / 2) % 2 != 0);
  }
  void start_trial();
  void end_trial();

  bool tuned_ = false;
  bool prefetch_ = false;
  bool chosen_ = false;  // what the last trial chose
  bool in_trial_ = false;
  std::uint32_t trial_step_ = 0;
  std::uint64_t hold_left_ = 0, hold_ = kFirstHold;
  // Step times of the trial, each way (the first step of each block left out: it pays for
  // the switch).
  std::array<double, kTrialRounds * kTrialSteps> times_[2] = {};
  std::uint32_t counts_[2] = {0, 0};
  std::uint64_t steps_ = 0, steps_prefetched_ = 0, trials_ = 0;
};

}  // namespace shearlab::engine
