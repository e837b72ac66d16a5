// `shearlab grains` through the built binary: the outputs a campaign reads, and exit code 2
// with a clear message for images and options it cannot use.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "tests/grains/scene.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using shearlab::test::run_command;
using shearlab::test::run_shearlab;
using shearlab::test::TempDir;

namespace {
std::string q(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

std::vector<std::vector<double>> read_csv(const std::filesystem::path& p, std::string& header) {
  std::ifstream in(p);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::stringstream ss(line);
    std::vector<double> row;
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// One disc of the red dye on paper, as a scanner gives it (coverage-blended edges).
cv::Mat3b one_disc(double d_px = 60) {
  return shearlab::grains::test::scan_of(
      {shearlab::grains::ellipse_outline({100.3, 99.6}, d_px / 2, d_px / 2, 0)}, {200, 200});
}

// The area_px of the one measured grain in grains.csv.
double measured_area(const std::filesystem::path& grains_csv) {
  std::ifstream in(grains_csv);
  std::string line;
  std::getline(in, line);  // id,status,x_px,y_px,area_px,...
  double area = NAN;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() > 4 && cells[1] == "measured") area = std::stod(cells[4]);
  }
  return area;
}

void expect_cumulative(const std::filesystem::path& p, const std::string& expected_header) {
  std::string header;
  const auto rows = read_csv(p, header);
  EXPECT_EQ(header, expected_header) << p;
  ASSERT_GE(rows.size(), 2u) << p;
  EXPECT_EQ(rows.front()[1], 0.0) << p;
  EXPECT_EQ(rows.back()[1], 1.0) << p;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GT(rows[i][0], rows[i - 1][0]) << p << " row " << i;
    EXPECT_GE(rows[i][1], rows[i - 1][1]) << p << " row " << i;
  }
}
}  // namespace

TEST(GrainsCli, synth_then_analyze_writes_the_files_a_campaign_reads) {
  TempDir dir;
  auto r = run_shearlab("grains synth --image " + q(dir / "scan.png") +
                        " --width 900 --height 700 --grains 40 --border-grains 3 --seed 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_shearlab("grains analyze " + q(dir / "scan.png") + " --dpi 600 --out " + q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"grains.csv", "psd.csv", "sphericity.csv", "overlay.png", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  expect_cumulative(dir / "out" / "psd.csv", "d_mm,passing");
  expect_cumulative(dir / "out" / "sphericity.csv", "s,cdf");

  std::ifstream truth_in(dir / "scan.csv");
  std::string line;
  std::getline(truth_in, line);
  int inside = 0, border = 0;
  while (std::getline(truth_in, line)) {  // id,cluster,shape,touches_border,...
    std::stringstream ss(line);
    std::string cell;
    for (int c = 0; c < 4; ++c) std::getline(ss, cell, ',');
    (cell == "1" ? border : inside)++;
  }
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["measured"], inside);
  EXPECT_EQ(summary["excluded"]["touches_border"], border);
  EXPECT_EQ(summary["psd"]["diameter"], "feret_min");
  EXPECT_EQ(summary["sphericity"]["correlation"], "synthetic_convex_v1");
}

TEST(GrainsCli, a_missing_file_exits_2_naming_it) {
  const auto r = run_shearlab("grains analyze /nonexistent/scan.png --dpi 600");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/scan.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no such file"), std::string::npos) << r.output;
}

TEST(GrainsCli, an_unreadable_or_empty_image_exits_2) {
  TempDir dir;
  std::ofstream(dir / "empty.png").close();
  std::ofstream(dir / "text.png") << "this is not an image\n";
  for (auto [file, words] : {std::pair{"empty.png", "empty"}, {"text.png", "not a readable"}}) {
    const auto r =
        run_shearlab("grains analyze " + q(dir / file) + " --dpi 600 --out " + q(dir / "o"));
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
  }
}

TEST(GrainsCli, an_all_background_scan_exits_2_saying_so) {
  TempDir dir;
  cv::Mat3b paper(300, 400, cv::Vec3b(222, 229, 233));
  cv::Mat3b noisy = paper.clone();
  cv::randn(noisy, cv::Scalar::all(0), cv::Scalar::all(2));
  noisy += paper;
  for (auto [name, img] : {std::pair{"plain.png", paper}, {"noisy.png", noisy}}) {
    ASSERT_TRUE(cv::imwrite((dir / name).string(), img));
    const auto r =
        run_shearlab("grains analyze " + q(dir / name) + " --dpi 600 --out " + q(dir / "o"));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find("all background"), std::string::npos) << r.output;
  }
}

