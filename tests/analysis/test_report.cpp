// `shearlab report --from-dirs` on a synthetic campaign written to the job contract, then
// the HTML opened in headless Chromium: no console messages (the report's own check
// writes one for any missing or empty figure) and every expected figure drawn.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "tests/analysis/job_fixture.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using shearlab::test::run_command;
using shearlab::test::run_shearlab;
using shearlab::test::TempDir;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// shell-quoted path (built with append: GCC 12 misreports "'" + s + "'" under -Wrestrict)
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

// The figure set this synthetic campaign must give: all of the DEM set, none of the lab set.
const std::set<std::string> kExpected{"csl_dem",
                                      "stress_paths_dem",
                                      "csr_n",
                                      "fig10_shear_stresses",
                                      "fig11_top_wall",
                                      "fig12_fabric",
                                      "fabric_monotonic",
                                      "fabric_cyclic",
                                      "cyclic_dem_css_u_100_01",
                                      "cyclic_dem_css_u_100_012",
                                      "cyclic_dem_css_u_100_014",
                                      "cyclic_dem_css_u_200_01",
                                      "cyclic_dem_css_u_200_012",
                                      "cyclic_dem_css_u_200_014"};

class ReportOfSyntheticCampaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto dirs = shearlab::test::write_paper_like_campaign(dir_->path() / "jobs");
    std::string args = std::string("report --out ") + q(dir_->path() / "report") + " --from-dirs";
    for (const auto& d : dirs) args.append(" ").append(q(d));
    result_ = new shearlab::test::CommandResult(run_shearlab(args));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static fs::path out() { return dir_->path() / "report"; }
  static TempDir* dir_;
  static shearlab::test::CommandResult* result_;
};
TempDir* ReportOfSyntheticCampaign::dir_ = nullptr;
shearlab::test::CommandResult* ReportOfSyntheticCampaign::result_ = nullptr;

}  // namespace

TEST_F(ReportOfSyntheticCampaign, command_succeeds_with_progress_lines) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  EXPECT_NE(result_->output.find("report: figure [1/"), std::string::npos) << result_->output;
  EXPECT_NE(result_->output.find("report: reading [10/10]"), std::string::npos) << result_->output;
}

TEST_F(ReportOfSyntheticCampaign, every_expected_figure_has_svg_png_and_csv) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const auto index = nlohmann::json::parse(slurp(out() / "report.json"));
  std::set<std::string> drawn;
  for (const auto& f : index["figures"]) drawn.insert(f["id"].get<std::string>());
  EXPECT_EQ(drawn, kExpected);
  const std::string html = slurp(out() / "report.html");
  for (const auto& id : kExpected) {
    const auto png = out() / "figures" / (id + ".png");
    ASSERT_TRUE(fs::exists(png)) << id;
    EXPECT_GT(fs::file_size(png), 3000u) << id;
    EXPECT_EQ(slurp(png).substr(1, 3), "PNG") << id;
    const std::string csv = slurp(out() / "figures" / (id + ".csv"));
    EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 2) << id;
    const auto at = html.find(std::string("id=\"fig-") + id + "\"");
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_EQ(html.find("<svg", at), html.find('\n', at) + 1)
        << id << ": SVG not inline right after the figure tag";
  }
}

TEST_F(ReportOfSyntheticCampaign, laboratory_figures_are_listed_as_absent_not_faked) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const auto index = nlohmann::json::parse(slurp(out() / "report.json"));
  std::set<std::string> absent;
  for (const auto& f : index["absent"]) absent.insert(f["id"].get<std::string>());
  EXPECT_EQ(absent, (std::set<std::string>{"csl_lab", "stress_paths_lab", "cyclic_lab"}));
  EXPECT_FALSE(fs::exists(out() / "figures" / "csl_lab.png"));
  EXPECT_NE(slurp(out() / "report.html").find("no measured (laboratory) data loaded"),
            std::string::npos);
}

