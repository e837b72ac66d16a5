#pragma once
// The entry points of `shearlab grains ...`, free of OpenCV types: the command line fills
// plain option structs and gets plain reports back.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/grains/analysis_options.h"
#include "analysis/grains/synth_options.h"

namespace shearlab::grains {

struct AnalyzeRequest {
  std::filesystem::path image;
  std::filesystem::path out_dir = "grains";
  AnalysisOptions options;
  std::string psd_diameter = "feret_min";  // feret_min | equivalent
};

struct AnalyzeReport {
  int measured = 0;
  int touches_border = 0;
  int too_small = 0;
  double threshold = 0;
  double d50_mm = 0;
  double mean_sphericity = 0;
  std::string plots;  // "written" or why not
  std::vector<std::filesystem::path> files;
};

// Reads the scan, measures it and writes grains.csv, psd.csv, sphericity.csv,
// overlay.png, the plots and summary.json into out_dir. Throws InputError for an
// unreadable, empty or all-background image and for bad options.
AnalyzeReport analyze_image_file(const AnalyzeRequest& request);

// Writes a synthetic scan (PNG) and its ground truth (CSV); returns the grain count.
int write_synthetic_scan(const SynthOptions& options, const std::filesystem::path& image,
                         const std::filesystem::path& truth_csv);

}  // namespace shearlab::grains

namespace shearlab::grains {

struct FitCorrelationRequest {
  std::filesystem::path out_dir = "correlation";
  std::uint64_t seed = 1;
  int ellipsoids = 1500;
  int polyhedra = 1500;
  int projections = 8;
};
struct FitCorrelationReport {
  double alpha = 0, beta = 0, rms = 0, r_squared = 0;
  int n = 0;
  std::string plots;
  std::vector<std::filesystem::path> files;
};
// Derives S = 1 - alpha (1 - S_P)^beta from seeded synthetic 3D grains; writes
// samples.csv, bins.csv, fit.json and correlation.png into out_dir.
FitCorrelationReport fit_correlation(const FitCorrelationRequest& request);

// The perimeter error table (Markdown) of docs/grains.md.
std::string perimeter_check_table();

}  // namespace shearlab::grains