TEST(GrainsCli, a_wrong_dpi_exits_2_naming_the_option) {
  TempDir dir;
  ASSERT_EQ(run_shearlab("grains synth --image " + q(dir / "s.png") +
                         " --width 400 --height 300 --grains 5")
                .exit_code,
            0);
  for (const char* dpi : {"0", "-300", "1e9", "abc", "nan"}) {
    const auto r = run_shearlab("grains analyze " + q(dir / "s.png") + " --dpi " + dpi + " --out " +
                                q(dir / "o"));
    EXPECT_EQ(r.exit_code, 2) << dpi << ": " << r.output;
    EXPECT_NE(r.output.find("dpi"), std::string::npos) << dpi << ": " << r.output;
  }
  const auto r = run_shearlab("grains analyze " + q(dir / "s.png") + " --out " + q(dir / "o"));
  EXPECT_EQ(r.exit_code, 2) << "--dpi is required: " << r.output;
}

TEST(GrainsCli, an_unknown_correlation_exits_2_listing_the_known_ones) {
  TempDir dir;
  ASSERT_EQ(run_shearlab("grains synth --image " + q(dir / "s.png") +
                         " --width 400 --height 300 --grains 5")
                .exit_code,
            0);
  const auto r = run_shearlab("grains analyze " + q(dir / "s.png") +
                              " --dpi 600 --correlation rorato2019 --out " + q(dir / "o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("synthetic_convex_v1"), std::string::npos) << r.output;
}

TEST(GrainsCli, an_out_folder_name_never_reaches_gnuplot_as_commands) {
  // A line break in --out used to end a gnuplot string and start a command in plots.gp;
  // the script now names its files without the folder and runs in it.
  if (run_command("command -v gnuplot").exit_code != 0) GTEST_SKIP() << "no gnuplot";
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "s.png").string(), one_disc()));
  const auto out = dir / "o\nprint system(\"touch PWNED\")\n#";
  const auto r = run_command("cd " + q(dir.path()) + " && '" + SHEARLAB_BIN +
                             "' grains analyze s.png --dpi 600 --out " + q(out.filename()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("plots: written"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "PWNED")) << "the folder name ran a command";
  EXPECT_FALSE(std::filesystem::exists(out / "PWNED")) << "the folder name ran a command";
  EXPECT_TRUE(std::filesystem::exists(out / "psd.png"));
}

namespace {
// A PNG whose header says width x height (8-bit RGB) and whose data are a stub: enough for a
// reader that checks the size before it decodes.
void write_png_header_only(const std::filesystem::path& p, std::uint32_t width,
                           std::uint32_t height) {
  auto crc32 = [](const std::string& bytes) {
    std::uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
  };
  auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 2, 0, 0, 0};
  std::ofstream(p, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", ihdr)
                                     << chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8))
                                     << chunk("IEND", "");
}
}  // namespace

