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
