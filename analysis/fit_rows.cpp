#include "analysis/fit_rows.h"

#include <cmath>

namespace shearlab::analysis {

namespace {
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json csl_params(const CslFit& f) {
  return {{"Gamma", num(f.line.Gamma)},
          {"se_Gamma", num(f.se_Gamma)},
          {"gamma", num(f.line.gamma)},
          {"se_gamma", num(f.se_gamma)},
          {"exponent", num(f.line.exponent)},
          {"se_exponent", num(f.se_exponent)},
          {"n", f.n},
          {"residual_sd", num(f.residual_sd)}};
}

nlohmann::json phi_params(const FailureLineFit& f) {
  return {{"phi_deg", num(f.phi_deg)},
          {"se_phi_deg", num(f.se_phi_deg)},
          {"tan_phi", num(f.tan_phi)},
          {"se_tan_phi", num(f.se_tan_phi)},
          {"n", f.n},
          {"residual_sd_kPa", num(f.residual_sd)}};
}
}  // namespace

std::vector<FitRow> fit_rows(const CampaignAnalysis& an) {
  std::vector<FitRow> rows;
  for (const auto& a : an.sources) {
    // the tests in the CSL fits, and which of them are box tests and which periodic-cell
    // (wall-free) ones
    nlohmann::json tests = nlohmann::json::array(), box = tests, periodic = tests;
    for (const auto& e : a.end_states) {
      if (!e.state.reached) continue;
      tests.push_back(e.test->test_id);
      (e.test->is_periodic() ? periodic : box).push_back(e.test->test_id);
    }
    for (const auto& [kind, fit] :
         {std::pair{"csl", &a.csl}, std::pair{"csl_free_exponent", &a.csl_free}}) {
      if (!*fit) continue;
      auto p = csl_params(**fit);
      p["tests"] = tests;
      p["tests_box"] = box;
      p["tests_periodic"] = periodic;
      rows.push_back({kind, a.source, 0, p});
    }
    if (a.phi_peak) rows.push_back({"failure_line_peak", a.source, 0, phi_params(*a.phi_peak)});
    if (a.phi_critical)
      rows.push_back({"failure_line_critical", a.source, 0, phi_params(*a.phi_critical)});
    if (a.phi_all) rows.push_back({"failure_line", a.source, 0, phi_params(*a.phi_all)});
    for (const auto& g : a.csr_n) {
      if (!g.fit) continue;
      nlohmann::json tests = nlohmann::json::array();
      for (const auto& q : g.points) tests.push_back(q.test_id);
      rows.push_back({"csr_n",
                      a.source,
                      g.sigma_z0_kPa,
                      {{"a", num(g.fit->a)},
                       {"se_a", num(g.fit->se_a)},
                       {"b", num(g.fit->b)},
                       {"se_b", num(g.fit->se_b)},
                       {"n", g.fit->n},
                       {"criterion", std::string(criterion_name(an.options.criterion))},
                       {"tests", tests}}});
    }
  }
  return rows;
}

}  // namespace shearlab::analysis
