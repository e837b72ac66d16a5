#include "analysis/liquefaction.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "core/errors.h"

namespace shearlab::analysis {

std::string_view criterion_name(LiquefactionCriterion c) {
  for (const auto& info : kLiquefactionCriteria)
    if (info.criterion == c) return info.name;
  return "unknown";
}

LiquefactionCriterion parse_criterion(std::string_view name, const std::string& source,
                                      const std::string& field) {
  std::string allowed;
  for (const auto& info : kLiquefactionCriteria) {
    if (info.name == name) return info.criterion;
    allowed += (allowed.empty() ? "" : " | ") + std::string(info.name);
  }
  throw InputError(
      source, field,
      "unknown liquefaction criterion '" + std::string(name) + "' (allowed: " + allowed + ")");
}

std::optional<double> first_crossing(std::span<const double> x, std::span<const double> y,
                                     double threshold) {
  const size_t n = std::min(x.size(), y.size());
  for (size_t i = 0; i < n; ++i) {
    if (!(y[i] >= threshold)) continue;
    if (i == 0 || !(y[i] > y[i - 1])) return x[i];
    const double f = (threshold - y[i - 1]) / (y[i] - y[i - 1]);
    return x[i - 1] + f * (x[i] - x[i - 1]);
  }
  return std::nullopt;
}

std::vector<double> double_amplitude_strain(std::span<const double> cycle,
                                            std::span<const double> gamma) {
  const size_t n = std::min(cycle.size(), gamma.size());
  std::vector<double> da(n);
  // monotonic deques of indices: the running max and min over the window (cycle[i] - 1, cycle[i]]
  std::deque<size_t> hi, lo;
  size_t start = 0;
  for (size_t i = 0; i < n; ++i) {
    // A gap (NaN) in the strain stays out of the deques: compared with it nothing pops,
    // and the deques would no longer hold the window's extremes.
    if (std::isfinite(gamma[i])) {
      while (!hi.empty() && gamma[hi.back()] <= gamma[i]) hi.pop_back();
      while (!lo.empty() && gamma[lo.back()] >= gamma[i]) lo.pop_back();
      hi.push_back(i);
      lo.push_back(i);
    }
    while (cycle[i] - cycle[start] > 1.0) ++start;
    while (!hi.empty() && hi.front() < start) hi.pop_front();
    while (!lo.empty() && lo.front() < start) lo.pop_front();
    da[i] = hi.empty() ? std::numeric_limits<double>::quiet_NaN() : gamma[hi.front()] - gamma[lo.front()];
  }
  return da;
}

std::optional<double> cycles_to_liquefaction(const CyclicHistory& h, LiquefactionCriterion c,
                                             const LiquefactionOptions& options) {
  const size_t n = h.cycle.size();
  std::vector<double> measure(n);
  double threshold = 0;
  switch (c) {
    case LiquefactionCriterion::gamma_da_7_5:
      measure = double_amplitude_strain(h.cycle, h.gamma);
      threshold = 0.075;
      break;
    case LiquefactionCriterion::gamma_sa_3_75:
      for (size_t i = 0; i < n; ++i) measure[i] = std::abs(h.gamma[i]);
      threshold = 0.0375;
      break;
    case LiquefactionCriterion::ru_0_95:
      for (size_t i = 0; i < n; ++i) measure[i] = h.r_u[i];
      threshold = 0.95;
      break;
    case LiquefactionCriterion::failure_line:
      if (!(options.tan_phi > 0)) {
        throw InputError("liquefaction", "failure_line",
                         "needs a fitted failure line (tan(phi) > 0), e.g. from monotonic tests");
      }
      // distance to the line in kPa: crosses zero where the path touches it
      for (size_t i = 0; i < n; ++i)
        measure[i] = std::abs(h.tau_kPa[i]) -
                     options.failure_line_fraction * options.tan_phi * h.sigma_z_kPa[i];
      threshold = 0.0;
      break;
  }
  return first_crossing(h.cycle, measure, threshold);
}

}  // namespace shearlab::analysis
