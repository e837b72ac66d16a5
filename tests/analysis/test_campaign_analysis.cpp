// The campaign-level analysis on in-memory records: which tests enter which fit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/campaign_analysis.h"
#include "analysis/fit_rows.h"
#include "analysis/report_figures.h"

using namespace shearlab::analysis;

namespace {
constexpr double kGamma = 0.805, kSlope = -0.0108;
double e_cs(double s) { return kGamma + kSlope * std::pow(s / 100, 0.7); }

TestRecord record(const std::string& id, const std::string& protocol, double sigma0, double e0,
                  double csr = std::nan("")) {
  TestRecord r;
  r.test_id = id;
  r.protocol = protocol;
  r.source = id.rfind("Exp-", 0) == 0 ? "lab" : "DEM";
  r.summary = {{"test_id", id}, {"protocol", protocol}, {"e0", e0}, {"sigma_z0_kPa", sigma0}};
  if (std::isfinite(csr)) r.summary["csr"] = csr;
  r.series = Series{};
  return r;
}

void set(TestRecord& r, const std::string& name, std::vector<double> v) {
  r.series->rows = v.size();
  r.series->columns[name] = std::move(v);
}

// Drained path reaching the CSL at sigma0 with stress ratio 0.6 (or still hardening).
TestRecord drained(const std::string& id, double sigma0, double gamma_end = 0.25) {
  TestRecord r = record(id, "drained_monotonic", sigma0, e_cs(sigma0) - 0.04);
  std::vector<double> g, tau, sig, e;
  for (int i = 0; i <= 200; ++i) {
    const double x = gamma_end * i / 200, a = std::exp(-x / 0.02);
    g.push_back(x);
    sig.push_back(sigma0);
    tau.push_back(0.6 * sigma0 * (1 - a));
    e.push_back(e_cs(sigma0) - 0.04 * a);
  }
  set(r, "gamma", g);
  set(r, "tau_top_kPa", tau);
  set(r, "sigma_z_top_kPa", sig);
  set(r, "e", e);
  return r;
}

// The same drained path in the periodic cell (constant sigma_zz, no walls).
TestRecord periodic_drained(const std::string& id, double sigma0) {
  TestRecord r = drained(id, sigma0);
  r.protocol = "periodic_drained_simple_shear";
  r.summary["protocol"] = r.protocol;
  return r;
}

// Constant-volume path (box undrained_monotonic or periodic_simple_shear): e stays e0 and
// sigma'_z moves from sigma0 to the stress at which e0 is critical (dense: it rises).
TestRecord constant_volume(const std::string& id, const std::string& protocol, double sigma0,
                           double e0) {
  TestRecord r = record(id, protocol, sigma0, e0);
  const double sigma_cs = 100 * std::pow((e0 - kGamma) / kSlope, 1 / 0.7);
  std::vector<double> g, tau, sig, e;
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.5 * i / 200, a = std::exp(-x / 0.03);
    g.push_back(x);
    sig.push_back(sigma_cs + (sigma0 - sigma_cs) * a);
    tau.push_back(0.6 * sig.back() * (1 - std::exp(-x / 0.01)));
    e.push_back(e0);
  }
  set(r, "gamma", g);
  set(r, "tau_top_kPa", tau);
  set(r, "sigma_z_top_kPa", sig);
  set(r, "e", e);
  return r;
}

// Cyclic path whose r_u rises linearly to 1 at N = n_ru and whose strain stays small.
TestRecord cyclic(const std::string& id, double sigma0, double csr, double n_ru) {
  TestRecord r = record(id, "undrained_cyclic", sigma0, 0.75, csr);
  std::vector<double> n, g, ru, tau, sig;
  for (int i = 0; i <= 400; ++i) {
    const double c = 1.2 * n_ru * i / 400, u = std::min(1.0, c / n_ru);
    n.push_back(c);
    g.push_back(0.001 * std::sin(2 * std::numbers::pi * c));
    ru.push_back(u);
    tau.push_back(csr * sigma0 * std::sin(2 * std::numbers::pi * c));
    sig.push_back(sigma0 * (1 - u));
  }
  set(r, "cycle", n);
  set(r, "gamma", g);
  set(r, "r_u", ru);
  set(r, "tau_top_kPa", tau);
  set(r, "sigma_z_top_kPa", sig);
  return r;
}
}  // namespace

TEST(CampaignAnalysis, tests_not_at_critical_state_are_left_out_of_the_csl) {
  const std::vector<TestRecord> recs{drained("D-100", 100), drained("D-200", 200),
                                     drained("D-400", 400), drained("D-short", 300, 0.04)};
  const auto an = analyse_campaign(recs, {});
  ASSERT_EQ(an.sources.size(), 1u);
  const auto& a = an.sources[0];
  ASSERT_TRUE(a.csl) << a.csl_error;
  EXPECT_EQ(a.csl->n, 3);
  EXPECT_NEAR(a.csl->line.Gamma, kGamma, 1e-6);
  EXPECT_NEAR(a.csl->line.gamma, kSlope, 1e-6);
  EXPECT_FALSE(a.end_states[3].state.reached);
  EXPECT_TRUE(std::isnan(a.end_states[3].csl_residual));
  ASSERT_TRUE(a.phi_critical);
  // the window mean keeps the 0.6 exp(-gamma/0.02) tail, about 1e-5 over gamma 0.2-0.25
  EXPECT_NEAR(a.phi_critical->tan_phi, 0.6, 5e-5);
  // psi0 of every test from the fitted line: e0 was set 0.04 below it
  for (const auto& row : a.table3) EXPECT_NEAR(row.psi0, -0.04, 1e-6) << row.test->test_id;
}

