#pragma once
#include <array>
#include <deque>
#include <optional>
#include <string_view>
#include <vector>

namespace shearlab::engine {

// The liquefaction criteria of a constant-volume cyclic test (physics reference section 4),
// in the order of the spec's names.
enum class LiquefactionCriterion { gamma_da_7_5, gamma_sa_3_75, ru_0_95, failure_line };
inline constexpr std::array<std::string_view, 4> liquefaction_criterion_names = {
    "gamma_da_7.5", "gamma_sa_3.75", "ru_0.95", "failure_line"};
std::optional<LiquefactionCriterion> liquefaction_criterion_from_name(std::string_view name);

struct LiquefactionThresholds {
  double gamma_double_amplitude = 0.075;
  double gamma_single_amplitude = 0.0375;
  double pore_pressure_ratio = 0.95;
  // ASSUMPTION: the paper names the failure line tau = sigma'_z tan(phi) without giving phi
  // for its DEM; tan(phi) = 0.6 (phi about 31 deg) unless the spec sets
  // stop.failure_line_tan_phi (from a drained test's fit, say).
  double failure_stress_ratio = 0.6;
};

// Follows a cyclic test sample by sample and records, for each criterion, the number of
// cycles (fractional: the phase of the cyclic stress over 2 pi) at which it was first met.
//  - gamma_da: max - min of gamma over the last full period (a sliding window of one cycle),
//  - gamma_sa: |gamma|,
//  - ru:       r_u = 1 - sigma'_z / sigma'_z0,
//  - failure_line: |tau| / sigma'_z reaches the failure stress ratio.
class LiquefactionTracker {
 public:
  explicit LiquefactionTracker(LiquefactionThresholds t = {}) : thresholds_(t) {}

  void add(double cycles, double gamma, double tau, double sigma_z, double r_u);

  std::optional<double> cycles_to_liquefaction(LiquefactionCriterion c) const {
    return n_liq_[static_cast<std::size_t>(c)];
  }
  bool reached(LiquefactionCriterion c) const { return n_liq_[static_cast<std::size_t>(c)].has_value(); }
  bool any_reached() const;
  const LiquefactionThresholds& thresholds() const { return thresholds_; }

  // State for checkpoints: what was reached, and the window's samples, oldest first.
  struct State {
    std::array<double, 4> n_liq{};  // NaN where not reached
    std::vector<double> window_cycles, window_gamma;
  };
  State state() const;
  void restore(const State& s);

 private:
  void mark(LiquefactionCriterion c, double cycles) {
    auto& slot = n_liq_[static_cast<std::size_t>(c)];
    if (!slot) slot = cycles;
  }
  struct Sample {
    double cycles, gamma;
  };
  LiquefactionThresholds thresholds_;
  std::array<std::optional<double>, 4> n_liq_{};
  // The samples of the last period, however many the output density gives (a fixed 128
  // dropped samples still within the period at more than 127 rows a cycle, and gamma_DA
  // then spanned less than a cycle). Called once per output row, not per step.
  std::deque<Sample> window_;
};

}  // namespace shearlab::engine
