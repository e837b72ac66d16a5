// `shearlab grains fit-correlation` and `perimeter-check`: the derivations docs/grains.md
// quotes, written out so that anybody can regenerate them.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/grains/correlation_fit.h"
#include "analysis/grains/gnuplot.h"
#include "analysis/grains/grains_commands.h"
#include "analysis/grains/perimeter_check.h"
#include "core/errors.h"

namespace shearlab::grains {

namespace fs = std::filesystem;

FitCorrelationReport fit_correlation(const FitCorrelationRequest& r) {
  // each bounded so that the sum (and the sample count, times --projections) stays an int
  constexpr int kMaxGrains = 1000000;
  for (const auto& [n, option] : {std::pair{r.ellipsoids, "--ellipsoids"}, {r.polyhedra, "--polyhedra"}})
    if (n < 0 || n > kMaxGrains)
      throw InputError("command line", option,
                       "must be in [0, 1000000], got " + std::to_string(n));
  if (r.ellipsoids + r.polyhedra < 10)
    throw InputError("command line", "--ellipsoids/--polyhedra",
                     "together must be at least 10 grains, got " + std::to_string(r.ellipsoids) +
                         " + " + std::to_string(r.polyhedra));
  if (r.projections < 1 || r.projections > 1000)
    throw InputError("command line", "--projections", "must be in [1, 1000]");
  CorrelationSampleOptions o;
  o.seed = r.seed;
  o.ellipsoids = r.ellipsoids;
  o.polyhedra = r.polyhedra;
  o.projections = r.projections;
  const auto samples = correlation_samples(o);
  const CorrelationFit fit = fit_power_gap(samples);

  std::error_code ec;
  fs::create_directories(r.out_dir, ec);
  if (ec) throw RuntimeError("cannot create " + r.out_dir.string() + ": " + ec.message());
  FitCorrelationReport rep;
  auto open = [&](const char* name) {
    rep.files.push_back(r.out_dir / name);
    std::ofstream out(rep.files.back());
    if (!out) throw RuntimeError("cannot write " + rep.files.back().string());
    out.precision(10);
    return out;
  };
  {
    auto out = open("samples.csv");
    out << "kind,grain,b_over_a,c_over_b,s,s_p\n";
    for (const auto& c : samples)
      out << c.kind << ',' << c.grain << ',' << c.b_over_a << ',' << c.c_over_b << ','
          << c.sphericity << ',' << c.perimeter_sphericity << '\n';
  }
  {
    auto out = open("bins.csv");
    out << "s_p_lo,s_p_hi,n,mean_s,sd_s,fit_at_mid\n";
    for (int b = 0; b < 25; ++b) {
      const double lo = 0.5 + 0.02 * b, hi = lo + 0.02;
      double m = 0, m2 = 0;
      int n = 0;
      for (const auto& c : samples)
        if (c.perimeter_sphericity >= lo &&
            (c.perimeter_sphericity < hi || (b == 24 && c.perimeter_sphericity <= hi)))
          m += c.sphericity, m2 += c.sphericity * c.sphericity, ++n;
      if (n == 0) continue;
      m /= n;
      out << lo << ',' << hi << ',' << n << ',' << m << ','
          << std::sqrt(std::max(0.0, m2 / n - m * m)) << ',' << fit.fit((lo + hi) / 2) << '\n';
    }
  }
  {
    nlohmann::json j{{"form", "S = 1 - alpha (1 - S_P)^beta"},
                     {"alpha", fit.fit.alpha},
                     {"beta", fit.fit.beta},
                     {"n_samples", fit.n},
                     {"rms_residual", fit.rms},
                     {"max_abs_residual", fit.max_abs_residual},
                     {"r_squared", fit.r_squared},
                     {"s_p_range", {fit.s_p_min, fit.s_p_max}},
                     {"seed", r.seed},
                     {"ellipsoids", r.ellipsoids},
                     {"polyhedra", r.polyhedra},
                     {"projections_per_grain", r.projections}};
    auto out = open("fit.json");
    out << j.dump(2) << '\n';
  }
  {
    auto out = open("correlation.gp");
    out << "set terminal pngcairo size 900,700 noenhanced font 'sans,11'\n"
        << "set output " << gnuplot_quoted("correlation.png") << "\n"
        << "set datafile separator ','\nset grid\nset key top left\n"
        << "set xlabel 'perimeter sphericity S_P of a random projection'\n"
        << "set ylabel 'true sphericity S (Wadell)'\nset xrange [0.5:1]\nset yrange [0.5:1]\n"
        << "f(x) = 1 - " << fit.fit.alpha << " * (1 - x)**" << fit.fit.beta << "\n"
        << "plot " << gnuplot_quoted("samples.csv")
        << " every ::1 using (strcol(1) eq 'ellipsoid' ? $6 : NaN):5 with dots lc rgb '#4060c0' "
           "title 'ellipsoids', '' every ::1 using (strcol(1) eq 'polyhedron' ? $6 : NaN):5 with "
           "dots "
           "lc rgb '#c06040' title 'convex polyhedra', "
        << gnuplot_quoted("bins.csv")
        << " every ::1 using (($1+$2)/2):4:5 with yerrorbars lc rgb 'black' pt 7 title 'bin mean "
           "+- sd', "
           "f(x) lw 2 lc rgb '#008000' title 'fit'\n";
  }
  rep.plots = run_gnuplot(r.out_dir / "correlation.gp", r.out_dir / "correlation.log");
  if (rep.plots == "written") rep.files.push_back(r.out_dir / "correlation.png");
  rep.alpha = fit.fit.alpha;
  rep.beta = fit.fit.beta;
  rep.rms = fit.rms;
  rep.r_squared = fit.r_squared;
  rep.n = fit.n;
  return rep;
}

std::string perimeter_check_table() { return to_markdown(perimeter_check()); }

}  // namespace shearlab::grains