TEST(CampaignAnalysis, csr_n_uses_the_campaign_criterion_and_lists_tests_that_did_not_liquefy) {
  std::vector<TestRecord> recs{drained("D-100", 100), drained("D-200", 200)};
  // r_u reaches 0.95 at 0.95 n_ru: CSR = 0.3 N^-0.4 by construction
  for (double csr : {0.10, 0.12, 0.14}) {
    const double n = std::pow(csr / 0.3, -1 / 0.4);
    recs.push_back(cyclic("C-" + std::to_string(csr), 100, csr, n / 0.95));
  }
  AnalysisOptions o;
  o.criterion = LiquefactionCriterion::ru_0_95;
  const auto an = analyse_campaign(recs, o);
  const auto& a = an.sources[0];
  ASSERT_EQ(a.csr_n.size(), 1u);
  ASSERT_TRUE(a.csr_n[0].fit) << a.csr_n[0].error;
  EXPECT_NEAR(a.csr_n[0].fit->a, 0.3, 1e-3);
  EXPECT_NEAR(a.csr_n[0].fit->b, 0.4, 1e-3);
  // the strain criteria are never met by these small strains
  for (const auto& row : a.liquefaction) {
    EXPECT_FALSE(row.n_liq[0]);
    EXPECT_EQ(row.note[0], "not reached");
    EXPECT_TRUE(row.n_liq[3]) << "the failure line from the drained tests is reached";
  }
  o.criterion = LiquefactionCriterion::gamma_da_7_5;
  const auto strain = analyse_campaign(recs, o);
  EXPECT_EQ(strain.sources[0].csr_n[0].not_liquefied.size(), 3u);
  EXPECT_FALSE(strain.sources[0].csr_n[0].fit);
}

TEST(CampaignAnalysis, csr_n_groups_tests_by_the_stress_they_were_consolidated_to) {
  // Consolidation meets its target to 1 %, so the stresses reached straddle 199.5 kPa: the
  // three tests consolidated to 200 kPa form one curve, the 100 kPa one its own.
  std::vector<TestRecord> recs;
  const std::vector<std::pair<double, double>> tests{{199.45, 0.10}, {199.55, 0.12}, {200.2, 0.14}};
  for (const auto& [reached, csr] : tests) {
    recs.push_back(cyclic("C-" + std::to_string(csr), reached, csr, std::pow(csr / 0.3, -2.5) / 0.95));
    recs.back().spec = {{"consolidation", {{"sigma_z0_kPa", 200.0}}}};
  }
  recs.push_back(cyclic("C-100", 100.4, 0.12, 10));
  recs.back().spec = {{"consolidation", {{"sigma_z0_kPa", 100.0}}}};
  // a lab record has no spec: its measured stress joins the group within 5 % of it
  recs.push_back(cyclic("L-1", 203.0, 0.11, 20));
  recs.back().source = "DEM";
  AnalysisOptions o;
  o.criterion = LiquefactionCriterion::ru_0_95;
  const auto an = analyse_campaign(recs, o);
  const auto& a = an.sources[0];
  ASSERT_EQ(a.csr_n.size(), 2u);
  EXPECT_DOUBLE_EQ(a.csr_n[0].sigma_z0_kPa, 100.0);
  EXPECT_DOUBLE_EQ(a.csr_n[1].sigma_z0_kPa, 200.0);
  EXPECT_EQ(a.csr_n[0].points.size(), 1u);
  EXPECT_EQ(a.csr_n[1].points.size(), 4u);
  EXPECT_TRUE(a.csr_n[1].fit) << a.csr_n[1].error;
}

TEST(CampaignAnalysis, laboratory_records_are_fitted_apart_and_get_their_own_figures) {
  const std::vector<TestRecord> recs{drained("DEM-SS-D-100", 100), drained("DEM-SS-D-200", 200),
                                     drained("Exp-SS-D-100", 100), drained("Exp-SS-D-200", 200)};
  const auto an = analyse_campaign(recs, {});
  ASSERT_EQ(an.sources.size(), 2u);
  EXPECT_EQ(an.sources[0].source, "DEM");
  ASSERT_NE(an.find("lab"), nullptr);
  EXPECT_DOUBLE_EQ(an.find("lab")->paper_csl.Gamma, 0.69);
  EXPECT_EQ(an.find("lab")->csl->n, 2);
  const auto plan = plan_figures(recs, an, "");
  std::vector<std::string> ids;
  for (const auto& f : plan.figures) ids.push_back(f.id);
  for (const char* id : {"csl_dem", "csl_lab", "stress_paths_lab"})
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id;
  for (const auto& a : plan.absent) EXPECT_NE(a.id, "csl_lab");
}