TEST_F(ReportOfSyntheticCampaign, fits_recover_the_synthetic_campaign) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  // The fixture's end states lie on the paper's DEM CSL and its cyclic tests follow
  // CSR = 0.25 N^-0.34 at 200 kPa; the fits must find them (CSL exactly, CSR-N within
  // the interpolation of N_liq from 400-row series: 5 % on a, 0.03 on b).
  const auto index = nlohmann::json::parse(slurp(out() / "report.json"));
  bool csl = false, csr200 = false;
  for (const auto& f : index["fits"]) {
    if (f["kind"] == "csl" && f["source"] == "DEM") {
      csl = true;
      // the steady window averages exp(-gamma/0.025) tails of ~5e-5 in e: tolerance 1e-4
      EXPECT_NEAR(f["params"]["Gamma"].get<double>(), 0.805, 1e-4);
      EXPECT_NEAR(f["params"]["gamma"].get<double>(), -0.0108, 1e-4);
      EXPECT_EQ(f["params"]["n"].get<int>(), 4);
    }
    if (f["kind"] == "csr_n" && f["sigma_z0_kPa"].get<double>() == 200) {
      csr200 = true;
      EXPECT_NEAR(f["params"]["a"].get<double>(), 0.25, 0.05 * 0.25);
      EXPECT_NEAR(f["params"]["b"].get<double>(), 0.34, 0.03);
    }
  }
  EXPECT_TRUE(csl);
  EXPECT_TRUE(csr200);
}

namespace {
const fs::path kChromium = "/usr/bin/chromium";

std::string chromium_flags(const TempDir& profile) {
  return std::string(
             " --headless --no-sandbox --disable-gpu --no-first-run "
             "--disable-background-networking "
             "--disable-component-update --disable-sync --user-data-dir=") +
         q(profile.path()) + " --enable-logging=stderr --v=0 ";
}

// The rest of the opening tag of figure `id` in a DOM dump ("" when absent).
std::string figure_tag(const std::string& dom, const std::string& id) {
  const auto at = dom.find(std::string("id=\"fig-") + id + "\"");
  if (at == std::string::npos) return {};
  return dom.substr(at, dom.find('>', at) - at);
}

struct Opened {
  int exit_code = -1;
  std::string dom, log;
};

// Loads a page in headless Chromium (no network) and returns the DOM after load and
// Chromium's log (console messages appear in it as ":CONSOLE" lines).
Opened open_in_chromium(const fs::path& html, const fs::path& scratch) {
  TempDir profile;
  const auto dom_file = scratch / (html.stem().string() + ".dom.html");
  const auto log_file = scratch / (html.stem().string() + ".chromium.log");
  // in a subshell: run_command appends its own 2>&1, which must not steal the log
  const auto r = run_command(
      std::string("(timeout 120 ") + kChromium.string() + chromium_flags(profile) + "--dump-dom " +
      q("file://" + html.string()) + " > " + q(dom_file) + " 2> " + q(log_file) + ")");
  return {r.exit_code, slurp(dom_file), slurp(log_file)};
}
}  // namespace

TEST_F(ReportOfSyntheticCampaign, opens_in_headless_chromium_without_console_errors) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  if (!fs::exists(kChromium)) GTEST_SKIP() << "chromium is not installed";
  const auto page = open_in_chromium(out() / "report.html", dir_->path());
  ASSERT_EQ(page.exit_code, 0) << page.log;
  ASSERT_NE(page.dom.find("</html>"), std::string::npos) << "no DOM dumped";
  // any console line is a failure: the report logs nothing unless a figure is missing or empty
  EXPECT_EQ(page.log.find(":CONSOLE"), std::string::npos) << page.log;
  const std::string n = std::to_string(kExpected.size());
  EXPECT_NE(page.dom.find(std::string("data-figures-rendered=\"") + n + "/" + n + "\""),
            std::string::npos)
      << "the in-page check did not see every figure drawn";
  for (const auto& id : kExpected)
    EXPECT_NE(figure_tag(page.dom, id).find("data-rendered=\"yes\""), std::string::npos) << id;

  TempDir profile;
  const auto shot = dir_->path() / "report.png";
  const auto s =
      run_command(std::string("timeout 120 ") + kChromium.string() + chromium_flags(profile) +
                  "--hide-scrollbars --window-size=1280,2400 --screenshot=" + q(shot) + " " +
                  q("file://" + (out() / "report.html").string()) + " > /dev/null");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 50000u);  // a page of tables and plots, not a blank one
}

