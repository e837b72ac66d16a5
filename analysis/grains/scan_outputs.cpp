#include "analysis/grains/scan_outputs.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/grains/gnuplot.h"
#include "core/errors.h"

namespace shearlab::grains {

namespace fs = std::filesystem;

namespace {
std::ofstream open_for_writing(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw RuntimeError("cannot write " + path.string());
  out.precision(8);
  return out;
}

double psd_size_px(const GrainMeasurement& g, PsdDiameter d) {
  return d == PsdDiameter::feret_min ? g.feret_min_px : g.equivalent_diameter_px;
}

}  // namespace

PsdDiameter parse_psd_diameter(const std::string& name) {
  if (name == "feret_min") return PsdDiameter::feret_min;
  if (name == "equivalent") return PsdDiameter::equivalent;
  throw InputError("command line", "--psd-diameter",
                   "must be feret_min or equivalent, got '" + name + "'");
}

const char* to_string(PsdDiameter d) {
  return d == PsdDiameter::feret_min ? "feret_min" : "equivalent";
}

double rolling_friction(double s) { return 0.1963 * std::pow(s, -8.982); }

ScanDistributions scan_distributions(const GrainAnalysis& a, PsdDiameter d) {
  std::vector<double> sizes, masses, s;
  for (const auto& g : a.grains) {
    if (g.status != GrainStatus::measured) continue;
    sizes.push_back(psd_size_px(g, d) * a.mm_per_px);
    // Mass of the sphere of the projection's equivalent diameter (uniform density), in
    // px^3: only the ratios matter, and a diameter in px is bounded by the image, where
    // one in mm cubed can overflow at an extreme dpi.
    masses.push_back(std::pow(g.equivalent_diameter_px, 3));
    s.push_back(g.sphericity);
  }
  return {mass_passing(sizes, masses), number_cdf(s, 1.0)};
}

void write_grains_csv(const GrainAnalysis& a, const fs::path& path) {
  auto out = open_for_writing(path);
  out << "id,status,x_px,y_px,area_px,perimeter_px,equivalent_diameter_mm,feret_min_mm,"
         "feret_max_mm,aspect_ratio,convexity,solidity,perimeter_sphericity,sphericity,mu_r\n";
  const double mm = a.mm_per_px;
  for (const auto& g : a.grains) {
    out << g.id << ',' << to_string(g.status) << ',' << g.centroid.x << ',' << g.centroid.y << ','
        << g.area_px << ',' << g.perimeter_px << ',' << g.equivalent_diameter_px * mm << ','
        << g.feret_min_px * mm << ',' << g.feret_max_px * mm << ',' << g.aspect_ratio << ','
        << g.convexity << ',' << g.solidity << ',' << g.perimeter_sphericity << ',';
    if (g.status == GrainStatus::measured)
      out << g.sphericity << ',' << rolling_friction(g.sphericity);
    else
      out << ',';
    out << '\n';
  }
  if (!out) throw RuntimeError("cannot write " + path.string());
}

void write_curve_csv(const CumulativeCurve& c, const std::string& x_name, const std::string& y_name,
                     const fs::path& path) {
  auto out = open_for_writing(path);
  out << x_name << ',' << y_name << '\n';
  for (std::size_t i = 0; i < c.x.size(); ++i) out << c.x[i] << ',' << c.fraction[i] << '\n';
  if (!out) throw RuntimeError("cannot write " + path.string());
}

void write_overlay_png(const cv::Mat3b& scan, const GrainAnalysis& a, const fs::path& path) {
  cv::Mat3b img = scan.clone();
  constexpr int kShift = 3;
  const int thickness = std::max(1, std::min(img.cols, img.rows) / 1500);
  const double font = std::max(0.35, std::min(img.cols, img.rows) / 2500.0);
  for (const auto& g : a.grains) {
    if (g.outline.size() < 3) continue;
    std::vector<cv::Point> pts;
    for (const auto& v : g.outline)
      pts.emplace_back(int(std::lround(v.x * (1 << kShift))),
                       int(std::lround(v.y * (1 << kShift))));
    const cv::Scalar colour = g.status == GrainStatus::measured         ? cv::Scalar(0, 200, 0)
                              : g.status == GrainStatus::touches_border ? cv::Scalar(0, 0, 255)
                                                                        : cv::Scalar(255, 0, 0);
    cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, true, colour, thickness,
                  cv::LINE_AA, kShift);
    if (g.status == GrainStatus::measured)
      cv::putText(img, std::to_string(g.id),
                  cv::Point(int(g.centroid.x) - 6, int(g.centroid.y) + 4), cv::FONT_HERSHEY_SIMPLEX,
                  font, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path.string(), img)) throw RuntimeError("cannot write " + path.string());
}

