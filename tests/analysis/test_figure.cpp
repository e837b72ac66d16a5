// Figures as data: the CSV is what is drawn, and several SVGs can share one page.
#include <gtest/gtest.h>

#include "analysis/figure.h"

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
  EXPECT_NE(g.find("$d0_1 using 1:2 with points title \"second\" noenhanced"), std::string::npos)
      << g;
  EXPECT_EQ(g.find("$d0_2"), std::string::npos) << "an empty layer must not be plotted";
  EXPECT_NE(g.find("title \"first, \\\"quoted\\\"\""), std::string::npos) << g;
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
