#include "analysis/report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "analysis/campaign_analysis.h"
#include "analysis/figure.h"
#include "analysis/fit_rows.h"
#include "core/errors.h"
#include "core/version.h"

namespace shearlab::analysis {

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string num(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "&mdash;";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string pm(double v, double se, const char* f = "%.4g") {
  return num(v, f) + (std::isfinite(se) ? " &plusmn; " + num(se, "%.2g") : "");
}

std::string json_str(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return "&mdash;";
  const auto& v = j[key];
  if (v.is_string()) return esc(v.get<std::string>());
  if (v.is_number()) return num(v.get<double>(), "%.6g");
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  return "&mdash;";
}

struct Table {
  std::ostringstream h;
  explicit Table(std::initializer_list<const char*> head, const char* cls = "") {
    h << "<table class=\"" << cls << "\"><thead><tr>";
    for (const char* c : head) h << "<th>" << c << "</th>";
    h << "</tr></thead><tbody>\n";
  }
  Table& row(std::initializer_list<std::string> cells) {
    h << "<tr>";
    for (const auto& c : cells) h << "<td>" << c << "</td>";
    h << "</tr>\n";
    return *this;
  }
  std::string str() const { return h.str() + "</tbody></table>\n"; }
};

LiquefactionCriterion campaign_criterion(const std::vector<TestRecord>& records,
                                         const ReportOptions& o) {
  if (o.criterion) return *o.criterion;
  std::set<std::string> names;
  for (const auto& r : records)
    if (r.spec.is_object() && r.spec.contains("stop") && r.spec["stop"].contains("liquefaction") &&
        r.spec["stop"]["liquefaction"].is_string())
      names.insert(r.spec["stop"]["liquefaction"].get<std::string>());
  if (names.size() == 1) return parse_criterion(*names.begin(), "test spec", "stop.liquefaction");
  return kDefaultLiquefactionCriterion;
}

std::string critical_state_section(const CampaignAnalysis& an) {
  std::ostringstream s;
  for (const auto& a : an.sources) {
    s << "<h3>" << esc(a.source) << ": end states of the monotonic tests</h3>\n";
    if (a.end_states.empty()) {
      s << "<p class=\"absent\">No monotonic " << esc(a.source) << " test.</p>\n";
    } else {
      s << "<p>Box tests and periodic-cell tests (no walls) both enter the critical state line; "
           "the apparatus column says which is which (a box test is what a laboratory measures, "
           "a periodic one the material without the plates).</p>\n";
      Table t({"test", "apparatus", "protocol", "&sigma;'<sub>z0</sub> [kPa]",
               "critical state reached", "e", "&sigma;'<sub>z</sub> [kPa]",
               "&tau;/&sigma;'<sub>z</sub>", "strain window", "residual e &minus; e<sub>cs</sub>",
               "why not reached"});
      for (const auto& r : a.end_states) {
        const auto& st = r.state;
        t.row({esc(r.test->test_id), r.test->apparatus(), esc(r.test->protocol),
               num(r.test->sigma_z0_kPa()),
               st.reached ? "yes" : "<b>no</b>", num(st.e, "%.4f"), num(st.sigma_z_kPa),
               num(st.stress_ratio, "%.3f"),
               st.gamma_to > 0 ? num(st.gamma_from, "%.3f") + "&ndash;" + num(st.gamma_to, "%.3f")
                               : "&mdash;",
               num(r.csl_residual, "%.2e"), esc(st.reason)});
      }
      s << t.str();
    }
  }
  s << "<h3>Critical state line, eq. 1: e<sub>cs</sub> = &Gamma; + &gamma; (&sigma;'<sub>z</sub> / "
       "100 kPa)<sup>n</sup></h3>\n";
  Table t({"data", "fit", "&Gamma;", "&gamma;", "n", "points", "of which box / periodic cell",
           "residual s.d.", "paper &Gamma;", "paper &gamma;"});
  for (const auto& a : an.sources) {
    const std::string pG = num(a.paper_csl.Gamma), pg = num(a.paper_csl.gamma);
    int box = 0, periodic = 0;
    for (const auto& r : a.end_states)
      if (r.state.reached) ++(r.test->is_periodic() ? periodic : box);
    const std::string split = std::to_string(box) + " / " + std::to_string(periodic);
    if (a.csl)
      t.row({esc(a.source), "n fixed", pm(a.csl->line.Gamma, a.csl->se_Gamma),
             pm(a.csl->line.gamma, a.csl->se_gamma), "0.7", std::to_string(a.csl->n), split,
             num(a.csl->residual_sd, "%.2e"), pG, pg});
    else
      t.row({esc(a.source), "n fixed", "<span class=\"absent\">" + esc(a.csl_error) + "</span>", "",
             "", "", split, "", pG, pg});
    if (a.csl_free)
      t.row({esc(a.source), "n free", pm(a.csl_free->line.Gamma, a.csl_free->se_Gamma),
             pm(a.csl_free->line.gamma, a.csl_free->se_gamma),
             pm(a.csl_free->line.exponent, a.csl_free->se_exponent), std::to_string(a.csl_free->n),
             split, num(a.csl_free->residual_sd, "%.2e"), pG, pg});
    else
      t.row({esc(a.source), "n free", "<span class=\"absent\">" + esc(a.csl_free_error) + "</span>",
             "", "", "", split, "", pG, pg});
  }
  s << t.str();
  s << "<h3>Failure line &tau; = &sigma;'<sub>z</sub> tan &phi;</h3>\n";
  Table f({"data", "points", "&phi; [deg]", "tan &phi;", "n", "residual s.d. [kPa]"});
  for (const auto& a : an.sources) {
    for (const auto& [name, fit] :
         std::vector<std::pair<std::string, const std::optional<FailureLineFit>*>>{
             {"peak", &a.phi_peak},
             {"critical", &a.phi_critical},
             {"peak and critical (used for the failure_line criterion)", &a.phi_all}}) {
      if (*fit)
        f.row({esc(a.source), name, pm((*fit)->phi_deg, (*fit)->se_phi_deg, "%.2f"),
               pm((*fit)->tan_phi, (*fit)->se_tan_phi, "%.4f"), std::to_string((*fit)->n),
               num((*fit)->residual_sd, "%.3g")});
      else
        f.row({esc(a.source), name, "<span class=\"absent\">no points</span>", "", "", ""});
    }
  }
  s << f.str();
  return s.str();
}

std::string state_section(const CampaignAnalysis& an) {
  std::ostringstream s;
  s << "<p>&psi;<sub>0</sub> = e<sub>0</sub> &minus; e<sub>cs</sub>(&sigma;'<sub>z0</sub>), with "
       "the CSL fitted to these runs (the end states of their box and periodic-cell monotonic "
       "tests, listed under Critical state) and, for comparison, with the paper's CSL of the same kind of data. Paper values from its Table 3 "
       "(DEM) and Table 1 (laboratory).</p>\n";
  Table t({"test", "apparatus", "loading", "e<sub>0</sub>", "&psi;<sub>0</sub> (fitted CSL)",
           "&psi;<sub>0</sub> (paper CSL)", "&sigma;'<sub>z0</sub> [kPa]", "CSR",
           "paper e<sub>0</sub>", "paper &psi;<sub>0</sub>", "paper &sigma;'<sub>z0</sub>",
           "paper CSR"});
  for (const auto& a : an.sources)
    for (const auto& r : a.table3) {
      const auto* p = r.paper;
      t.row({esc(r.test->test_id), r.test->apparatus(), esc(r.test->protocol), num(r.e0, "%.3f"),
             num(r.psi0, "%.3f"),
             num(r.psi0_paper_csl, "%.3f"), num(r.sigma_z0_kPa), num(r.csr, "%.2f"),
             p ? num(p->e0, "%.2f") : "not in the paper", p ? num(p->psi0, "%.2f") : "",
             p ? num(p->sigma_z0_kPa) : "", p ? num(p->csr, "%.2f") : ""});
    }
  s << t.str();
  return s.str();
}

std::string liquefaction_section(const CampaignAnalysis& an) {
  std::ostringstream s;
  s << "<p>Cycles to liquefaction, interpolated to a fraction of a cycle, under every named "
       "criterion. The campaign's "
       "criterion for CSR&ndash;N is <b>"
    << esc(std::string(criterion_name(an.options.criterion))) << "</b>.</p>\n<ul>";
  for (const auto& c : kLiquefactionCriteria)
    s << "<li><code>" << esc(std::string(c.name)) << "</code>: " << esc(std::string(c.description))
      << "</li>";
  s << "</ul>\n";
  Table t({"test", "&sigma;'<sub>z0</sub> [kPa]", "CSR", "cycles run", "N (gamma_da_7.5)",
           "N (gamma_sa_3.75)", "N (ru_0.95)", "N (failure_line)"});
  bool any = false;
  for (const auto& a : an.sources)
    for (const auto& r : a.liquefaction) {
      any = true;
      std::vector<std::string> n;
      for (size_t k = 0; k < kLiquefactionCriteria.size(); ++k)
        n.push_back(r.n_liq[k] ? num(*r.n_liq[k], "%.2f")
                               : "<span class=\"absent\">" + esc(r.note[k]) + "</span>");
      t.row({esc(r.test->test_id), num(r.test->sigma_z0_kPa()), num(r.test->csr(), "%.2f"),
             num(r.n_cycles_run, "%.2f"), n[0], n[1], n[2], n[3]});
    }
  s << (any ? t.str() : "<p class=\"absent\">No undrained cyclic test in these results.</p>\n");
  s << "<h3>CSR = a N<sup>&minus;b</sup> per &sigma;'<sub>z0</sub> (log-log least squares)</h3>\n";
  Table f({"data", "&sigma;'<sub>z0</sub> [kPa]", "a", "b", "points", "residual s.d. (ln CSR)",
           "not liquefied"});
  for (const auto& a : an.sources)
    for (const auto& g : a.csr_n) {
      std::string nl;
      for (const auto& id : g.not_liquefied) nl += (nl.empty() ? "" : ", ") + esc(id);
      if (g.fit)
        f.row({esc(a.source), num(g.sigma_z0_kPa), pm(g.fit->a, g.fit->se_a),
               pm(g.fit->b, g.fit->se_b), std::to_string(g.fit->n), num(g.fit->residual_sd, "%.3g"),
               nl});
      else
        f.row({esc(a.source), num(g.sigma_z0_kPa),
               "<span class=\"absent\">" + esc(g.error) + "</span>", "",
               std::to_string(g.points.size()), "", nl});
    }
  s << f.str();
  return s.str();
}

std::string provenance_section(const std::vector<TestRecord>& records) {
  double wall = 0, max_i = 0;
  int exceeded_n = 0;
  std::set<std::string> engines;
  for (const auto& r : records) {
    if (r.number("wall_time_s") > 0) wall += r.number("wall_time_s");
    if (r.number("max_inertial_number") > max_i) max_i = r.number("max_inertial_number");
    exceeded_n += r.summary.value("inertial_limit_exceeded", false) ? 1 : 0;
    if (r.summary.contains("engine_version") && r.summary["engine_version"].is_string())
      engines.insert(r.summary["engine_version"].get<std::string>());
  }
  std::string ev;
  for (const auto& e : engines) ev += (ev.empty() ? "" : ", ") + esc(e);
  std::ostringstream s;
  s << "<p>Engine version(s): <code>" << (ev.empty() ? "unknown" : ev)
    << "</code>; total wall time " << num(wall, "%.1f")
    << " s; largest inertial number of any test " << num(max_i, "%.3g") << "; "
    << (exceeded_n ? "<b class=\"warn\">" + std::to_string(exceeded_n) +
                         " test(s) exceeded their inertial-number limit</b>"
                   : std::string("no test exceeded its inertial-number limit"))
    << ".</p>\n";
  Table t({"test", "apparatus", "protocol", "engine version", "spec hash", "particles", "steps",
           "threads",
           "wall time [s]", "time step [s]", "density scaling", "max inertial number",
           "limit exceeded", "test.h5"});
  for (const auto& r : records) {
    const bool exceeded = r.summary.value("inertial_limit_exceeded", false);
    t.row({esc(r.test_id), r.apparatus(), esc(r.protocol), json_str(r.summary, "engine_version"),
           "<code>" + json_str(r.summary, "spec_hash") + "</code>",
           json_str(r.summary, "n_particles"), json_str(r.summary, "steps"),
           json_str(r.summary, "threads"), json_str(r.summary, "wall_time_s"),
           json_str(r.summary, "timestep_s"), json_str(r.summary, "density_scaling"),
           json_str(r.summary, "max_inertial_number"),
           exceeded ? "<b class=\"warn\">yes</b>" : "no",
           r.series ? std::to_string(r.series->rows) + " rows, " +
                          std::to_string(r.snapshots.size()) + " snapshots"
                    : "<span class=\"absent\">none</span>"});
  }
  return s.str() + t.str();
}

constexpr const char* kStyle =
    R"(body{font-family:Arial,Helvetica,sans-serif;margin:2em auto;max-width:1150px;color:#222;line-height:1.4}
h1{font-size:1.6em}h2{border-bottom:2px solid #444;padding-bottom:.2em;margin-top:2em}h3{margin-top:1.5em}
table{border-collapse:collapse;margin:.6em 0;font-size:.85em}th,td{border:1px solid #bbb;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#eee}figure.plot{margin:1.2em 0;padding:.6em;border:1px solid #ddd}figure.plot svg{width:100%;height:auto;display:block}
figcaption{font-size:.9em;color:#444;margin-top:.4em}.absent{color:#a33}.warn{color:#c00}code{font-size:.95em}
.meta{color:#555;font-size:.9em})";

// Checks in the browser that every figure holds a drawn SVG; a missing or empty one is
// a console error, so a headless browser run can tell.
constexpr const char* kCheckScript = R"(<script>
document.addEventListener('DOMContentLoaded', function () {
  var figs = document.querySelectorAll('figure.plot'), ok = 0;
  figs.forEach(function (f) {
    var s = f.querySelector('svg');
    if (!s) { console.error('figure ' + f.id + ' has no SVG'); f.dataset.rendered = 'no'; return; }
    // gnuplot groups each plotted data set as g#..gnuplot_plot_N; the figure says how many it drew
    var plots = s.querySelectorAll('g[id*="gnuplot_plot_"]'), want = Number(f.dataset.layers), drawn = 0;
    plots.forEach(function (g) { var b = g.getBBox(); if (b.width + b.height > 0) drawn++; });
    if (drawn === want && want > 0) { ok++; f.dataset.rendered = 'yes'; }
    else { console.error('figure ' + f.id + ': ' + drawn + ' of ' + want + ' data sets drawn'); f.dataset.rendered = 'no'; }
  });
  document.body.dataset.figuresRendered = ok + '/' + figs.length;
});
</script>)";

std::string figure_html(const Figure& f, const RenderedFigure& r) {
  std::ostringstream s;
  size_t layers = 0;
  for (const auto& p : f.panels)
    for (const auto& l : p.layers) layers += l.rows() > 0;
  s << "<figure class=\"plot\" id=\"fig-" << f.id << "\" data-layers=\"" << layers << "\">\n"
    << r.svg << "\n<figcaption><b>" << esc(f.title) << "</b>";
  if (!f.paper_ref.empty()) s << " (" << esc(f.paper_ref) << ")";
  s << ". Files: <a href=\"figures/" << f.id << ".png\">PNG</a>, <a href=\"figures/" << f.id
    << ".csv\">CSV data</a>, <a href=\"figures/" << f.id
    << ".gp\">gnuplot script</a>.</figcaption>\n</figure>\n";
  return s.str();
}

}  // namespace

std::vector<TestRecord> load_job_dirs(const std::vector<std::filesystem::path>& dirs,
                                      const std::function<void(const std::string&)>& progress) {
  std::vector<TestRecord> out;
  // the same folder twice would enter every table and fit twice
  std::map<std::filesystem::path, std::filesystem::path> seen;  // canonical -> as given
  for (const auto& d : dirs) {
    std::error_code ec;
    auto key = std::filesystem::weakly_canonical(d, ec);
    if (ec) key = d.lexically_normal();
    const auto [at, fresh] = seen.emplace(key, d);
    if (!fresh)
      throw InputError("command line", "--from-dirs",
                       "job folder '" + d.string() + "' is given twice" +
                           (at->second == d ? "" : " (also as '" + at->second.string() + "')"));
  }
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (progress)
      progress("reading [" + std::to_string(i + 1) + "/" + std::to_string(dirs.size()) + "] " +
               dirs[i].string());
    out.push_back(load_test_record(dirs[i]));
  }
  return out;
}

ReportResult write_report(const std::vector<TestRecord>& records, const ReportOptions& o) {
  if (records.empty()) throw InputError("report", "", "no test results to report on");
  const auto say = [&](const std::string& m) {
    if (o.progress) o.progress(m);
  };
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir / "figures", ec);
  if (ec)
    throw InputError(o.out_dir.string(), "--out",
                     "cannot create the report folder: " + ec.message());

  AnalysisOptions ao;
  ao.criterion = campaign_criterion(records, o);
  // checked by the caller
  if (o.steady_window) ao.steady.window_gamma = *o.steady_window;
  if (o.steady_e_change) ao.steady.max_e_change = *o.steady_e_change;
  if (o.steady_ratio_change) ao.steady.max_stress_ratio_change = *o.steady_ratio_change;
  say("fitting: critical states, failure line, cycles to liquefaction, CSR-N");
  const CampaignAnalysis an = analyse_campaign(records, ao);
  FigurePlan plan = plan_figures(records, an, o.micro_test);
  const std::string gnuplot = o.gnuplot.empty() ? find_gnuplot() : o.gnuplot;
  {
    std::vector<std::string> ids;
    for (const auto& f : plan.figures) ids.push_back(f.id);
    remove_figure_files_except(o.out_dir / "figures", ids);
  }

  ReportResult result;
  result.html = o.out_dir / "report.html";
  std::map<std::string, std::string> html_of;  // figure id -> html
  nlohmann::json index = {{"html", "report.html"},
                          {"figures", nlohmann::json::array()},
                          {"absent", nlohmann::json::array()}};
  for (size_t i = 0; i < plan.figures.size(); ++i) {
    const Figure& f = plan.figures[i];
    say("figure [" + std::to_string(i + 1) + "/" + std::to_string(plan.figures.size()) + "] " +
        f.id);
    const RenderedFigure r = render_figure(f, o.out_dir / "figures", gnuplot);
    if (!r.ok) {
      plan.absent.push_back(
          {f.id, f.title, "not rendered: " + r.error + " (data in figures/" + f.id + ".csv)"});
      continue;
    }
    result.figures.push_back(f.id);
    html_of[f.id] = figure_html(f, r);
    index["figures"].push_back({{"id", f.id},
                                {"title", f.title},
                                {"png", "figures/" + f.id + ".png"},
                                {"svg", "figures/" + f.id + ".svg"},
                                {"csv", "figures/" + f.id + ".csv"}});
  }
  result.absent = plan.absent;
  for (const auto& a : plan.absent)
    index["absent"].push_back({{"id", a.id}, {"title", a.title}, {"reason", a.reason}});
  auto figures_with_prefix = [&](const std::string& prefix) {
    std::string s;
    for (const auto& f : plan.figures)
      if (f.id.rfind(prefix, 0) == 0 && html_of.count(f.id)) s += html_of[f.id];
    return s;
  };

  say("writing " + result.html.string());
  std::ostringstream h;
  const std::string title = "shearlab report" + (o.campaign.empty() ? "" : ": " + o.campaign);
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << esc(title)
    << "</title>\n<style>" << kStyle << "</style>\n"
    << kCheckScript << "\n</head><body>\n<h1>" << esc(title) << "</h1>\n<p class=\"meta\">"
    << records.size() << " tests; made by " << esc(version_string())
    << ". Liquefaction criterion: <code>" << esc(std::string(criterion_name(ao.criterion)))
    << "</code>. Critical state: over the last " << num(ao.steady.window_gamma, "%.3g")
    << " of shear strain, e changes by at most " << num(ao.steady.max_e_change, "%.3g")
    << ", &tau;/&sigma;'<sub>z</sub> by " << num(ao.steady.max_stress_ratio_change, "%.3g")
    << " and &sigma;'<sub>z</sub> by " << num(100 * ao.steady.max_sigma_z_relative_change, "%.3g")
    << " %. Stresses are those on the top wall (of the cell in a periodic test); "
       "figures as in Ciantia, Previtali &amp; Cakir (2021).</p>\n"
    << "<nav><a href=\"#tests\">Tests and state parameter</a> &middot; <a "
       "href=\"#critical\">Critical state and failure line</a> &middot; "
       "<a href=\"#cyclic\">Cyclic tests and CSR&ndash;N</a> &middot; <a "
       "href=\"#micro\">Micromechanics</a> &middot; "
       "<a href=\"#absent\">Figures not drawn</a> &middot; <a "
       "href=\"#provenance\">Provenance</a></nav>\n";
  h << "<h2 id=\"tests\">Tests and initial state parameter (paper Tables 1 and 3)</h2>\n"
    << state_section(an);
  h << "<h2 id=\"critical\">Critical state and failure line</h2>\n"
    << critical_state_section(an) << figures_with_prefix("csl_")
    << figures_with_prefix("stress_paths_");
  h << "<h2 id=\"cyclic\">Cyclic tests and CSR&ndash;N</h2>\n"
    << liquefaction_section(an) << figures_with_prefix("csr_n") << figures_with_prefix("cyclic_");
  h << "<h2 id=\"micro\">Micromechanics"
    << (plan.micro_test.empty() ? "" : " of " + esc(plan.micro_test)) << "</h2>\n"
    << figures_with_prefix("fig1") << figures_with_prefix("fabric_");
  h << "<h2 id=\"absent\">Figures not drawn</h2>\n";
  if (plan.absent.empty()) {
    h << "<p>Every figure of the set was drawn.</p>\n";
  } else {
    h << "<ul>\n";
    for (const auto& a : plan.absent)
      h << "<li class=\"absent\" data-figure=\"" << esc(a.id) << "\"><b>" << esc(a.title)
        << "</b>: " << esc(a.reason) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2 id=\"provenance\">Provenance</h2>\n"
    << provenance_section(records) << "</body></html>\n";
  {
    std::ofstream out(result.html);
    out << h.str();
    if (!out) throw RuntimeError(result.html.string() + ": cannot write");
  }
  nlohmann::json fits = nlohmann::json::array();
  result.fits = fit_rows(an);
  for (const auto& r : result.fits)
    fits.push_back({{"kind", r.kind},
                    {"source", r.source},
                    {"sigma_z0_kPa", r.sigma_z0_kPa},
                    {"params", r.params}});
  index["fits"] = fits;
  index["criterion"] = std::string(criterion_name(ao.criterion));
  index["steady_state"] = {{"window_gamma", ao.steady.window_gamma},
                           {"max_stress_ratio_change", ao.steady.max_stress_ratio_change},
                           {"max_e_change", ao.steady.max_e_change},
                           {"max_sigma_z_relative_change", ao.steady.max_sigma_z_relative_change}};
  std::ofstream(o.out_dir / "report.json") << index.dump(2) << '\n';
  return result;
}

}  // namespace shearlab::analysis
