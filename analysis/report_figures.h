#pragma once
#include <string>
#include <vector>

#include "analysis/campaign_analysis.h"
#include "analysis/figure.h"

namespace shearlab::analysis {

// A figure of the paper's set that could not be drawn, and why (never faked).
struct AbsentFigure {
  std::string id, title, reason;
};

struct FigurePlan {
  std::vector<Figure> figures;
  std::vector<AbsentFigure> absent;
  std::string micro_test;  // the test behind Figs. 10-12, empty if none
};

// The paper's figure set (Figs. 3-4 for laboratory data, 7-12 for DEM) built from the
// records and their fits. `micro_test` picks the test for Figs. 10-12 (empty: the DEM
// undrained monotonic test at 200 kPa, as in the paper, or the nearest there is).
FigurePlan plan_figures(const std::vector<TestRecord>& records, const CampaignAnalysis& analysis,
                        const std::string& micro_test);

// A test id as a figure-id fragment: lower case, [a-z0-9_].
std::string id_fragment(const std::string& test_id);

}  // namespace shearlab::analysis
