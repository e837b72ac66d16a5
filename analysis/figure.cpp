#include "analysis/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace shearlab::analysis {

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

bool Panel::has_data() const {
  for (const auto& l : layers)
    if (l.rows() > 0) return true;
  return false;
}

std::string gp_quote(const std::string& s) {
  // Single quotes: gnuplot substitutes `command` inside double quotes, never inside single
  // ones, and a single-quoted string has no escapes but '' for '. A line break would end
  // the command, so it becomes a space.
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "''";
    else if (c == '\n' || c == '\r') q += ' ';
    else q += c;
  }
  return q + "'";
}

std::string gp_comment(const std::string& s) {
  // a line break would start a command; a trailing backslash would continue the comment
  // over the next line and hide it
  std::string c;
  for (char ch : s) c += ch == '\n' || ch == '\r' ? ' ' : ch;
  while (!c.empty() && (c.back() == '\\' || c.back() == ' ')) c.pop_back();
  return "# " + c;
}

std::string figure_csv(const Figure& f) {
  std::vector<std::string> names;
  for (const auto& p : f.panels)
    for (const auto& l : p.layers)
      for (const auto& n : l.column_names)
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  std::ostringstream out;
  out << "panel,series";
  for (const auto& n : names) out << ',' << csv_field(n);
  out << '\n';
  for (size_t pi = 0; pi < f.panels.size(); ++pi) {
    const auto& p = f.panels[pi];
    for (const auto& l : p.layers) {
      for (size_t r = 0; r < l.rows(); ++r) {
        out << csv_field(p.title.empty() ? std::to_string(pi + 1) : p.title) << ','
            << csv_field(l.title);
        for (const auto& n : names) {
          out << ',';
          for (size_t c = 0; c < l.column_names.size(); ++c)
            if (l.column_names[c] == n) {
              out << number(l.columns[c][r]);
              break;
            }
        }
        out << '\n';
      }
    }
  }
  return out.str();
}

std::string gnuplot_body(const Figure& f) {
  std::ostringstream g;
  g << "reset\nset encoding utf8\nset grid lc rgb '#dddddd'\nset key top right font ',9' samplen "
       "2\n";
  for (const auto& line : f.preamble) g << line << '\n';
  // datablocks first: multiplot cannot define them between panels
  for (size_t pi = 0; pi < f.panels.size(); ++pi)
    for (size_t li = 0; li < f.panels[pi].layers.size(); ++li) {
      const auto& l = f.panels[pi].layers[li];
      if (l.rows() == 0) continue;
      g << "$d" << pi << '_' << li << " << EOD\n";
      for (size_t r = 0; r < l.rows(); ++r) {
        for (size_t c = 0; c < l.columns.size(); ++c)
          g << (c ? " " : "") << number(l.columns[c][r]);
        g << '\n';
      }
      g << "EOD\n";
    }
  const bool multi = f.panels.size() > 1;
  if (multi) g << "set multiplot layout " << f.rows << ',' << f.cols << "\n";
  for (size_t pi = 0; pi < f.panels.size(); ++pi) {
    const auto& p = f.panels[pi];
    g << "set title " << gp_quote(p.title) << "\nset xlabel " << gp_quote(p.xlabel)
      << "\nset ylabel " << gp_quote(p.ylabel) << '\n';
    for (const auto& s : p.settings) g << s << '\n';
    std::string plots;
    for (size_t li = 0; li < p.layers.size(); ++li) {
      const auto& l = p.layers[li];
      if (l.rows() == 0) continue;
      plots += (plots.empty() ? "" : ", \\\n  ");
      plots += "$d" + std::to_string(pi) + "_" + std::to_string(li) + " " + l.style;
      plots += l.title.empty() ? " notitle" : " title " + gp_quote(l.title) + " noenhanced";
    }
    if (plots.empty()) {
      g << "set label 1 'no data' at graph 0.5, graph 0.5 center\nplot [0:1][0:1] NaN "
           "notitle\nunset label 1\n";
    } else {
      g << "plot " << plots << '\n';
    }
    // panel settings must not leak into the next panel
    g << "unset logscale\nset autoscale\nunset colorbox\nset size noratio\nunset xrange\nunset "
         "yrange\n";
  }
  if (multi) g << "unset multiplot\n";
  return g.str();
}