TEST_F(ReportOfSyntheticCampaign, chromium_check_catches_a_figure_without_its_svg) {
  // The check above must be able to fail: the same report with one figure's SVG cut out
  // and one data set of another figure gone.
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  if (!fs::exists(kChromium)) GTEST_SKIP() << "chromium is not installed";
  std::string html = slurp(out() / "report.html");
  const auto fig = html.find("id=\"fig-csr_n\"");
  ASSERT_NE(fig, std::string::npos);
  const auto a = html.find("<svg", fig), b = html.find("</svg>", fig);
  html.erase(a, b + 6 - a);
  // and one data set of another figure no longer drawn
  const std::string group = "id=\"csl_dem_gnuplot_plot_1\"";
  const auto g = html.find(group);
  ASSERT_NE(g, std::string::npos);
  html.replace(g, group.size(), "id=\"not_a_plot\"");
  const auto broken = out() / "broken.html";
  std::ofstream(broken) << html;
  const auto page = open_in_chromium(broken, dir_->path());
  ASSERT_EQ(page.exit_code, 0) << page.log;
  EXPECT_NE(page.log.find("figure fig-csr_n has no SVG"), std::string::npos) << page.log;
  EXPECT_NE(figure_tag(page.dom, "csr_n").find("data-rendered=\"no\""), std::string::npos);
  EXPECT_NE(page.log.find("figure fig-csl_dem: "), std::string::npos) << page.log;
  EXPECT_NE(figure_tag(page.dom, "csl_dem").find("data-rendered=\"no\""), std::string::npos);
}

