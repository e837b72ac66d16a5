#include "analysis/campaign_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/measurement.h"
#include "analysis/state_parameter.h"

namespace shearlab::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

EndState end_state_of(const TestRecord& r, const SteadyStateCriteria& c) {
  if (r.series) {
    const Series& s = *r.series;
    return detect_end_state(s["gamma"], s[kTauColumn], s[kSigmaColumn], s["e"], c);
  }
  // summary.json's critical state is the engine's own verdict on the whole specimen's
  // stress (Love-Weber) over the last 5 % of strain: other stresses and another window
  // than every fit here reads, so it does not stand in for the top plate's series.
  EndState e;
  e.reason = "no test.h5 series (the end state is judged on the top plate's series)";
  return e;
}

void fit_critical_states(SourceAnalysis& a, const AnalysisOptions& o,
                         const std::vector<const TestRecord*>& mono) {
  std::vector<CslPoint> pts;
  for (const TestRecord* r : mono) {
    EndStateRow row{r, end_state_of(*r, o.steady), kNaN};
    if (row.state.reached) {
      pts.push_back({r->test_id, row.state.sigma_z_kPa, row.state.e});
      a.criticals.push_back({r->test_id, "critical", row.state.sigma_z_kPa, row.state.tau_kPa});
    }
    if (r->series) {
      auto p = peak_point((*r->series)[kTauColumn], (*r->series)[kSigmaColumn]);
      p.test_id = r->test_id;
      if (p.sigma_z_kPa > 0) a.peaks.push_back(p);
    }
    a.end_states.push_back(row);
  }
  try {
    a.csl = fit_critical_state_line(pts);
    size_t k = 0;
    for (auto& row : a.end_states)
      if (row.state.reached) row.csl_residual = a.csl->residuals[k++];
  } catch (const std::exception& e) {
    a.csl_error = e.what();
  }
  try {
    a.csl_free = fit_critical_state_line_free_exponent(pts);
  } catch (const std::exception& e) {
    a.csl_free_error = e.what();
  }
  auto fit = [](const std::vector<StressPoint>& p) -> std::optional<FailureLineFit> {
    try {
      return fit_failure_line(p);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  };
  a.phi_peak = fit(a.peaks);
  a.phi_critical = fit(a.criticals);
  std::vector<StressPoint> all = a.peaks;
  all.insert(all.end(), a.criticals.begin(), a.criticals.end());
  a.phi_all = fit(all);
  if (!a.phi_all)
    a.phi_error = "no peak or critical stress point (no monotonic test with a series)";
}

// Tests consolidated to the same stress share a CSR-N curve. Their nominal stresses are
// equal where a spec gives them; lab records carry the stress measured, so a test joins
// the first group within kCsrGroupTolerance of its stress (relative), else starts one.
constexpr double kCsrGroupTolerance = 0.05;

CsrGroup& csr_group(std::vector<CsrGroup>& groups, double sigma_z0_kPa) {
  for (auto& g : groups)
    if (std::abs(sigma_z0_kPa - g.sigma_z0_kPa) <= kCsrGroupTolerance * g.sigma_z0_kPa) return g;
  groups.push_back({});
  groups.back().sigma_z0_kPa = sigma_z0_kPa;
  return groups.back();
}

void liquefaction(SourceAnalysis& a, const AnalysisOptions& o,
                  const std::vector<const TestRecord*>& cyc) {
  LiquefactionOptions lo;
  lo.tan_phi = a.phi_all ? a.phi_all->tan_phi : 0.0;
  lo.failure_line_fraction = o.failure_line_fraction;
  std::vector<CsrGroup> groups;
  for (const TestRecord* r : cyc) {
    LiquefactionRow row;
    row.test = r;
    if (r->series) {
      const Series& s = *r->series;
      const CyclicHistory h{s["cycle"], s["gamma"], s["r_u"], s[kTauColumn], s[kSigmaColumn]};
      row.n_cycles_run = s.rows ? h.cycle.back() : 0.0;
      for (size_t k = 0; k < kLiquefactionCriteria.size(); ++k) {
        try {
          row.n_liq[k] = cycles_to_liquefaction(h, kLiquefactionCriteria[k].criterion, lo);
          if (!row.n_liq[k]) row.note[k] = "not reached";
        } catch (const std::exception& e) {
          row.note[k] = "no failure line";
        }
      }
    } else {
      // the engine's own counts from summary.json
      const auto& n = r->summary.value("n_liq", nlohmann::json::object());
      for (size_t k = 0; k < kLiquefactionCriteria.size(); ++k) {
        const std::string key(kLiquefactionCriteria[k].name);
        if (kLiquefactionCriteria[k].criterion == LiquefactionCriterion::failure_line)
          row.note[k] = "no series (the engine's count takes its assumed tan phi, not the fitted line)";
        else if (n.contains(key) && n[key].is_number())
          row.n_liq[k] = n[key].get<double>();
        else
          row.note[k] = "no series";
      }
    }
    CsrGroup& g = csr_group(groups, r->nominal_sigma_z0_kPa());
    const size_t k = static_cast<size_t>(o.criterion);
    if (row.n_liq[k] && *row.n_liq[k] > 0)
      g.points.push_back({r->test_id, *row.n_liq[k], r->csr()});
    else
      g.not_liquefied.push_back(r->test_id);
    a.liquefaction.push_back(row);
  }
  std::sort(groups.begin(), groups.end(),
            [](const CsrGroup& x, const CsrGroup& y) { return x.sigma_z0_kPa < y.sigma_z0_kPa; });
  for (auto& g : groups) {
    try {
      g.fit = fit_csr_n(g.points);
    } catch (const std::exception& e) {
      g.error = e.what();
    }
    a.csr_n.push_back(std::move(g));
  }
}

void state_table(SourceAnalysis& a, const std::vector<const TestRecord*>& tests) {
  const CriticalStateLine paper{a.paper_csl.Gamma, a.paper_csl.gamma, 0.7};
  for (const TestRecord* r : tests) {
    StateRow row;
    row.test = r;
    row.e0 = r->e0();
    row.sigma_z0_kPa = r->sigma_z0_kPa();
    row.csr = r->csr();
    row.psi0 = a.csl ? state_parameter(row.e0, row.sigma_z0_kPa, a.csl->line) : kNaN;
    row.psi0_paper_csl = state_parameter(row.e0, row.sigma_z0_kPa, paper);
    row.paper = find_paper_test(r->test_id);
    a.table3.push_back(row);
  }
}

}  // namespace

