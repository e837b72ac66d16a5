#pragma once
// Small scenes for the grain tests: one dye on paper, rendered like a scan.
#include <vector>

#include "analysis/grains/grain_analysis.h"
#include "analysis/grains/synthetic_scan.h"

namespace shearlab::grains::test {

inline const cv::Scalar kRedDye{40, 60, 190};

inline cv::Mat3b scan_of(const std::vector<Polygon>& outlines, cv::Size size = {400, 400},
                         std::uint64_t seed = 1) {
  std::vector<SceneGrain> scene;
  for (const auto& o : outlines) scene.push_back({o, kRedDye});
  ScanStyle style;
  style.seed = seed;
  return render_scan(size, scene, style);
}

inline AnalysisOptions options_at(double dpi) {
  AnalysisOptions o;
  o.dpi = dpi;
  return o;
}

inline std::vector<GrainMeasurement> measured(const GrainAnalysis& a) {
  std::vector<GrainMeasurement> out;
  for (const auto& g : a.grains)
    if (g.status == GrainStatus::measured) out.push_back(g);
  return out;
}

}  // namespace shearlab::grains::test
