#pragma once
// What `shearlab grains analyze` writes into its output folder (docs/grains.md, "Outputs").
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/grains/distributions.h"
#include "analysis/grains/grain_analysis.h"

namespace shearlab::grains {

// Which diameter the PSD is drawn against. The minimum Feret diameter of the projection
// (the grain lies on its flattest face) is the width that has to pass a sieve aperture, so
// it is the default; the equivalent diameter is offered for comparison.
enum class PsdDiameter { feret_min, equivalent };
PsdDiameter parse_psd_diameter(const std::string& name);  // throws InputError
const char* to_string(PsdDiameter d);

// Paper eq. 3: rolling friction of a particle of true sphericity S.
double rolling_friction(double sphericity);

struct ScanDistributions {
  CumulativeCurve psd;         // d_mm, passing by mass
  CumulativeCurve sphericity;  // s, cdf by number
};
ScanDistributions scan_distributions(const GrainAnalysis& a, PsdDiameter d);

void write_grains_csv(const GrainAnalysis& a, const std::filesystem::path& path);
void write_curve_csv(const CumulativeCurve& c, const std::string& x_name, const std::string& y_name,
                     const std::filesystem::path& path);
// The scan with every outline drawn on it: measured grains in green with their id, grains
// touching the border in red, grains too small in blue.
void write_overlay_png(const cv::Mat3b& scan, const GrainAnalysis& a,
                       const std::filesystem::path& path);
// Writes plots.gp and runs gnuplot on it (pngcairo terminal) for psd.png,
// size_histogram.png and sphericity_histogram.png. Returns "written", or why not.
std::string write_plots(const std::filesystem::path& dir, const GrainAnalysis& a, PsdDiameter d);

nlohmann::json summary_json(const std::string& image, const GrainAnalysis& a,
                            const ScanDistributions& dist, PsdDiameter d);

}  // namespace shearlab::grains