std::string write_plots(const fs::path& dir, const GrainAnalysis& a, PsdDiameter d) {
  // Histogram tables first (20 size bins over the measured range, S and S_P in 0.02 bins),
  // so that the script only draws.
  std::vector<double> sizes, s, s_p;
  for (const auto& g : a.grains) {
    if (g.status != GrainStatus::measured) continue;
    sizes.push_back(psd_size_px(g, d) * a.mm_per_px);
    s.push_back(g.sphericity);
    s_p.push_back(g.perimeter_sphericity);
  }
  {
    const auto [lo, hi] = std::minmax_element(sizes.begin(), sizes.end());
    const double w = (*hi - *lo) / 20 + 1e-12;
    std::vector<int> count(21, 0);
    for (double v : sizes) ++count[std::min(20, int((v - *lo) / w))];
    auto out = open_for_writing(dir / "size_histogram.csv");
    out << "d_mm,grains\n";
    for (int b = 0; b < 21; ++b) out << *lo + (b + 0.5) * w << ',' << count[b] << '\n';
  }
  {
    constexpr double w = 0.02;
    std::vector<int> cs(51, 0), csp(51, 0);
    for (double v : s) ++cs[std::clamp(int(v / w), 0, 50)];
    for (double v : s_p) ++csp[std::clamp(int(v / w), 0, 50)];
    auto out = open_for_writing(dir / "sphericity_histogram.csv");
    out << "s,grains_s,grains_s_p\n";
    for (int b = 0; b < 51; ++b)
      if (cs[b] || csp[b] || (b > 0 && (cs[b - 1] || csp[b - 1])))
        out << (b + 0.5) * w << ',' << cs[b] << ',' << csp[b] << '\n';
  }
  const fs::path script = dir / "plots.gp";
  {
    auto out = open_for_writing(script);
    const std::string size_label =
        d == PsdDiameter::feret_min ? "minimum Feret diameter" : "equivalent diameter";
    out << "# Plots of the grain image analysis; run in this folder: gnuplot plots.gp\n"
        << "set terminal pngcairo size 900,600 noenhanced font 'sans,11'\n"
        << "set datafile separator ','\n"
        << "set grid\nset key top left\n"
        << "set output " << gnuplot_quoted("psd.png") << "\n"
        << "set logscale x\nset autoscale xfix\nset xlabel 'size (mm, " << size_label << ")'\n"
        << "set ylabel 'passing by mass'\nset yrange [0:1]\n"
        << "plot " << gnuplot_quoted("psd.csv")
        << " using 1:2 every ::1 with linespoints title 'image analysis'\n"
        << "unset logscale x\nset yrange [0:*]\nset key top right\n"
        << "set style fill solid 0.6 border -1\nset boxwidth 0.9 relative\n"
        << "set output " << gnuplot_quoted("size_histogram.png") << "\n"
        << "set ylabel 'grains'\n"
        << "plot " << gnuplot_quoted("size_histogram.csv")
        << " using 1:2 every ::1 with boxes title 'measured grains'\n"
        << "set output " << gnuplot_quoted("sphericity_histogram.png") << "\n"
        << "set xlabel 'sphericity (S by correlation " << a.correlation << ")'\n"
        << "plot " << gnuplot_quoted("sphericity_histogram.csv")
        << " using 1:2 every ::1 with boxes title 'true sphericity S', '' using 1:3 every ::1 "
           "with linespoints lw 2 title 'perimeter sphericity S_P'\n";
  }
  return run_gnuplot(script, dir / "plots.log");
}

nlohmann::json summary_json(const std::string& image, const GrainAnalysis& a,
                            const ScanDistributions& dist, PsdDiameter d) {
  double s_sum = 0, s2 = 0, sp_sum = 0, mu_sum = 0;
  double s_min = 1, s_max = 0;
  int n = 0;
  for (const auto& g : a.grains) {
    if (g.status != GrainStatus::measured) continue;
    ++n;
    s_sum += g.sphericity;
    s2 += g.sphericity * g.sphericity;
    sp_sum += g.perimeter_sphericity;
    mu_sum += rolling_friction(g.sphericity);
    s_min = std::min(s_min, g.sphericity);
    s_max = std::max(s_max, g.sphericity);
  }
  const double mean = s_sum / n;
  using nlohmann::json;
  return json{
      {"image", image},
      {"width_px", a.image_size.width},
      {"height_px", a.image_size.height},
      {"dpi", a.dpi},
      {"mm_per_px", a.mm_per_px},
      {"threshold",
       {{"method", a.otsu ? "otsu" : "given"},
        {"saturation", a.threshold.level},
        {"background_mean", a.threshold.background_mean},
        {"grain_mean", a.threshold.grain_mean}}},
      {"regions", a.grains.size()},
      {"measured", n},
      {"excluded",
       {{"touches_border", a.count(GrainStatus::touches_border)},
        {"too_small", a.count(GrainStatus::too_small)}}},
      {"psd",
       {{"file", "psd.csv"},
        {"diameter", to_string(d)},
        {"weighting", "mass, proportional to equivalent_diameter^3"},
        {"d10_mm", quantile(dist.psd, 0.1)},
        {"d50_mm", quantile(dist.psd, 0.5)},
        {"d60_mm", quantile(dist.psd, 0.6)},
        {"uniformity_coefficient", quantile(dist.psd, 0.6) / quantile(dist.psd, 0.1)}}},
      {"sphericity",
       {{"file", "sphericity.csv"},
        {"correlation", a.correlation},
        {"weighting", "number"},
        {"mean", mean},
        {"sd", std::sqrt(std::max(0.0, s2 / n - mean * mean))},
        {"min", s_min},
        {"max", s_max},
        {"perimeter_sphericity_mean", sp_sum / n}}},
      {"rolling_friction",
       {{"formula", "mu_r = 0.1963 S^-8.982 (paper eq. 3)"}, {"mean", mu_sum / n}}},
  };
}

}  // namespace shearlab::grains
