// `shearlab grains` through the built binary: the outputs a campaign reads, and exit code 2
// with a clear message for images and options it cannot use.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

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
