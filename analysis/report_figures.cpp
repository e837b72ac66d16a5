#include "analysis/report_figures.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "analysis/measurement.h"
#include "analysis/micromechanics.h"

namespace shearlab::analysis {

namespace {

// Greek letters as UTF-8 text: a browser has no PostScript Symbol font for the SVG.
constexpr const char* kSigmaLabel = "σ'_z [kPa]";
constexpr const char* kTauLabel = "τ [kPa]";
constexpr const char* kGammaLabel = "γ [%]";

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::vector<double> span_vec(std::span<const double> s, double scale = 1.0, bool absolute = false) {
  std::vector<double> v(s.begin(), s.end());
  for (double& x : v) x = (absolute ? std::abs(x) : x) * scale;
  return v;
}

Layer layer(std::string title, std::vector<std::string> names,
            std::vector<std::vector<double>> cols, std::string style) {
  return Layer{std::move(title), std::move(names), std::move(cols), std::move(style)};
}

// A curve sampled on [lo, hi] (log-spaced when `log`).
template <typename F>
Layer curve(std::string title, std::string xn, std::string yn, double lo, double hi, F f,
            std::string style, bool log = false) {
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    const double xv = log ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t;
    x.push_back(xv);
    y.push_back(f(xv));
  }
  return layer(std::move(title), {std::move(xn), std::move(yn)}, {x, y}, std::move(style));
}

constexpr size_t kMaxDiscs = 2000;
constexpr size_t kMaxSegments = 6000;

// A curve's name in a legend: the test id, marked when the test ran in the periodic cell
// (no walls) so that box and periodic curves are told apart.
std::string curve_label(const TestRecord& r) {
  return r.is_periodic() ? r.test_id + " (periodic cell)" : r.test_id;
}

std::string source_label(const std::string& source) {
  return source == "lab" ? "Laboratory" : "DEM";
}

const char* paper_fig(const std::string& source, const char* dem, const char* lab) {
  return source == "lab" ? lab : dem;
}

void add_csl_figure(FigurePlan& plan, const SourceAnalysis& a) {
  Figure f;
  f.id = "csl_" + id_fragment(a.source);
  f.title = source_label(a.source) + ": e - sigma'_z plane with the critical state line (eq. 1)";
  f.paper_ref = paper_fig(a.source, "paper Fig. 7a", "paper Fig. 3a");
  Panel p{"", kSigmaLabel, "void ratio e", {}, {}};
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  std::vector<double> es, ss, es_periodic, ss_periodic;
  for (const auto& row : a.end_states) {
    const TestRecord& r = *row.test;
    if (r.series) {
      p.layers.push_back(layer(curve_label(r), {"sigma_z_kPa", "e"},
                               {span_vec((*r.series)[kSigmaColumn]), span_vec((*r.series)["e"])},
                               "using 1:2 with lines lw 1.5"));
      for (double s : (*r.series)[kSigmaColumn])
        if (s > 0) lo = std::min(lo, s), hi = std::max(hi, s);
    }
    if (row.state.reached) {
      (r.is_periodic() ? ss_periodic : ss).push_back(row.state.sigma_z_kPa);
      (r.is_periodic() ? es_periodic : es).push_back(row.state.e);
    }
  }
  if (p.layers.empty() && ss.empty() && ss_periodic.empty()) {
    plan.absent.push_back(
        {f.id, f.title, "no monotonic " + a.source + " test with a series or an end state"});
    return;
  }
  for (const auto* v : {&ss, &ss_periodic})
    for (double s : *v) lo = std::min(lo, s), hi = std::max(hi, s);
  if (!ss.empty() || ss_periodic.empty())
    p.layers.push_back(layer("end (critical) states, box", {"sigma_z_kPa", "e"}, {ss, es},
                             "using 1:2 with points pt 7 ps 1.3 lc rgb 'black'"));
  if (!ss_periodic.empty())
    p.layers.push_back(layer("end (critical) states, periodic cell", {"sigma_z_kPa", "e"},
                             {ss_periodic, es_periodic},
                             "using 1:2 with points pt 5 ps 1.3 lc rgb 'black'"));
  lo = std::max(1.0, 0.8 * lo), hi = 1.2 * hi;
  if (a.csl) {
    const auto line = a.csl->line;
    p.layers.push_back(curve(
        "CSL fit: Gamma = " + fmt("%.4f", line.Gamma) + ", gamma = " + fmt("%.4f", line.gamma),
        "sigma_z_kPa", "e_cs", lo, hi, [line](double s) { return line.e_cs(s); },
        "using 1:2 with lines lw 2.5 lc rgb 'black'"));
  }
  const CriticalStateLine paper{a.paper_csl.Gamma, a.paper_csl.gamma, 0.7};
  p.layers.push_back(curve(
      "paper CSL: Gamma = " + fmt("%.3f", paper.Gamma) + ", gamma = " + fmt("%.4f", paper.gamma),
      "sigma_z_kPa", "e_cs_paper", lo, hi, [paper](double s) { return paper.e_cs(s); },
      "using 1:2 with lines lw 2 dt 2 lc rgb '#888888'"));
  f.panels.push_back(std::move(p));
  plan.figures.push_back(std::move(f));
}

Layer failure_line_layer(const FailureLineFit& fit, double s_max) {
  return layer("failure line: phi = " + fmt("%.1f", fit.phi_deg) + " +/- " +
                   fmt("%.1f", fit.se_phi_deg) + " deg",
               {"sigma_z_kPa", "tau_failure_kPa"}, {{0.0, s_max}, {0.0, s_max * fit.tan_phi}},
               "using 1:2 with lines lw 2 dt 2 lc rgb 'black'");
}

void add_stress_path_figure(FigurePlan& plan, const SourceAnalysis& a) {
  Figure f;
  f.id = "stress_paths_" + id_fragment(a.source);
  f.title = source_label(a.source) +
            ": monotonic stress paths in the tau - sigma'_z plane with the failure line";
  f.paper_ref = paper_fig(a.source, "paper Fig. 7b", "paper Fig. 3b");
  Panel p{"", kSigmaLabel, kTauLabel, {"set key top left"}, {}};
  double s_max = 0;
  for (const auto& row : a.end_states) {
    const TestRecord& r = *row.test;
    if (!r.series) continue;
    p.layers.push_back(
        layer(curve_label(r), {"sigma_z_kPa", "tau_kPa"},
              {span_vec((*r.series)[kSigmaColumn]), span_vec((*r.series)[kTauColumn], 1.0, true)},
              "using 1:2 with lines lw 1.5"));
    for (double s : (*r.series)[kSigmaColumn]) s_max = std::max(s_max, s);
  }
  if (p.layers.empty()) {
    plan.absent.push_back({f.id, f.title, "no monotonic " + a.source + " test with a series"});
    return;
  }
  auto points = [](const std::vector<StressPoint>& pts, std::vector<double>& s,
                   std::vector<double>& t) {
    for (const auto& q : pts) s.push_back(q.sigma_z_kPa), t.push_back(q.tau_kPa);
  };
  std::vector<double> ps, pt, cs, ct;
  points(a.peaks, ps, pt);
  points(a.criticals, cs, ct);
  p.layers.push_back(layer("peak", {"sigma_z_kPa", "tau_kPa"}, {ps, pt},
                           "using 1:2 with points pt 9 ps 1.4 lc rgb 'black'"));
  p.layers.push_back(layer("critical", {"sigma_z_kPa", "tau_kPa"}, {cs, ct},
                           "using 1:2 with points pt 7 ps 1.2 lc rgb 'black'"));
  if (a.phi_all) p.layers.push_back(failure_line_layer(*a.phi_all, 1.1 * s_max));
  f.panels.push_back(std::move(p));
  plan.figures.push_back(std::move(f));
}

void add_cyclic_figures(FigurePlan& plan, const SourceAnalysis& a,
                        LiquefactionCriterion criterion) {
  for (const auto& row : a.liquefaction) {
    const TestRecord& r = *row.test;
    Figure f;
    f.id = "cyclic_" + id_fragment(r.test_id);
    f.title = r.test_id +
              ": (a) tau and sigma'_z against cycles, (b) stress path, (c) stress-strain loops, "
              "(d) shear strain against cycles";
    f.paper_ref =
        paper_fig(a.source, "paper Fig. 8 (and Fig. 4 for the laboratory)", "paper Fig. 4");
    if (!r.series) {
      plan.absent.push_back({f.id, f.title, "no test.h5 series for " + r.test_id});
      continue;
    }
    const Series& s = *r.series;
    f.rows = 2, f.cols = 2, f.width = 980, f.height = 760;
    const auto n = span_vec(s["cycle"]);
    const auto tau = span_vec(s[kTauColumn]);
    const auto sig = span_vec(s[kSigmaColumn]);
    const auto gam = span_vec(s["gamma"], 100.0);
    Panel pa{"(a)", "cycles N", "stress [kPa]", {}, {}};
    pa.layers.push_back(layer("tau", {"cycle", "tau_kPa"}, {n, tau}, "using 1:2 with lines lw 1"));
    pa.layers.push_back(
        layer("sigma'_z", {"cycle", "sigma_z_kPa"}, {n, sig}, "using 1:2 with lines lw 1.5"));
    Panel pb{"(b)", kSigmaLabel, kTauLabel, {}, {}};
    pb.layers.push_back(
        layer("stress path", {"sigma_z_kPa", "tau_kPa"}, {sig, tau}, "using 1:2 with lines lw 1"));
    if (a.phi_all) {
      const double smax = 1.05 * *std::max_element(sig.begin(), sig.end());
      auto fl = failure_line_layer(*a.phi_all, smax);
      pb.layers.push_back(fl);
      auto neg = fl;
      neg.title.clear();
      for (double& v : neg.columns[1]) v = -v;
      neg.column_names[1] = "minus_tau_failure_kPa";
      pb.layers.push_back(neg);
    }
    Panel pc{"(c)", kGammaLabel, kTauLabel, {}, {}};
    pc.layers.push_back(
        layer("", {"gamma_percent", "tau_kPa"}, {gam, tau}, "using 1:2 with lines lw 1"));
    Panel pd{"(d)", "cycles N", kGammaLabel, {}, {}};
    pd.layers.push_back(
        layer("", {"cycle", "gamma_percent"}, {n, gam}, "using 1:2 with lines lw 1"));
    const auto& nl = row.n_liq[static_cast<size_t>(criterion)];
    if (nl) {
      const double g = *std::max_element(
          gam.begin(), gam.end(), [](double x, double y) { return std::abs(x) < std::abs(y); });
      pd.layers.push_back(
          layer("N_liq (" + std::string(criterion_name(criterion)) + ") = " + fmt("%.2f", *nl),
                {"cycle", "gamma_percent"}, {{*nl, *nl}, {-std::abs(g), std::abs(g)}},
                "using 1:2 with lines lw 2 dt 2 lc rgb 'red'"));
    }
    f.panels = {pa, pb, pc, pd};
    plan.figures.push_back(std::move(f));
  }
}

void add_csr_n_figure(FigurePlan& plan, const CampaignAnalysis& an) {
  Figure f;
  f.id = "csr_n";
  f.title = std::string("CSR against the number of cycles to liquefaction (criterion ") +
            std::string(criterion_name(an.options.criterion)) + ") with CSR = a N^-b per sigma'_z0";
  f.paper_ref = "paper Fig. 9";
  Panel p{"", "cycles to liquefaction N_{liq}", "CSR", {"set logscale x"}, {}};
  for (const auto& a : an.sources) {
    for (const auto& g : a.csr_n) {
      if (g.points.empty()) continue;
      std::vector<double> n, c;
      for (const auto& q : g.points) n.push_back(q.n_liq), c.push_back(q.csr);
      const std::string name = a.source + " " + fmt("%.0f", g.sigma_z0_kPa) + " kPa";
      const bool lab = a.source == "lab";
      p.layers.push_back(
          layer(name, {"n_liq", "csr"}, {n, c},
                lab ? "using 1:2 with points pt 5 ps 1.4" : "using 1:2 with points pt 7 ps 1.4"));
      if (g.fit) {
        const auto fit = *g.fit;
        const double lo = *std::min_element(n.begin(), n.end()) / 1.5,
                     hi = *std::max_element(n.begin(), n.end()) * 1.5;
        p.layers.push_back(curve(
            name + " fit: a = " + fmt("%.3f", fit.a) + ", b = " + fmt("%.3f", fit.b), "n_liq",
            "csr_fit", lo, hi, [fit](double x) { return fit.csr_at(x); },
            std::string("using 1:2 with lines lw 1.5") + (lab ? " dt 2" : ""), true));
      }
    }
  }
  if (!p.has_data()) {
    plan.absent.push_back(
        {f.id, f.title, "no cyclic test liquefied under the criterion (or none was run)"});
    return;
  }
  f.panels.push_back(std::move(p));
  plan.figures.push_back(std::move(f));
}

const TestRecord* pick_micro_test(const std::vector<TestRecord>& records,
                                  const std::string& wanted) {
  if (!wanted.empty()) {
    for (const auto& r : records)
      if (r.test_id == wanted) return &r;
    return nullptr;
  }
  auto first = [&](auto pred) -> const TestRecord* {
    for (const auto& r : records)
      if (r.source == "DEM" && pred(r)) return &r;
    return nullptr;
  };
  const auto near200 = [](const TestRecord& r) { return std::abs(r.sigma_z0_kPa() - 200) < 1; };
  if (auto r = first([&](const TestRecord& r) {
        return r.protocol == "undrained_monotonic" && near200(r) && !r.snapshots.empty();
      }))
    return r;
  // Figures 10-12 are of the box (top and bottom plates, the top-wall profile): a periodic
  // cell only when nothing else has snapshots.
  const auto box_monotonic = [](const TestRecord& r) { return r.is_monotonic() && !r.is_periodic(); };
  if (auto r = first([&](const TestRecord& r) { return box_monotonic(r) && !r.snapshots.empty(); }))
    return r;
  if (auto r = first(
          [](const TestRecord& r) { return r.protocol == "undrained_monotonic" && r.series; }))
    return r;
  if (auto r = first([&](const TestRecord& r) { return box_monotonic(r) && r.series; })) return r;
  return first([](const TestRecord& r) { return !r.snapshots.empty(); });
}

void add_micro_figures(FigurePlan& plan, const std::vector<TestRecord>& records,
                       const std::string& wanted) {
  const TestRecord* r = pick_micro_test(records, wanted);
  const std::string why = wanted.empty() ? "no DEM test with a series or snapshots"
                                         : "test " + wanted + " is not among the results";
  if (!r) {
    plan.absent.push_back(
        {"fig10_shear_stresses", "Shear stress at top, bottom and in the whole specimen", why});
    plan.absent.push_back({"fig11_top_wall", "tau and sigma'_z along the top wall", why});
    plan.absent.push_back({"fig12_fabric", "Contact force network and particle rotations", why});
    return;
  }
  plan.micro_test = r->test_id;
  const bool cyclic = r->is_cyclic();
  const std::string xcol = cyclic ? "cycle" : "gamma";
  // Fig. 10
  {
    Figure f;
    f.id = "fig10_shear_stresses";
    f.title =
        r->test_id + ": shear stress on the top wall, on the bottom wall and in the whole specimen";
    f.paper_ref = "paper Fig. 10";
    if (r->series && r->series->has("tau_top_kPa") && r->series->has("tau_bottom_kPa") &&
        r->series->has("tau_specimen_kPa")) {
      const Series& s = *r->series;
      const auto x = cyclic ? span_vec(s["cycle"]) : span_vec(s["gamma"], 100.0);
      Panel p{"", cyclic ? "cycles N" : kGammaLabel, kTauLabel, {}, {}};
      for (const auto& [col, name] : std::vector<std::pair<std::string, std::string>>{
               {"tau_top_kPa", "top wall"},
               {"tau_bottom_kPa", "bottom wall"},
               {"tau_specimen_kPa", "specimen (Love-Weber)"}})
        p.layers.push_back(layer(name, {cyclic ? "cycle" : "gamma_percent", col},
                                 {x, span_vec(s[col])}, "using 1:2 with lines lw 1.8"));
      f.panels.push_back(std::move(p));
      plan.figures.push_back(std::move(f));
    } else {
      plan.absent.push_back({f.id, f.title, "no tau_top/bottom/specimen series in " + r->test_id});
    }
  }
  // snapshots for Figs. 11 and 12
  const std::vector<double> targets =
      cyclic ? std::vector<double>{0, 1, 5} : std::vector<double>{0.0, 0.1, 0.2};
  std::vector<Snapshot> snaps;
  for (size_t k : pick_snapshots(r->snapshots, targets, cyclic))
    snaps.push_back(r->load_snapshot(r->snapshots[k]));
  std::sort(snaps.begin(), snaps.end(), [&](const Snapshot& a, const Snapshot& b) {
    return cyclic ? a.info.cycle < b.info.cycle : std::abs(a.info.gamma) < std::abs(b.info.gamma);
  });
  auto label = [&](const Snapshot& s) {
    return cyclic ? "N = " + fmt("%.2f", s.info.cycle) : "gamma = " + fmt("%.3f", s.info.gamma);
  };
  // Fig. 11
  {
    Figure f;
    f.id = "fig11_top_wall";
    f.title = r->test_id + ": tau and sigma'_z distributions along the top wall at three strains";
    f.paper_ref = "paper Fig. 11";
    f.rows = 1, f.cols = 2, f.width = 980, f.height = 440;
    Panel pt{"τ on the top wall", "x [mm]", kTauLabel, {}, {}};
    Panel ps{"σ'_z on the top wall", "x [mm]", kSigmaLabel, {}, {}};
    for (const auto& s : snaps) {
      if (s.top_wall_x_mm.empty()) continue;
      pt.layers.push_back(layer(label(s), {"x_mm", "tau_kPa"},
                                {s.top_wall_x_mm, s.top_wall_tau_kPa},
                                "using 1:2 with linespoints lw 1.5 pt 7 ps 0.6"));
      ps.layers.push_back(layer(label(s), {"x_mm", "sigma_z_kPa"},
                                {s.top_wall_x_mm, s.top_wall_sigma_z_kPa},
                                "using 1:2 with linespoints lw 1.5 pt 7 ps 0.6"));
    }
    if (pt.has_data()) {
      f.panels = {pt, ps};
      plan.figures.push_back(std::move(f));
    } else {
      plan.absent.push_back(
          {f.id, f.title,
           r->snapshots.empty() ? "no snapshots in " + r->test_id
                                : "snapshots of " + r->test_id + " hold no top_wall distribution"});
    }
  }
  // Fig. 12
  {
    Figure f;
    f.id = "fig12_fabric";
    f.title = r->test_id +
              ": contact force network (left, line weight by force) and particle rotation about y "
              "(right, degrees) in the x-z plane";
    f.paper_ref = "paper Fig. 12";
    f.cols = 2;
    f.width = 1100;
    f.preamble = {"set palette defined (-1 '#2c7bb6', 0 '#f7f7f7', 1 '#d7191c')",
                  "set style arrow 1 nohead lw 0.4 lc rgb '#c8c8c8'",
                  "set style arrow 2 nohead lw 0.8 lc rgb '#969696'",
                  "set style arrow 3 nohead lw 1.4 lc rgb '#636363'",
                  "set style arrow 4 nohead lw 2.2 lc rgb '#252525'",
                  "set style arrow 5 nohead lw 3.2 lc rgb '#000000'"};
    for (const auto& s : snaps) {
      if (s.n_particles == 0) continue;
      const auto net = contact_force_network(s);
      double mean = 0;
      for (double v : net.force_N) mean += v;
      mean = net.force_N.empty() ? 1.0 : mean / static_cast<double>(net.force_N.size());
      // a large network keeps only its strong part (forces above the mean, the network
      // that carries the deviatoric load), so that the page stays light; the title says so
      const bool thin = net.force_N.size() > kMaxSegments;
      std::vector<double> x1, z1, dx, dz, force, cls;
      for (size_t c = 0; c < net.force_N.size(); ++c) {
        const double rel = net.force_N[c] / (mean > 0 ? mean : 1.0);
        if (thin && rel < 1.0) continue;
        x1.push_back(net.x1_mm[c]);
        z1.push_back(net.z1_mm[c]);
        dx.push_back(net.x2_mm[c] - net.x1_mm[c]);
        dz.push_back(net.z2_mm[c] - net.z1_mm[c]);
        force.push_back(net.force_N[c]);
        cls.push_back(rel < 0.5 ? 1 : rel < 1.0 ? 2 : rel < 1.5 ? 3 : rel < 2.5 ? 4 : 5);
      }
      Panel pf{"forces, " + label(s) + (thin ? " (strong network: above the mean force)" : ""),
               "x [mm]",
               "z [mm]",
               {"set size ratio -1"},
               {}};
      pf.layers.push_back(layer("", {"x1_mm", "z1_mm", "dx_mm", "dz_mm", "force_N", "weight_class"},
                                {x1, z1, dx, dz, force, cls},
                                "using 1:2:3:4:6 with vectors arrowstyle variable"));
      const auto rot = rotation_field(s);
      double m = 0.5;  // degrees: a colour scale of at least +/- 0.5 so that no rotation reads as
                       // no rotation
      for (double v : rot.rotation_deg) m = std::max(m, std::abs(v));
      Panel pr{"rotation, " + label(s),
               "x [mm]",
               "z [mm]",
               {"set size ratio -1", "set colorbox",
                "set cbrange [" + fmt("%g", -m) + ":" + fmt("%g", m) + "]", "set cblabel 'deg'"},
               {}};
      // true-size discs while the SVG stays small; dots beyond (gnuplot writes a disc as a polygon)
      const bool discs = s.n_particles <= kMaxDiscs;
      pr.layers.push_back(layer("", {"x_mm", "z_mm", "radius_mm", "rotation_deg"},
                                {rot.x_mm, rot.z_mm, rot.radius_mm, rot.rotation_deg},
                                discs ? "using 1:2:3:4 with circles lc palette fs solid noborder"
                                      : "using 1:2:4 with points pt 7 ps 0.35 lc palette"));
      f.panels.push_back(std::move(pf));
      f.panels.push_back(std::move(pr));
    }
    if (f.panels.empty()) {
      plan.absent.push_back({f.id, f.title,
                             r->snapshots.empty()
                                 ? "no snapshots in " + r->test_id
                                 : "snapshots of " + r->test_id + " hold no particles"});
    } else {
      f.rows = static_cast<int>(f.panels.size() / 2);
      f.height = 260 * f.rows + 40;
      plan.figures.push_back(std::move(f));
    }
  }
}

void add_fabric_series_figures(FigurePlan& plan, const std::vector<TestRecord>& records) {
  for (const bool cyclic : {false, true}) {
    Figure f;
    f.id = cyclic ? "fabric_cyclic" : "fabric_monotonic";
    f.title = std::string("Coordination number and fraction of sliding contacts against ") +
              (cyclic ? "cycles (cyclic tests)" : "shear strain (monotonic tests)");
    f.rows = 1, f.cols = 2, f.width = 980, f.height = 420;
    Panel pz{"coordination number", cyclic ? "cycles N" : kGammaLabel, "Z", {}, {}};
    Panel ps{"sliding contacts", cyclic ? "cycles N" : kGammaLabel, "fraction sliding", {}, {}};
    for (const auto& r : records) {
      if (r.source != "DEM" || !r.series || r.is_cyclic() != cyclic ||
          !(cyclic || r.is_monotonic()))
        continue;
      const Series& s = *r.series;
      if (!s.has("coordination") || !s.has("sliding_fraction")) continue;
      const auto x = cyclic ? span_vec(s["cycle"]) : span_vec(s["gamma"], 100.0, true);
      const std::string xn = cyclic ? "cycle" : "gamma_percent";
      pz.layers.push_back(layer(curve_label(r), {xn, "coordination"},
                                {x, span_vec(s["coordination"])}, "using 1:2 with lines lw 1.3"));
      ps.layers.push_back(layer(curve_label(r), {xn, "sliding_fraction"},
                                {x, span_vec(s["sliding_fraction"])},
                                "using 1:2 with lines lw 1.3"));
    }
    if (!pz.has_data()) {
      plan.absent.push_back({f.id, f.title,
                             std::string("no ") + (cyclic ? "cyclic" : "monotonic") +
                                 " DEM test with coordination and sliding series"});
      continue;
    }
    f.panels = {pz, ps};
    plan.figures.push_back(std::move(f));
  }
}

// Distinct test ids can share a fragment ("A-1" and "a_1"): a figure id names its files
// and its place in the page and in report.json, so a repeat takes the first free "_N".
void make_ids_unique(std::vector<Figure>& figures) {
  std::set<std::string> used;
  for (auto& f : figures) {
    std::string id = f.id;
    for (int n = 2; used.count(id); ++n) id = f.id + "_" + std::to_string(n);
    f.id = id;
    used.insert(id);
  }
}

}  // namespace