TEST(ReportCommand, campaign_without_a_database_is_an_input_error_naming_it) {
  TempDir dir;
  const auto db = dir / "none.db";
  const auto r = run_shearlab("--db " + q(db) + " report --campaign demo --out " + q(dir / "r"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("none.db"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(db)) << "a report must not create a database";
}

TEST(ReportCommand, unknown_criterion_is_a_usage_error_listing_the_allowed) {
  TempDir dir;
  shearlab::test::write_job_dir(
      dir / "t", {"DEM-SS-D-100", "drained_monotonic", 0.75, 100, 0, 0, 0.6, 30, false, 24});
  const auto r = run_shearlab(std::string("report --criterion gamma_da_5 --out ") + q(dir / "r") +
                              " --from-dirs " + q(dir / "t"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("gamma_sa_3.75"), std::string::npos) << r.output;
}

TEST(ReportCommand, folder_that_is_not_a_job_is_an_input_error_naming_summary_json) {
  TempDir dir;
  const auto r = run_shearlab(std::string("report --quiet --out ") + q(dir / "r") +
                              " --from-dirs " + q(dir.path()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("summary.json"), std::string::npos) << r.output;
}

TEST(ReportCommand, periodic_cell_tests_enter_the_csl_and_are_marked_apart_from_the_box) {
  // A box drained test and three periodic drained ones, all ending on the paper's DEM CSL
  // (the fixture's default), the periodic ones listed first and with snapshots too.
  TempDir dir;
  std::vector<fs::path> dirs;
  for (double s : {50.0, 200.0, 400.0}) {
    const std::string id = "CSL-PDSS-" + std::to_string(static_cast<int>(s));
    dirs.push_back(dir / id);
    shearlab::test::write_job_dir(
        dirs.back(), {id, "periodic_drained_simple_shear", 0.75, s, 0, 0, 0.6, 300, true, 240});
  }
  dirs.push_back(dir / "DEM-SS-D-100");
  shearlab::test::write_job_dir(dirs.back(),
                                {"DEM-SS-D-100", "drained_monotonic", 0.75, 100, 0, 0, 0.6, 300,
                                 true, 240});
  std::string args = std::string("report --quiet --out ") + q(dir / "r") + " --from-dirs";
  for (const auto& d : dirs) args.append(" ").append(q(d));
  const auto r = run_shearlab(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto index = nlohmann::json::parse(slurp(dir / "r" / "report.json"));
  bool csl = false;
  for (const auto& f : index["fits"]) {
    if (f["kind"] != "csl") continue;
    csl = true;
    // as fits_recover_the_synthetic_campaign: tolerance 1e-4 for the windows' tails
    EXPECT_NEAR(f["params"]["Gamma"].get<double>(), 0.805, 1e-4);
    EXPECT_NEAR(f["params"]["gamma"].get<double>(), -0.0108, 1e-4);
    EXPECT_EQ(f["params"]["n"].get<int>(), 4);
    EXPECT_EQ(f["params"]["tests_box"], nlohmann::json::array({"DEM-SS-D-100"}));
    EXPECT_EQ(f["params"]["tests_periodic"].size(), 3u);
  }
  EXPECT_TRUE(csl) << index.dump(1);
  const std::string html = slurp(dir / "r" / "report.html");
  EXPECT_NE(html.find("<td>CSL-PDSS-200</td><td>periodic cell</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>DEM-SS-D-100</td><td>box</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>1 / 3</td>"), std::string::npos) << "box / periodic count of the fit";
  // Figures 10-12 are of the box's plates: the box test, not the first periodic one
  EXPECT_NE(html.find("Micromechanics of DEM-SS-D-100"), std::string::npos);
  EXPECT_NE(slurp(dir / "r" / "figures" / "csl_dem.csv").find("periodic cell"), std::string::npos);
}

TEST(ReportCommand, steady_state_options_set_the_critical_state_window_and_limits) {
  // Tests sheared to gamma 1.0 whose e wobbles by +-0.004 (period 0.03) about the CSL, as
  // a small DEM cell's does: over the default last 0.05 of strain the wobble reads as a
  // trend of 0.0029 (> 0.002, not at critical state); over the last 0.2 as 0.0007.
  TempDir dir;
  std::vector<fs::path> dirs;
  for (double s : {100.0, 200.0, 400.0}) {
    const std::string id = "P-" + std::to_string(static_cast<int>(s));
    dirs.push_back(dir / id);
    shearlab::test::SyntheticTest t{id, "periodic_drained_simple_shear", 0.75, s, 0, 0, 0.6, 400,
                                    false, 240};
    t.gamma_max = 1.0;
    t.e_wobble = 0.004;
    shearlab::test::write_job_dir(dirs.back(), t);
  }
  std::string from = " --from-dirs";
  for (const auto& d : dirs) from.append(" ").append(q(d));
  auto csl_n = [&](const std::string& extra, const fs::path& out) {
    const auto r = run_shearlab("report --quiet --out " + q(out) + extra + from);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto index = nlohmann::json::parse(slurp(out / "report.json"));
    int n = 0;
    for (const auto& f : index["fits"])
      if (f["kind"] == "csl") n = f["params"]["n"].get<int>();
    return std::pair{n, index["steady_state"]["window_gamma"].get<double>()};
  };
  EXPECT_EQ(csl_n("", dir / "default"), std::pair(0, 0.05));
  EXPECT_EQ(csl_n(" --steady-window 0.2", dir / "wide"), std::pair(3, 0.2));
  // or the default window with a looser limit on e: 0.0029 < 0.004
  EXPECT_EQ(csl_n(" --steady-e-change 0.004", dir / "loose"), std::pair(3, 0.05));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "loose" / "report.json"))["steady_state"]
                                 ["max_e_change"]
                                     .get<double>(),
            0.004);
  const auto bad = run_shearlab("report --quiet --steady-window 0 --out " + q(dir / "bad") + from);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--steady-window"), std::string::npos) << bad.output;
}

TEST(ReportCommand, test_id_outside_the_id_pattern_is_refused_and_never_reaches_gnuplot) {
  // gnuplot runs `...` inside double-quoted strings, and a legend entry is a test id: an id
  // from a summary.json must keep to the campaign's pattern [A-Za-z0-9._-]+.
  TempDir dir;
  const auto pwned = dir / "PWNED";
  for (const std::string& id : {"bq`touch " + pwned.string() + "`", std::string("nl\nprint 1")}) {
    TempDir job;
    shearlab::test::write_job_dir(
        job / "t", {id, "drained_monotonic", 0.75, 100, 0, 0, 0.6, 30, false, 24});
    const auto r = run_shearlab(std::string("report --quiet --out ") + q(dir / "r") +
                                " --from-dirs " + q(job / "t"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("summary.json: test_id"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[A-Za-z0-9._-]+"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(pwned)) << "a test id ran a command";
}

TEST(ReportCommand, test_ids_alike_but_for_case_and_punctuation_get_figures_of_their_own) {
  // "demo-CSS-U-200-012" and "demo_CSS_U_200_012" make the same id fragment; each must keep
  // its own figure (files, page section and report.json entry).
  TempDir dir;
  std::vector<fs::path> dirs;
  for (const char* id : {"demo-CSS-U-200-012", "demo_CSS_U_200_012"}) {
    dirs.push_back(dir / "jobs" / id);
    shearlab::test::SyntheticTest t{id, "undrained_cyclic", 0.75, 200, 0.12, 4.0, 0.6, 200,
                                    false, 24};
    shearlab::test::write_job_dir(dirs.back(), t);
  }
  std::string args = std::string("report --quiet --out ") + q(dir / "r") + " --from-dirs";
  for (const auto& d : dirs) args.append(" ").append(q(d));
  const auto r = run_shearlab(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto index = nlohmann::json::parse(slurp(dir / "r" / "report.json"));
  std::vector<std::string> cyclic;
  for (const auto& f : index["figures"]) {
    const auto id = f["id"].get<std::string>();
    if (id.rfind("cyclic_", 0) == 0) cyclic.push_back(id);
  }
  ASSERT_EQ(cyclic.size(), 2u) << index.dump(1);
  EXPECT_NE(cyclic[0], cyclic[1]);
  const std::string html = slurp(dir / "r" / "report.html");
  for (const auto& id : cyclic) {
    EXPECT_NE(html.find("id=\"fig-" + id + "\""), std::string::npos) << id;
    EXPECT_TRUE(fs::exists(dir / "r" / "figures" / (id + ".csv"))) << id;
  }
  // each figure's data are its own test's: the two titles name the two tests
  EXPECT_NE(html.find("<b>demo-CSS-U-200-012:"), std::string::npos);
  EXPECT_NE(html.find("<b>demo_CSS_U_200_012:"), std::string::npos);
}

TEST(ReportCommand, the_same_job_folder_twice_is_an_input_error_naming_it) {
  TempDir dir;
  shearlab::test::write_job_dir(
      dir / "t", {"DEM-SS-D-100", "drained_monotonic", 0.75, 100, 0, 0, 0.6, 30, false, 24});
  const auto r = run_shearlab(std::string("report --quiet --out ") + q(dir / "r") +
                              " --from-dirs " + q(dir / "t") + " " + q(dir / "." / "t"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--from-dirs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((dir / "t").string()), std::string::npos) << r.output;
}

TEST(ReportCommand, an_out_that_is_a_file_is_an_input_error_naming_out_and_left_alone) {
  TempDir dir;
  shearlab::test::write_job_dir(
      dir / "t", {"DEM-SS-D-100", "drained_monotonic", 0.75, 100, 0, 0, 0.6, 30, false, 24});
  std::ofstream(dir / "afile") << "keep\n";
  for (const auto& out : {dir / "afile", dir / "afile" / "r"}) {
    const auto r =
        run_shearlab("report --quiet --out " + q(out) + " --from-dirs " + q(dir / "t"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  }
  EXPECT_EQ(slurp(dir / "afile"), "keep\n");
}

TEST(ReportCommand, a_report_written_again_into_its_folder_leaves_no_stale_figure) {
  TempDir dir;
  shearlab::test::write_job_dir(
      dir / "a", {"DEM-CSS-U-200-01", "undrained_cyclic", 0.75, 200, 0.12, 4.0, 0.6, 200, false,
                  24});
  shearlab::test::write_job_dir(
      dir / "b", {"DEM-SS-D-100", "drained_monotonic", 0.75, 100, 0, 0, 0.6, 30, false, 24});
  auto report = [&](const std::string& dirs) {
    const auto r = run_shearlab("report --quiet --out " + q(dir / "r") + " --from-dirs " + dirs);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  };
  report(q(dir / "a") + " " + q(dir / "b"));
  ASSERT_TRUE(fs::exists(dir / "r" / "figures" / "cyclic_dem_css_u_200_01.csv"));
  std::ofstream(dir / "r" / "figures" / "Notes.txt") << "mine\n";
  report(q(dir / "b"));
  for (const char* ext : {".csv", ".gp", ".svg", ".png"})
    EXPECT_FALSE(fs::exists(dir / "r" / "figures" / (std::string("cyclic_dem_css_u_200_01") + ext)))
        << ext;
  EXPECT_TRUE(fs::exists(dir / "r" / "figures" / "csl_dem.csv"));
  EXPECT_TRUE(fs::exists(dir / "r" / "figures" / "Notes.txt")) << "not a figure's file";
}
