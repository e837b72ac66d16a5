#include "analysis/grains/grains_commands.h"

#include <algorithm>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "analysis/grains/grain_analysis.h"
#include "analysis/grains/scan_outputs.h"
#include "analysis/grains/synthetic_scan.h"
#include "core/errors.h"

namespace shearlab::grains {

namespace fs = std::filesystem;

namespace {
// cv::imread refuses images of more pixels than this (OpenCV's CV_IO_MAX_IMAGE_PIXELS,
// 2^30 unless the environment variable OPENCV_IO_MAX_IMAGE_PIXELS sets another).
constexpr double kOpenCvPixelLimit = 1073741824.0;

cv::Mat decode(const std::string& name, int flags) {
  try {
    return cv::imread(name, flags);
  } catch (const cv::Exception& e) {
    // OpenCV throws (rather than returning an empty image) for a header it will not
    // decode, above all an image over its pixel limit
    throw InputError(name, "",
                     "cannot decode the image (OpenCV reads at most " +
                         std::to_string(static_cast<long long>(kOpenCvPixelLimit)) +
                         " px, 2^30, unless OPENCV_IO_MAX_IMAGE_PIXELS allows more): " + e.err);
  }
}

// A transparent pixel shows what lies behind it: on a scanner, white. Straight (not
// premultiplied) alpha, as PNG and TIFF store it.
cv::Mat3b over_white(const cv::Mat& bgra) {
  const double full = bgra.depth() == CV_8U ? 255.0 : bgra.depth() == CV_16U ? 65535.0 : 1.0;
  cv::Mat4f f;
  bgra.convertTo(f, CV_32F, 1.0 / full);
  cv::Mat3b out(bgra.size());
  for (int i = 0; i < f.rows; ++i) {
    const cv::Vec4f* in = f.ptr<cv::Vec4f>(i);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(i);
    for (int j = 0; j < f.cols; ++j) {
      const float a = std::clamp(in[j][3], 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) o[j][c] = cv::saturate_cast<uchar>(255.0f * (a * in[j][c] + 1 - a));
    }
  }
  return out;
}

bool same_path(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  const auto ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  return ea || eb ? a.lexically_normal() == b.lexically_normal() : ca == cb;
}

cv::Mat3b read_scan(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(name, "", "cannot read the image: no such file");
  if (!fs::is_regular_file(path, ec))
    throw InputError(name, "", "cannot read the image: not a file");
  if (fs::file_size(path, ec) == 0) throw InputError(name, "", "the image file is empty (0 bytes)");
  cv::Mat img = decode(name, cv::IMREAD_UNCHANGED);
  if (img.empty())
    throw InputError(name, "", "cannot read the image: not a readable PNG, JPEG, TIFF or BMP file");
  // IMREAD_COLOR would drop an alpha channel and show transparent paper as its stored
  // colour (often black); without alpha it stays the reader (EXIF orientation, depth)
  img = img.channels() == 4 ? cv::Mat(over_white(img)) : decode(name, cv::IMREAD_COLOR);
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
  if (ec)
    throw InputError("command line", "--out",
                     "cannot create the folder '" + r.out_dir.string() + "': " + ec.message());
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
  std::error_code ec;
  if (same_path(image, truth))
    throw InputError("command line", "--truth",
                     "'" + truth.string() + "' is the image itself (--image): give another file");
  for (const auto& [p, option] : {std::pair{image, "--image"}, {truth, "--truth"}})
    if (fs::is_directory(p, ec))
      throw InputError("command line", option, "'" + p.string() + "' is a folder, not a file");
  const SynthScan scan = synthesize_scan(o);
  for (const auto& [p, option] : {std::pair{image, "--image"}, {truth, "--truth"}}) {
    if (!p.has_parent_path()) continue;
    fs::create_directories(p.parent_path(), ec);
    if (ec)
      throw InputError("command line", option,
                       "cannot create the folder '" + p.parent_path().string() + "' for '" +
                           p.string() + "': " + ec.message());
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
