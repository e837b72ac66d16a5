#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/campaign_analysis.h"

namespace shearlab::analysis {

// One fitted result as the database's `fits` table keeps it: what was fitted (kind:
// csl, csl_free_exponent, failure_line_peak, failure_line_critical, failure_line,
// csr_n), for which data (source, and sigma'_z0 for CSR-N), and the parameters with
// their standard errors and the tests used, as JSON.
struct FitRow {
  std::string kind;
  std::string source;
  double sigma_z0_kPa = 0;  // 0 when the fit is not per stress
  nlohmann::json params;
};

std::vector<FitRow> fit_rows(const CampaignAnalysis& analysis);

}  // namespace shearlab::analysis