std::string id_fragment(const std::string& test_id) {
  std::string s;
  for (char c : test_id)
    s += std::isalnum(static_cast<unsigned char>(c))
             ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
             : '_';
  return s;
}

FigurePlan plan_figures(const std::vector<TestRecord>& records, const CampaignAnalysis& analysis,
                        const std::string& micro_test) {
  FigurePlan plan;
  for (const char* source : {"DEM", "lab"}) {
    const SourceAnalysis* a = analysis.find(source);
    if (!a) {
      const std::string s = source;
      const std::string what =
          s == "lab" ? "no measured (laboratory) data loaded" : "no DEM results";
      plan.absent.push_back(
          {"csl_" + id_fragment(s), source_label(s) + ": e - sigma'_z plane with the CSL", what});
      plan.absent.push_back({"stress_paths_" + id_fragment(s),
                             source_label(s) + ": tau - sigma'_z stress paths", what});
      plan.absent.push_back(
          {"cyclic_" + id_fragment(s), source_label(s) + ": cyclic test figures", what});
      continue;
    }
    add_csl_figure(plan, *a);
    add_stress_path_figure(plan, *a);
    if (a->liquefaction.empty())
      plan.absent.push_back({"cyclic_" + id_fragment(a->source),
                             source_label(a->source) + ": cyclic test figures",
                             "no undrained cyclic test"});
    add_cyclic_figures(plan, *a, analysis.options.criterion);
  }
  add_csr_n_figure(plan, analysis);
  add_micro_figures(plan, records, micro_test);
  add_fabric_series_figures(plan, records);
  make_ids_unique(plan.figures);
  return plan;
}

}  // namespace shearlab::analysis
