#include "engine/apparatus/sphericity.h"

#include <cmath>
#include <utility>

#include "core/errors.h"
#include "engine/apparatus/csv_columns.h"
#include "engine/apparatus/random.h"

namespace shearlab::engine {

SphericityDistribution SphericityDistribution::constant(double value) {
  return SphericityDistribution{{value}, {1.0}};
}

SphericityDistribution SphericityDistribution::uniform(double min, double max) {
  if (min == max) return constant(min);
  return SphericityDistribution{{min, max}, {0.0, 1.0}};
}

void validate_sphericity(const SphericityDistribution& dist, const std::string& source,
                         const std::string& field) {
  if (dist.s.size() != dist.cdf.size() || dist.s.empty())
    throw InputError(source, field + ".cdf", "needs one cumulative value per sphericity value");
  for (std::size_t i = 0; i < dist.s.size(); ++i) {
    const std::string at = index_suffix(i);
    if (!(dist.s[i] > 0.0 && dist.s[i] <= 1.0))
      throw InputError(source, field + ".s" + at, "sphericity must lie in (0, 1]");
    if (i > 0 && !(dist.s[i] > dist.s[i - 1]))
      throw InputError(source, field + ".s" + at, "sphericity values must be strictly increasing");
    if (!(dist.cdf[i] >= 0.0 && dist.cdf[i] <= 1.0))
      throw InputError(source, field + ".cdf" + at, "cumulative values must lie in [0, 1]");
    if (i > 0 && dist.cdf[i] < dist.cdf[i - 1])
      throw InputError(source, field + ".cdf" + at, "the cumulative curve must be non-decreasing");
  }
  if (dist.cdf.back() != 1.0)
    throw InputError(source, field + ".cdf", "the cumulative curve must end at 1.0");
}

SphericityDistribution read_sphericity_csv(const std::string& path) {
  auto [s, cdf] = read_two_column_csv(path, "s", "cdf");
  SphericityDistribution dist{std::move(s), std::move(cdf)};
  validate_sphericity(dist, path, "sphericity");
  return dist;
}

std::vector<double> sample_sphericity(const SphericityDistribution& dist, std::size_t count,
                                      std::uint64_t seed) {
  // A different stream from the radii' (same seed) so S does not correlate with size.
  SeededRandom random(seed ^ 0x5A17E5ull);
  std::vector<double> out(count);
  for (auto& value : out) {
    const double u = random.uniform();
    value = dist.s.back();
    if (u <= dist.cdf.front()) {
      value = dist.s.front();
      continue;
    }
    for (std::size_t i = 1; i < dist.s.size(); ++i) {
      if (u <= dist.cdf[i]) {
        const double span = dist.cdf[i] - dist.cdf[i - 1];
        value = dist.s[i - 1] + (span > 0 ? (u - dist.cdf[i - 1]) / span : 1.0) * (dist.s[i] - dist.s[i - 1]);
        break;
      }
    }
  }
  return out;
}

}  // namespace shearlab::engine
