#include "analysis/grains/distributions.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace shearlab::grains {

namespace {
// Fraction of the total weight with value <= x, for each x of an increasing grid.
std::vector<double> cumulate(const std::vector<double>& v, const std::vector<double>& w,
                             const std::vector<double>& grid) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return v[a] < v[b]; });
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  std::vector<double> out;
  double acc = 0;
  std::size_t k = 0;
  for (double x : grid) {
    while (k < order.size() && v[order[k]] <= x) acc += w[order[k++]];
    out.push_back(acc / total);
  }
  out.back() = 1.0;  // the last grid point is the largest value: all of it passes
  return out;
}
}  // namespace

CumulativeCurve mass_passing(const std::vector<double>& sizes, const std::vector<double>& masses,
                             int points) {
  if (sizes.empty() || sizes.size() != masses.size() || points < 2)
    throw std::invalid_argument("mass_passing: no grains");
  const auto [lo_it, hi_it] = std::minmax_element(sizes.begin(), sizes.end());
  const double lo = *lo_it * 0.99, hi = *hi_it;
  CumulativeCurve c;
  for (int i = 0; i < points; ++i)
    c.x.push_back(i + 1 == points ? hi : lo * std::pow(hi / lo, double(i) / (points - 1)));
  c.fraction = cumulate(sizes, masses, c.x);
  return c;
}

CumulativeCurve number_cdf(const std::vector<double>& values, double upper, int points) {
  if (values.empty() || points < 2) throw std::invalid_argument("number_cdf: no values");
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double hi = std::min(*hi_it, upper);
  const double lo = std::min(*lo_it, hi) - 0.01;
  CumulativeCurve c;
  for (int i = 0; i < points; ++i)
    c.x.push_back(i + 1 == points ? hi : lo + (hi - lo) * i / (points - 1));
  std::vector<double> clamped(values);
  for (double& v : clamped) v = std::min(v, upper);
  c.fraction = cumulate(clamped, std::vector<double>(values.size(), 1.0), c.x);
  return c;
}

double quantile(const CumulativeCurve& c, double f) {
  for (std::size_t i = 1; i < c.x.size(); ++i) {
    if (c.fraction[i] >= f) {
      const double df = c.fraction[i] - c.fraction[i - 1];
      const double t = df > 0 ? (f - c.fraction[i - 1]) / df : 1;
      return c.x[i - 1] + t * (c.x[i] - c.x[i - 1]);
    }
  }
  return c.x.back();
}

}  // namespace shearlab::grains
