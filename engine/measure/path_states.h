#pragma once
#include <optional>
#include <span>

#include "engine/io/test_record.h"

namespace shearlab::engine {

// The peak of a stress path: the largest |tau| / sigma'_z on the top plate, over rows whose
// sigma'_z is at least a tenth of the path's largest (near liquefaction a ratio of a few
// kPa is no strength; the analysis' peak_point takes the same tenth).
struct PeakState {
  double stress_ratio = 0, gamma = 0;
};
PeakState peak_state(std::span<const SeriesRow> rows);

// summary.json's critical state: over the last 5 % of strain the whole specimen's stress
// ratio and sigma'_z each stay within 10 % of their means and e within 0.01 (at constant
// volume e is flat by construction, and sigma'_z is what still moves). Judged on the
// specimen's (Love-Weber) stress, a state of the material: in the box the top plate's
// ratio keeps falling as the hinged side walls tilt and take load (docs/apparatus.md).
// Empty when the rows span less than the window or the state is still changing.
struct CriticalState {
  double stress_ratio = 0, e = 0, sigma_z_kPa = 0;
};
std::optional<CriticalState> critical_state(std::span<const SeriesRow> rows);

}  // namespace shearlab::engine