TEST(GrainsCli, an_image_over_opencvs_pixel_limit_exits_2_naming_the_file_and_the_limit) {
  TempDir dir;
  write_png_header_only(dir / "huge.png", 40000, 30000);
  const auto r = run_shearlab("grains analyze " + q(dir / "huge.png") + " --dpi 600 --out " +
                              q(dir / "o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("huge.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1073741824 px"), std::string::npos) << r.output;
}

TEST(GrainsCli, a_transparent_background_is_composited_over_white_like_the_flattened_scan) {
  // Straight alpha: the dye's colour with alpha = the disc's coverage, and fully transparent
  // (RGB 0) paper around it, against the same disc flattened over white.
  TempDir dir;
  using shearlab::grains::ellipse_outline;
  shearlab::grains::ScanStyle coverage_style;
  coverage_style.paper_bgr = {0, 0, 0};
  coverage_style.noise_sigma = coverage_style.texture_sigma = 0;
  const cv::Mat3b coverage = shearlab::grains::render_scan(
      {200, 200}, {{ellipse_outline({100.3, 99.6}, 30, 30, 0), cv::Scalar(255, 255, 255)}},
      coverage_style);
  const cv::Vec3f dye(40, 60, 190);
  cv::Mat4b rgba(coverage.size());
  cv::Mat3b flat(coverage.size());
  for (int i = 0; i < coverage.rows; ++i)
    for (int j = 0; j < coverage.cols; ++j) {
      const int a = coverage(i, j)[0];
      rgba(i, j) = a ? cv::Vec4b(40, 60, 190, static_cast<uchar>(a)) : cv::Vec4b(0, 0, 0, 0);
      for (int c = 0; c < 3; ++c)
        flat(i, j)[c] = cv::saturate_cast<uchar>(dye[c] * a / 255.0f + 255.0f * (1 - a / 255.0f));
    }
  ASSERT_TRUE(cv::imwrite((dir / "rgba.png").string(), rgba));
  ASSERT_TRUE(cv::imwrite((dir / "flat.png").string(), flat));
  for (const char* name : {"rgba", "flat"}) {
    const auto r = run_shearlab("grains analyze " + q(dir / (std::string(name) + ".png")) +
                                " --dpi 600 --out " + q(dir / name));
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.output;
  }
  const double flat_area = measured_area(dir / "flat" / "grains.csv");
  EXPECT_NEAR(flat_area, 3.14159265 * 30 * 30, 0.01 * 3.14159265 * 30 * 30);
  EXPECT_NEAR(measured_area(dir / "rgba" / "grains.csv"), flat_area, 0.002 * flat_area);
}

TEST(GrainsCli, an_absurd_dpi_is_refused_below_1) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "s.png").string(), one_disc()));
  for (const char* dpi : {"1e-120", "0.5"}) {
    const auto r = run_shearlab("grains analyze " + q(dir / "s.png") + " --dpi " + dpi +
                                " --out " + q(dir / "o"));
    EXPECT_EQ(r.exit_code, 2) << dpi << ": " << r.output;
    EXPECT_NE(r.output.find("--dpi: must be in [1, 100000]"), std::string::npos) << r.output;
  }
  const auto r = run_shearlab("grains analyze " + q(dir / "s.png") + " --dpi 1 --out " +
                              q(dir / "one"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string header;
  for (const auto& row : read_csv(dir / "one" / "psd.csv", header))
    for (double v : row) EXPECT_TRUE(std::isfinite(v)) << "psd.csv at 1 dpi";
}

TEST(GrainsCli, a_scan_without_colour_contrast_says_so) {
  TempDir dir;
  cv::Mat gray1, gray;  // one channel, and the same grey as three equal channels
  cv::cvtColor(one_disc(), gray1, cv::COLOR_BGR2GRAY);
  cv::cvtColor(gray1, gray, cv::COLOR_GRAY2BGR);
  const cv::Mat3b red(200, 200, cv::Vec3b(30, 30, 200));
  ASSERT_TRUE(cv::imwrite((dir / "gray.png").string(), gray1));
  ASSERT_TRUE(cv::imwrite((dir / "gray3.png").string(), gray));
  ASSERT_TRUE(cv::imwrite((dir / "red.png").string(), red));
  for (auto [name, words] : {std::pair{"gray.png", "grayscale"},
                             {"gray3.png", "grayscale"},
                             {"red.png", "saturated all over"}}) {
    const auto r = run_shearlab("grains analyze " + q(dir / name) + " --dpi 600 --out " +
                                q(dir / "o"));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find("no colour contrast"), std::string::npos) << name << ": " << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << name << ": " << r.output;
    EXPECT_EQ(r.output.find("all background"), std::string::npos) << name << ": " << r.output;
  }
}

TEST(GrainsCli, output_paths_that_cannot_be_written_exit_2_naming_the_option) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "s.png").string(), one_disc()));
  std::ofstream(dir / "afile") << "keep\n";
  const std::string small = " --width 200 --height 200 --grains 2";
  struct Case {
    std::string args, option;
  };
  for (const auto& c : std::vector<Case>{
           {"grains analyze " + q(dir / "s.png") + " --dpi 600 --out " + q(dir / "afile"), "--out"},
           {"grains analyze " + q(dir / "s.png") + " --dpi 600 --out " + q(dir / "afile" / "o"),
            "--out"},
           {"grains synth" + small + " --image " + q(dir / "afile" / "scan.png"), "--image"},
           {"grains synth" + small + " --image " + q(dir / "x.png") + " --truth " +
                q(dir / "afile" / "t.csv"),
            "--truth"},
           {"grains fit-correlation --ellipsoids 10 --polyhedra 0 --projections 1 --out " +
                q(dir / "afile"),
            "--out"}}) {
    const auto r = run_shearlab(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.option), std::string::npos) << c.args << ": " << r.output;
  }
  std::ifstream in(dir / "afile");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "keep\n");
}

TEST(GrainsCli, a_truth_file_that_is_the_image_is_refused) {
  TempDir dir;
  const auto r = run_shearlab("grains synth --width 200 --height 200 --grains 2 --image " +
                              q(dir / "s.png") + " --truth " + q(dir / "." / "s.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--truth"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "s.png"));
}

TEST(GrainsCli, fit_correlation_counts_are_each_in_range_and_together_at_least_10) {
  TempDir dir;
  struct Case {
    std::string args, words;
  };
  for (const auto& c : std::vector<Case>{
           {"--ellipsoids -1", "--ellipsoids: must be in [0, 1000000], got -1"},
           {"--polyhedra 2000000", "--polyhedra: must be in [0, 1000000], got 2000000"},
           {"--ellipsoids 3 --polyhedra 4", "at least 10 grains, got 3 + 4"}}) {
    const auto r =
        run_shearlab("grains fit-correlation " + c.args + " --out " + q(dir / "o"));
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.words), std::string::npos) << c.args << ": " << r.output;
  }
}
