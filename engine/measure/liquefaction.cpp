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
  while (!window_.empty() && window_.front().cycles < cycles - 1.0) window_.pop_front();
  window_.push_back({cycles, gamma});
  double lo = gamma, hi = gamma;
  for (const Sample& w : window_) {
    lo = std::min(lo, w.gamma);
    hi = std::max(hi, w.gamma);
  }
  if (hi - lo >= thresholds_.gamma_double_amplitude) mark(LiquefactionCriterion::gamma_da_7_5, cycles);
  if (std::abs(gamma) >= thresholds_.gamma_single_amplitude) mark(LiquefactionCriterion::gamma_sa_3_75, cycles);
  if (r_u >= thresholds_.pore_pressure_ratio) mark(LiquefactionCriterion::ru_0_95, cycles);
  if (sigma_z <= 0 || std::abs(tau) >= thresholds_.failure_stress_ratio * sigma_z)
    mark(LiquefactionCriterion::failure_line, cycles);
}

LiquefactionTracker::State LiquefactionTracker::state() const {
  State s;
  for (std::size_t i = 0; i < 4; ++i)
    s.n_liq[i] = n_liq_[i] ? *n_liq_[i] : std::numeric_limits<double>::quiet_NaN();
  for (const Sample& w : window_) {
    s.window_cycles.push_back(w.cycles);
    s.window_gamma.push_back(w.gamma);
  }
  return s;
}

void LiquefactionTracker::restore(const State& s) {
  for (std::size_t i = 0; i < 4; ++i)
    n_liq_[i] = std::isnan(s.n_liq[i]) ? std::optional<double>{} : std::optional<double>{s.n_liq[i]};
  window_.clear();
  for (std::size_t k = 0; k < std::min(s.window_cycles.size(), s.window_gamma.size()); ++k)
    window_.push_back({s.window_cycles[k], s.window_gamma[k]});
}

}  // namespace shearlab::engine