TEST(TestRecord, periodic_protocols_are_monotonic_tests_of_the_periodic_cell) {
  for (const char* p : {"periodic_drained_simple_shear", "periodic_simple_shear"}) {
    const auto r = record("P", p, 200, 0.7);
    EXPECT_TRUE(r.is_monotonic()) << p;
    EXPECT_TRUE(r.is_periodic()) << p;
    EXPECT_FALSE(r.is_cyclic()) << p;
    EXPECT_STREQ(r.apparatus(), "periodic cell") << p;
  }
  EXPECT_TRUE(record("P", "periodic_drained_simple_shear", 200, 0.7).is_drained());
  EXPECT_FALSE(record("P", "periodic_simple_shear", 200, 0.7).is_drained());
  for (const char* p : {"drained_monotonic", "undrained_monotonic", "undrained_cyclic"}) {
    EXPECT_FALSE(record("B", p, 200, 0.7).is_periodic()) << p;
    EXPECT_STREQ(record("B", p, 200, 0.7).apparatus(), "box") << p;
  }
}

TEST(CampaignAnalysis, periodic_drained_end_states_enter_the_csl_beside_the_box_ones) {
  // One box test and three periodic-cell tests, all ending on the line: the fit must use
  // all four (exactly: the drained paths sit at sigma0 and e_cs(sigma0) up to an
  // exp(-gamma/0.02) tail of 1e-6 over the window) and say which came from where.
  const std::vector<TestRecord> recs{drained("D-100", 100), periodic_drained("P-50", 50),
                                     periodic_drained("P-200", 200),
                                     periodic_drained("P-400", 400)};
  const auto an = analyse_campaign(recs, {});
  ASSERT_EQ(an.sources.size(), 1u);
  const auto& a = an.sources[0];
  ASSERT_EQ(a.end_states.size(), 4u);
  ASSERT_TRUE(a.csl) << a.csl_error;
  EXPECT_EQ(a.csl->n, 4);
  EXPECT_NEAR(a.csl->line.Gamma, kGamma, 1e-5);
  EXPECT_NEAR(a.csl->line.gamma, kSlope, 1e-5);
  ASSERT_TRUE(a.csl_free) << a.csl_free_error;  // three or more stresses
  EXPECT_EQ(a.criticals.size(), 4u);            // and the failure line's critical points
  for (const auto& row : a.table3) EXPECT_NEAR(row.psi0, -0.04, 1e-5) << row.test->test_id;
  const auto rows = fit_rows(an);
  const auto csl = std::find_if(rows.begin(), rows.end(), [](const FitRow& f) {
    return f.kind == "csl";
  });
  ASSERT_NE(csl, rows.end());
  EXPECT_EQ(csl->params["tests"].size(), 4u);
  EXPECT_EQ(csl->params["tests_box"], nlohmann::json::array({"D-100"}));
  EXPECT_EQ(csl->params["tests_periodic"], nlohmann::json::array({"P-50", "P-200", "P-400"}));
  const auto free = std::find_if(rows.begin(), rows.end(), [](const FitRow& f) {
    return f.kind == "csl_free_exponent";
  });
  ASSERT_NE(free, rows.end());
  EXPECT_EQ(free->params["tests_periodic"].size(), 3u);
}

TEST(CampaignAnalysis, constant_volume_periodic_test_at_a_steady_state_enters_the_csl) {
  // The periodic cell at constant volume ends where e0 is critical, as the box's
  // undrained test does; one still hardening (sheared too little) is left out.
  std::vector<TestRecord> recs{drained("D-100", 100), drained("D-200", 200),
                               constant_volume("PU-075", "periodic_simple_shear", 200, 0.775)};
  auto hardening = constant_volume("PU-short", "periodic_simple_shear", 200, 0.770);
  for (auto* col : {"gamma", "tau_top_kPa", "sigma_z_top_kPa", "e"}) {
    auto& v = hardening.series->columns[col];
    v.resize(20);  // gamma up to 0.0475: sigma'_z still rising
  }
  hardening.series->rows = 20;
  recs.push_back(hardening);
  const auto an = analyse_campaign(recs, {});
  const auto& a = an.sources[0];
  ASSERT_EQ(a.end_states.size(), 4u);
  EXPECT_TRUE(a.end_states[2].state.reached) << a.end_states[2].state.reason;
  EXPECT_FALSE(a.end_states[3].state.reached);
  ASSERT_TRUE(a.csl) << a.csl_error;
  EXPECT_EQ(a.csl->n, 3);
  // the constant-volume path's window mean keeps a 0.5 exp(-gamma/0.03) tail: about 1e-7
  EXPECT_NEAR(a.csl->line.Gamma, kGamma, 1e-4);
  EXPECT_NEAR(a.csl->line.gamma, kSlope, 1e-4);
}
