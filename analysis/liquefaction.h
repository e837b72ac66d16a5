#pragma once
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shearlab::analysis {

// The named liquefaction criteria of a constant-volume cyclic test. The names are the
// ones of the test spec's `stop.liquefaction` and summary.json's `n_liq`.
enum class LiquefactionCriterion { gamma_da_7_5, gamma_sa_3_75, ru_0_95, failure_line };

struct CriterionInfo {
  LiquefactionCriterion criterion;
  std::string_view name;
  std::string_view description;
};

// The registry: one row per criterion (adding one is one row plus its detector).
inline constexpr std::array<CriterionInfo, 4> kLiquefactionCriteria{{
    {LiquefactionCriterion::gamma_da_7_5, "gamma_da_7.5",
     "double-amplitude shear strain within the last cycle >= 7.5 %"},
    {LiquefactionCriterion::gamma_sa_3_75, "gamma_sa_3.75",
     "single-amplitude shear strain |gamma| >= 3.75 %"},
    {LiquefactionCriterion::ru_0_95, "ru_0.95", "excess pore pressure ratio r_u >= 0.95"},
    {LiquefactionCriterion::failure_line, "failure_line",
     "stress path reaches the failure line |tau| >= sigma'_z tan(phi)"},
}};

// The default criterion of a campaign (docs/analysis.md says why).
inline constexpr LiquefactionCriterion kDefaultLiquefactionCriterion =
    LiquefactionCriterion::gamma_da_7_5;

std::string_view criterion_name(LiquefactionCriterion c);
// Throws InputError(source, field, ...) naming the allowed names for an unknown one.
LiquefactionCriterion parse_criterion(std::string_view name, const std::string& source,
                                      const std::string& field);

// A cyclic test's history. `cycle` is the continuous number of loading cycles since the
// cyclic stage began (the phase of the cyclic stress over 2 pi); every span has the same length.
struct CyclicHistory {
  std::span<const double> cycle;
  std::span<const double> gamma;
  std::span<const double> r_u;
  std::span<const double> tau_kPa;
  std::span<const double> sigma_z_kPa;
};

struct LiquefactionOptions {
  double tan_phi = 0;                  // failure line slope; <= 0 means "no failure line known"
  double failure_line_fraction = 1.0;  // reached when |tau| >= fraction * sigma'_z tan(phi)
};

// The fractional number of cycles at which the criterion is first met, linearly
// interpolated between the two samples that bracket it; nullopt if never met.
// Throws InputError for failure_line without a failure line.
std::optional<double> cycles_to_liquefaction(const CyclicHistory& h, LiquefactionCriterion c,
                                             const LiquefactionOptions& options = {});

// Double-amplitude shear strain at every sample: max - min of gamma over the last cycle.
std::vector<double> double_amplitude_strain(std::span<const double> cycle,
                                            std::span<const double> gamma);

// x where y first reaches `threshold` (y[i] >= threshold), interpolated linearly on the
// segment that crosses; nullopt if never.
std::optional<double> first_crossing(std::span<const double> x, std::span<const double> y,
                                     double threshold);

}  // namespace shearlab::analysis
