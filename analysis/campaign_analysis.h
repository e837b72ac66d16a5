#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/critical_state.h"
#include "analysis/csr_n.h"
#include "analysis/failure_line.h"
#include "analysis/liquefaction.h"
#include "analysis/paper_values.h"
#include "analysis/test_record.h"

namespace shearlab::analysis {

struct AnalysisOptions {
  LiquefactionCriterion criterion = kDefaultLiquefactionCriterion;  // for CSR-N
  SteadyStateCriteria steady;
  double failure_line_fraction = 1.0;
};

struct EndStateRow {
  const TestRecord* test = nullptr;
  EndState state;
  double csl_residual = 0;  // e - e_cs of the fitted line, NaN when not in the fit
};

struct LiquefactionRow {
  const TestRecord* test = nullptr;
  std::array<std::optional<double>, kLiquefactionCriteria.size()> n_liq;  // in registry order
  std::array<std::string, kLiquefactionCriteria.size()> note;             // why there is no number
  double n_cycles_run = 0;  // last cycle of the series
};

struct CsrGroup {
  double sigma_z0_kPa = 0;
  std::vector<CsrPoint> points;  // liquefied tests under the campaign's criterion
  std::vector<std::string> not_liquefied;
  std::optional<CsrNFit> fit;
  std::string error;
};

// Table 3 of the paper, computed from the runs.
struct StateRow {
  const TestRecord* test = nullptr;
  double e0 = 0, sigma_z0_kPa = 0, csr = 0;
  double psi0 = 0;            // with the CSL fitted to these runs (NaN without one)
  double psi0_paper_csl = 0;  // with the paper's CSL of the same source
  const PaperTestRow* paper = nullptr;
};

// Everything fitted for one source of data (DEM runs, or laboratory data).
struct SourceAnalysis {
  std::string source;
  std::vector<EndStateRow> end_states;
  std::optional<CslFit> csl, csl_free;
  std::string csl_error, csl_free_error;
  std::vector<StressPoint> peaks, criticals;
  std::optional<FailureLineFit> phi_peak, phi_critical, phi_all;
  std::string phi_error;
  std::vector<LiquefactionRow> liquefaction;
  std::vector<CsrGroup> csr_n;
  std::vector<StateRow> table3;
  PaperCsl paper_csl{};
};

struct CampaignAnalysis {
  AnalysisOptions options;
  std::vector<SourceAnalysis> sources;  // DEM first, then lab
  const SourceAnalysis* find(const std::string& source) const;
};

// All the fits of a campaign; never throws for data that do not allow a fit (the reason
// is kept in the *_error / note fields instead).
CampaignAnalysis analyse_campaign(const std::vector<TestRecord>& records,
                                  const AnalysisOptions& options);

}  // namespace shearlab::analysis
