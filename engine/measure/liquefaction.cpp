#include "engine/measure/liquefaction.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shearlab::engine {

std::optional<LiquefactionCriterion> liquefaction_criterion_from_name(std::string_view name) {
  for (std::size_t i = 0; i < liquefaction_criterion_names.size(); ++i)
    if (liquefaction_criterion_names[i] == name) return static_cast<LiquefactionCriterion>(i);
  return std::nullopt;
}

bool LiquefactionTracker::any_reached() const {
  return std::any_of(n_liq_.begin(), n_liq_.end(), [](const auto& v) { return v.has_value(); });
}

void LiquefactionTracker::add(double cycles, double gamma, double tau, double sigma_z, double r_u) {
  // Drop samples older than one period; when the buffer is full the oldest goes anyway
  // (the window then spans less than a period, which only makes the test stricter).
  while (window_size_ > 0 && (window_cycles_[window_start_] < cycles - 1.0 || window_size_ == capacity_)) {
    window_start_ = (window_start_ + 1) % capacity_;
    --window_size_;
  }
  const int slot = (window_start_ + window_size_) % capacity_;
  window_cycles_[slot] = cycles;
  window_gamma_[slot] = gamma;
  ++window_size_;
  double lo = gamma, hi = gamma;
  for (int k = 0; k < window_size_; ++k) {
    const double g = window_gamma_[(window_start_ + k) % capacity_];
    lo = std::min(lo, g);
    hi = std::max(hi, g);
  }
  if (hi - lo >= thresholds_.gamma_double_amplitude) mark(LiquefactionCriterion::gamma_da_7_5, cycles);
  if (std::abs(gamma) >= thresholds_.gamma_single_amplitude) mark(LiquefactionCriterion::gamma_sa_3_75, cycles);
  if (r_u >= thresholds_.pore_pressure_ratio) mark(LiquefactionCriterion::ru_0_95, cycles);
  if (sigma_z <= 0 || std::abs(tau) >= thresholds_.failure_stress_ratio * sigma_z)
    mark(LiquefactionCriterion::failure_line, cycles);
}

LiquefactionTracker::State LiquefactionTracker::state() const {
  State s{};
  for (std::size_t i = 0; i < 4; ++i)
    s.n_liq[i] = n_liq_[i] ? *n_liq_[i] : std::numeric_limits<double>::quiet_NaN();
  s.window_cycles = window_cycles_;
  s.window_gamma = window_gamma_;
  s.window_size = window_size_;
  s.window_start = window_start_;
  return s;
}

void LiquefactionTracker::restore(const State& s) {
  for (std::size_t i = 0; i < 4; ++i)
    n_liq_[i] = std::isnan(s.n_liq[i]) ? std::optional<double>{} : std::optional<double>{s.n_liq[i]};
  window_cycles_ = s.window_cycles;
  window_gamma_ = s.window_gamma;
  window_size_ = s.window_size;
  window_start_ = s.window_start;
}

}  // namespace shearlab::engine
