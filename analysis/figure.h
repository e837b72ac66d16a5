#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace shearlab::analysis {

// A figure as data: panels of layers of columns. The same data are written as the
// figure's CSV and fed to gnuplot, so the CSV is exactly what is drawn.
struct Layer {
  std::string title;  // legend entry, empty for none
  std::vector<std::string> column_names;
  std::vector<std::vector<double>> columns;  // equal lengths
  std::string style;                         // gnuplot's "using ... with ..." for this layer
  size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

struct Panel {
  std::string title, xlabel, ylabel;  // gnuplot enhanced text
  std::vector<std::string> settings;  // extra gnuplot commands for this panel ("set logscale x")
  std::vector<Layer> layers;
  bool has_data() const;
};

struct Figure {
  std::string id;         // file stem, [a-z0-9_]+
  std::string title;      // caption in the report
  std::string paper_ref;  // "paper Fig. 7a", empty when the paper has none
  std::vector<Panel> panels;
  int rows = 1, cols = 1;
  int width = 760, height = 520;
  std::vector<std::string> preamble;  // gnuplot commands before the panels (styles, palettes)
};

// Long-format CSV: panel, series, then the union of the layers' column names.
std::string figure_csv(const Figure& f);

// The gnuplot commands that draw f on the current terminal (data inline as datablocks).
std::string gnuplot_body(const Figure& f);

struct RenderedFigure {
  bool ok = false;
  std::string error;  // gnuplot's complaint when !ok
  std::string svg;    // the SVG text, ready to inline in HTML (ids made unique)
  std::filesystem::path png, csv, script;
};

// Writes DIR/<id>.csv, DIR/<id>.gp, and with gnuplot DIR/<id>.svg and DIR/<id>.png.
// `gnuplot` is the program to run. Never throws for a gnuplot failure: says so in error.
RenderedFigure render_figure(const Figure& f, const std::filesystem::path& dir,
                             const std::string& gnuplot);

// Removes the files of DIR named like a figure's (<id>.png, .svg, .csv, .gp, .log, id in
// [a-z0-9_]+) whose id is not in `keep`: a report written again into the same folder
// leaves none of the earlier run's figures behind. Other files are left alone.
void remove_figure_files_except(const std::filesystem::path& dir,
                                const std::vector<std::string>& keep);

// Prefixes every id (and reference to it) in an SVG so that several can share one page;
// drops the XML prolog.
std::string inline_svg(const std::string& svg, const std::string& prefix);

// The gnuplot program to use: $SHEARLAB_GNUPLOT, or "gnuplot" on the PATH; empty if none.
std::string find_gnuplot();

// Text as a gnuplot string literal: single-quoted, so that nothing in it is substituted
// or run (' doubled, line breaks as spaces).
std::string gp_quote(const std::string& s);

// Text as a one-line gnuplot comment ("# ...").
std::string gp_comment(const std::string& s);

}  // namespace shearlab::analysis