std::string inline_svg(const std::string& svg, const std::string& prefix) {
  std::string s = svg;
  const auto start = s.find("<svg");
  if (start != std::string::npos) s.erase(0, start);
  for (const char* marker : {" id='", " id=\"", "href='#", "href=\"#", "url(#"}) {
    const std::string m = marker;
    for (size_t pos = s.find(m); pos != std::string::npos;
         pos = s.find(m, pos + m.size() + prefix.size()))
      s.insert(pos + m.size(), prefix);
  }
  return s;
}

std::string find_gnuplot() {
  if (const char* env = std::getenv("SHEARLAB_GNUPLOT"); env && *env) return env;
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    std::string d;
    while (std::getline(dirs, d, ':')) {
      const auto candidate = std::filesystem::path(d) / "gnuplot";
      if (!d.empty() && std::filesystem::exists(candidate)) return candidate.string();
    }
  }
  return {};
}

void remove_figure_files_except(const std::filesystem::path& dir,
                                const std::vector<std::string>& keep) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  std::vector<std::filesystem::path> stale;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const auto& p = e.path();
    const std::string stem = p.stem().string(), ext = p.extension().string();
    const bool figure_file =
        e.is_regular_file(ec) && !stem.empty() &&
        std::all_of(stem.begin(), stem.end(),
                    [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; }) &&
        (ext == ".png" || ext == ".svg" || ext == ".csv" || ext == ".gp" || ext == ".log");
    if (figure_file && std::find(keep.begin(), keep.end(), stem) == keep.end()) stale.push_back(p);
  }
  for (const auto& p : stale) std::filesystem::remove(p, ec);
}

RenderedFigure render_figure(const Figure& f, const std::filesystem::path& dir,
                             const std::string& gnuplot) {
  RenderedFigure r;
  std::filesystem::create_directories(dir);
  r.csv = dir / (f.id + ".csv");
  r.script = dir / (f.id + ".gp");
  r.png = dir / (f.id + ".png");
  const auto svg_path = dir / (f.id + ".svg");
  const auto log_path = dir / (f.id + ".log");
  // an image left by an earlier run must not pass for this one
  std::error_code ec;
  std::filesystem::remove(svg_path, ec);
  std::filesystem::remove(r.png, ec);
  std::ofstream(r.csv) << figure_csv(f);
  const std::string body = gnuplot_body(f);
  {
    std::ofstream gp(r.script);
    gp << gp_comment(f.title) << "\n";
    gp << "set terminal svg size " << f.width << ',' << f.height
       << " dynamic enhanced font 'Arial,12' background rgb 'white'\nset output '"
       << svg_path.filename().string() << "'\n"
       << body << "unset output\n";
    gp << "set terminal pngcairo size " << f.width << ',' << f.height
       << " enhanced font 'Arial,10' background rgb 'white'\nset output '"
       << r.png.filename().string() << "'\n"
       << body << "unset output\n";
  }
  if (gnuplot.empty()) {
    r.error = "gnuplot not found (set SHEARLAB_GNUPLOT or put gnuplot on the PATH)";
    return r;
  }
  // run in the figure folder so the script's relative output names land there
  const std::string cmd = "cd -- " + shell_quote(dir.string()) + " && " + shell_quote(gnuplot) + " " +
                          shell_quote(r.script.filename().string()) + " > " +
                          shell_quote(log_path.filename().string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = read_file(log_path);
  if (rc != 0 || !std::filesystem::exists(svg_path) || !std::filesystem::exists(r.png)) {
    r.error = "gnuplot failed (exit " + std::to_string(rc) + "): " + log.substr(0, 600);
    return r;
  }
  std::filesystem::remove(log_path);
  r.svg = inline_svg(read_file(svg_path), f.id + "_");
  r.ok = true;
  return r;
}

}  // namespace shearlab::analysis
