#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/fit_rows.h"
#include "analysis/liquefaction.h"
#include "analysis/report_figures.h"
#include "analysis/test_record.h"

namespace shearlab::analysis {

struct ReportOptions {
  std::filesystem::path out_dir;
  std::string campaign;  // shown in the title; may be empty
  // the campaign's liquefaction criterion for CSR-N; unset: the tests' common
  // spec `stop.liquefaction`, else the default (gamma_da_7.5)
  std::optional<LiquefactionCriterion> criterion;
  // the strain window over which a monotonic test must be steady to count as at its
  // critical state (SteadyStateCriteria::window_gamma); unset: the default 0.05
  std::optional<double> steady_window;
  // the largest changes over that window (SteadyStateCriteria); unset: the defaults
  std::optional<double> steady_e_change, steady_ratio_change;
  std::string micro_test;  // test for Figs. 10-12; empty: chosen as the paper did
  std::string gnuplot;     // program; empty: find_gnuplot()
  std::function<void(const std::string&)> progress;  // one line per step, may be empty
};

struct ReportResult {
  std::filesystem::path html;        // OUT/report.html
  std::vector<std::string> figures;  // ids drawn
  std::vector<AbsentFigure> absent;  // not drawn for lack of data, or failed to render
  std::vector<FitRow> fits;          // what the database's fits table should record
};

// Writes OUT/report.html (one self-contained file: inline SVG figures, tables, provenance),
// OUT/figures/<id>.{png,svg,csv,gp} and OUT/report.json (index and fit rows); figure files
// of an earlier report in OUT that this one does not draw are removed. Throws InputError
// for an empty record list or an OUT that cannot be created (naming --out), RuntimeError
// when a file in it cannot be written.
ReportResult write_report(const std::vector<TestRecord>& records, const ReportOptions& options);

// The records of job output folders (each with summary.json and test.h5). Throws
// InputError naming --from-dirs for a folder given twice.
std::vector<TestRecord> load_job_dirs(const std::vector<std::filesystem::path>& dirs,
                                      const std::function<void(const std::string&)>& progress = {});

}  // namespace shearlab::analysis
