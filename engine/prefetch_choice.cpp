#include "engine/prefetch_choice.h"

#include <algorithm>

namespace shearlab::engine {

namespace {

double median(double* v, std::uint32_t n) {
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}

}  // namespace

void PrefetchChoice::reset(bool tuned, bool initial) {
  tuned_ = tuned;
  prefetch_ = initial;
  in_trial_ = false;
  hold_ = kFirstHold;
  hold_left_ = 0;
  if (tuned_) start_trial();
}

void PrefetchChoice::start_trial() {
  in_trial_ = true;
  trial_step_ = 0;
  counts_[0] = counts_[1] = 0;
  prefetch_ = trial_way(0);
}

void PrefetchChoice::end_trial() {
  in_trial_ = false;
  ++trials_;
  const bool faster = median(times_[1].data(), counts_[1]) < median(times_[0].data(), counts_[0]);
  hold_ = trials_ > 1 && faster == chosen_ ? std::min(2 * hold_, kLongestHold) : kFirstHold;
  chosen_ = faster;
  prefetch_ = faster;
  hold_left_ = hold_;
}

void PrefetchChoice::record(double seconds) {
  ++steps_;
  if (prefetch_) ++steps_prefetched_;
  if (!tuned_) return;
  if (in_trial_) {
    const int way = prefetch_ ? 1 : 0;
    if (trial_step_ % kTrialSteps != 0) times_[way][counts_[way]++] = seconds;
    if (++trial_step_ == kTrialLength)
      end_trial();
    else
      prefetch_ = trial_way(trial_step_);
    return;
  }
  if (--hold_left_ == 0) start_trial();
}

}  // namespace shearlab::engine
