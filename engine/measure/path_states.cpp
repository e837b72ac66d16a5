#include "engine/measure/path_states.h"

#include <algorithm>
#include <cmath>

namespace shearlab::engine {

PeakState peak_state(std::span<const SeriesRow> rows) {
  PeakState p;
  double sigma_max = 0;
  for (const auto& r : rows) sigma_max = std::max(sigma_max, r.sigma_z_top_kPa);
  for (const auto& r : rows) {
    if (!(r.sigma_z_top_kPa > 0) || r.sigma_z_top_kPa < 0.1 * sigma_max) continue;
    const double q = std::abs(r.tau_top_kPa / r.sigma_z_top_kPa);
    if (q > p.stress_ratio) {
      p.stress_ratio = q;
      p.gamma = r.gamma;
    }
  }
  return p;
}

std::optional<CriticalState> critical_state(std::span<const SeriesRow> rows) {
  if (rows.empty()) return std::nullopt;
  const double from = rows.back().gamma - 0.05;
  if (!(from > 0)) return std::nullopt;
  auto ratio = [](const SeriesRow& r) {
    return r.sigma_z_specimen_kPa > 0 ? r.tau_specimen_kPa / r.sigma_z_specimen_kPa : 0.0;
  };
  double q_lo = INFINITY, q_hi = -INFINITY, e_lo = INFINITY, e_hi = -INFINITY, s_lo = INFINITY,
         s_hi = -INFINITY, q_sum = 0, e_sum = 0, s_sum = 0;
  int n = 0;
  for (const auto& r : rows) {
    if (r.gamma < from) continue;
    const double q = ratio(r);
    q_lo = std::min(q_lo, q);
    q_hi = std::max(q_hi, q);
    e_lo = std::min(e_lo, r.e);
    e_hi = std::max(e_hi, r.e);
    s_lo = std::min(s_lo, r.sigma_z_specimen_kPa);
    s_hi = std::max(s_hi, r.sigma_z_specimen_kPa);
    q_sum += q;
    e_sum += r.e;
    s_sum += r.sigma_z_specimen_kPa;
    ++n;
  }
  if (n < 3) return std::nullopt;
  const CriticalState c{q_sum / n, e_sum / n, s_sum / n};
  const bool steady = (q_hi - q_lo) < 0.1 * std::abs(c.stress_ratio) && (e_hi - e_lo) < 0.01 &&
                      (s_hi - s_lo) < 0.1 * c.sigma_z_kPa;
  if (!steady) return std::nullopt;
  return c;
}

}  // namespace shearlab::engine
