#include "analysis/grains/grains_commands.h"

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "analysis/grains/grain_analysis.h"
#include "analysis/grains/scan_outputs.h"
#include "analysis/grains/synthetic_scan.h"
#include "core/errors.h"

namespace shearlab::grains {

namespace fs = std::filesystem;

namespace {
cv::Mat3b read_scan(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(name, "", "cannot read the image: no such file");
  if (!fs::is_regular_file(path, ec))
    throw InputError(name, "", "cannot read the image: not a file");
  if (fs::file_size(path, ec) == 0) throw InputError(name, "", "the image file is empty (0 bytes)");
  cv::Mat img = cv::imread(name, cv::IMREAD_COLOR);
  if (img.empty())
    throw InputError(name, "", "cannot read the image: not a readable PNG, JPEG, TIFF or BMP file");
  if (img.cols < 3 || img.rows < 3)
    throw InputError(name, "",
                     "the image is empty (" + std::to_string(img.cols) + " x " +
                         std::to_string(img.rows) + " px)");
  return img;
}
}  // namespace

AnalyzeReport analyze_image_file(const AnalyzeRequest& r) {
  validate(r.options);
  const PsdDiameter diameter = parse_psd_diameter(r.psd_diameter);
  const cv::Mat3b scan = read_scan(r.image);
  const GrainAnalysis a = analyze_scan(scan, r.options, r.image.string());
  const ScanDistributions dist = scan_distributions(a, diameter);

  std::error_code ec;
  fs::create_directories(r.out_dir, ec);
  if (ec) throw RuntimeError("cannot create " + r.out_dir.string() + ": " + ec.message());
  AnalyzeReport report;
  auto file = [&](const char* name) {
    report.files.push_back(r.out_dir / name);
    return report.files.back();
  };
  write_grains_csv(a, file("grains.csv"));
  write_curve_csv(dist.psd, "d_mm", "passing", file("psd.csv"));
  write_curve_csv(dist.sphericity, "s", "cdf", file("sphericity.csv"));
  write_overlay_png(scan, a, file("overlay.png"));
  report.plots = write_plots(r.out_dir, a, diameter);
  if (report.plots == "written") {
    file("psd.png");
    file("size_histogram.png");
    file("sphericity_histogram.png");
  }
  auto summary = summary_json(r.image.string(), a, dist, diameter);
  summary["plots"] = report.plots;
  {
    std::ofstream out(file("summary.json"));
    out << summary.dump(2) << '\n';
    if (!out) throw RuntimeError("cannot write " + report.files.back().string());
  }
  report.measured = a.count(GrainStatus::measured);
  report.touches_border = a.count(GrainStatus::touches_border);
  report.too_small = a.count(GrainStatus::too_small);
  report.threshold = a.threshold.level;
  report.d50_mm = summary["psd"]["d50_mm"];
  report.mean_sphericity = summary["sphericity"]["mean"];
  return report;
}

int write_synthetic_scan(const SynthOptions& o, const fs::path& image, const fs::path& truth) {
  const SynthScan scan = synthesize_scan(o);
  for (const fs::path& p : {image, truth}) {
    std::error_code ec;
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  }
  bool written = false;
  try {
    written = cv::imwrite(image.string(), scan.image);
  } catch (const cv::Exception&) {
    throw InputError("command line", "--image",
                     "cannot write '" + image.string() + "': use an image extension such as .png");
  }
  if (!written) throw RuntimeError("cannot write " + image.string());
  write_truth_csv(scan, truth);
  return static_cast<int>(scan.grains.size());
}

}  // namespace shearlab::grains