const SourceAnalysis* CampaignAnalysis::find(const std::string& source) const {
  for (const auto& s : sources)
    if (s.source == source) return &s;
  return nullptr;
}

CampaignAnalysis analyse_campaign(const std::vector<TestRecord>& records,
                                  const AnalysisOptions& options) {
  CampaignAnalysis out;
  out.options = options;
  std::vector<std::string> order;
  for (const auto& r : records)
    if (std::find(order.begin(), order.end(), r.source) == order.end()) order.push_back(r.source);
  std::stable_sort(order.begin(), order.end(), [](const std::string& a, const std::string& b) {
    return (a == "DEM") > (b == "DEM");
  });
  for (const auto& source : order) {
    SourceAnalysis a;
    a.source = source;
    a.paper_csl = source == "lab" ? kPaperLabCsl : kPaperDemCsl;
    std::vector<const TestRecord*> mono, cyc, all;
    for (const auto& r : records) {
      if (r.source != source) continue;
      all.push_back(&r);
      if (r.is_monotonic()) mono.push_back(&r);
      if (r.is_cyclic()) cyc.push_back(&r);
    }
    fit_critical_states(a, options, mono);
    liquefaction(a, options, cyc);
    state_table(a, all);
    out.sources.push_back(std::move(a));
  }
  return out;
}

}  // namespace shearlab::analysis
