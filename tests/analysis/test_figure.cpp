// Figures as data: the CSV is what is drawn, and several SVGs can share one page.
#include <gtest/gtest.h>

#include "analysis/figure.h"

#include <filesystem>
#include <fstream>

#include "tests/support/temp_dir.h"

using namespace shearlab::analysis;

namespace {
Figure two_layer_figure() {
  Figure f;
  f.id = "demo";
  Panel p{"(a)", "x", "y", {}, {}};
  p.layers.push_back({"first, \"quoted\"", {"x", "y"}, {{1, 2}, {3, 4}}, "using 1:2 with lines"});
  p.layers.push_back({"second", {"x", "z"}, {{5}, {6}}, "using 1:2 with points"});
  p.layers.push_back({"empty", {"x", "y"}, {{}, {}}, "using 1:2 with lines"});
  f.panels.push_back(p);
  return f;
}
}  // namespace

TEST(FigureCsv, is_long_format_over_the_union_of_columns) {
  EXPECT_EQ(figure_csv(two_layer_figure()),
            "panel,series,x,y,z\n"
            "(a),\"first, \"\"quoted\"\"\",1,3,\n"
            "(a),\"first, \"\"quoted\"\"\",2,4,\n"
            "(a),second,5,,6\n");
}

TEST(FigureScript, plots_every_non_empty_layer_from_its_datablock) {
  const std::string g = gnuplot_body(two_layer_figure());
  EXPECT_NE(g.find("$d0_0 << EOD\n1 3\n2 4\nEOD"), std::string::npos) << g;
  EXPECT_NE(g.find("$d0_1 using 1:2 with points title 'second' noenhanced"), std::string::npos)
      << g;
  EXPECT_EQ(g.find("$d0_2"), std::string::npos) << "an empty layer must not be plotted";
  EXPECT_NE(g.find("title 'first, \"quoted\"'"), std::string::npos) << g;
}

TEST(InlineSvg, prefixes_ids_and_their_references_and_drops_the_prolog) {
  const std::string svg =
      "<?xml version=\"1.0\"?>\n<svg viewBox=\"0 0 1 1\">\n<g id=\"gnuplot_canvas\">"
      "<path id='gpPt0' d='M0,0'/><use xlink:href='#gpPt0'/><rect fill=\"url(#grad)\"/></g></svg>";
  const std::string out = inline_svg(svg, "f1_");
  EXPECT_EQ(out.rfind("<svg", 0), 0u) << out;
  EXPECT_NE(out.find("id=\"f1_gnuplot_canvas\""), std::string::npos) << out;
  EXPECT_NE(out.find("id='f1_gpPt0'"), std::string::npos) << out;
  EXPECT_NE(out.find("href='#f1_gpPt0'"), std::string::npos) << out;
  EXPECT_NE(out.find("url(#f1_grad)"), std::string::npos) << out;
}

TEST(GnuplotText, is_single_quoted_so_that_nothing_in_it_is_substituted_or_run) {
  // gnuplot runs `...` inside double quotes; in single quotes only '' means anything
  EXPECT_EQ(gp_quote("a`touch x`\"b\\c"), "'a`touch x`\"b\\c'");
  EXPECT_EQ(gp_quote("it's"), "'it''s'");
  EXPECT_EQ(gp_quote("one\nprint system('x')\r"), "'one print system(''x'') '");
  EXPECT_EQ(gp_comment("title\nprint 1\\"), "# title print 1");
}

TEST(GnuplotText, a_title_with_a_command_in_backquotes_or_a_line_break_runs_nothing) {
  if (find_gnuplot().empty()) GTEST_SKIP() << "no gnuplot";
  shearlab::test::TempDir dir;
  const std::string touch = "touch " + (dir.path() / "PWNED").string();
  Figure f;
  f.id = "demo";
  f.title = "caption\n!" + touch + "_a\nprint system('" + touch + "_b')";
  Panel p{"`" + touch + "_c`", "x\n!" + touch + "_d", "y", {}, {}};
  p.layers.push_back({"`" + touch + "_e`", {"x", "y"}, {{1, 2}, {3, 4}}, "using 1:2 with lines"});
  f.panels.push_back(p);
  const auto r = render_figure(f, dir.path() / "figures", find_gnuplot());
  EXPECT_TRUE(r.ok) << r.error;
  for (const char* suffix : {"_a", "_b", "_c", "_d", "_e"})
    EXPECT_FALSE(std::filesystem::exists(dir.path() / (std::string("PWNED") + suffix))) << suffix;
}

TEST(FigureFiles, only_the_files_of_figures_not_kept_are_removed) {
  shearlab::test::TempDir dir;
  for (const char* name : {"old.png", "old.csv", "kept.svg", "Notes.csv", "readme.txt"})
    std::ofstream(dir.path() / name) << "x";
  remove_figure_files_except(dir.path(), {"kept"});
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "old.png"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "old.csv"));
  for (const char* name : {"kept.svg", "Notes.csv", "readme.txt"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / name)) << name;
}
