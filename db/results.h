#pragma once
// Results, artifacts and fits: what the analysis and the report read and write.
// docs/database.md documents these functions.
#include <optional>
#include <string>
#include <vector>

#include "db/database.h"
#include "db/queue.h"

namespace shearlab::db {

// A queryable column of the results table, generated from the stored JSON:
// e.g. {"final_e", "summary", "$.final.e", "REAL"}. Virtual generated columns keep one
// source of truth (the JSON) while `SELECT ... WHERE csr > 0.1` works.
struct ResultColumn {
  std::string name;
  std::string source;     // "summary" or "spec"
  std::string json_path;  // SQLite JSON path
  std::string sql_type;   // REAL, INTEGER or TEXT
};

// Adds the columns that are missing (ALTER TABLE ... ADD COLUMN ... VIRTUAL).
void ensure_result_columns(Database& db, const std::vector<ResultColumn>& columns);

// One done job of a campaign, for the analysis.
struct CampaignResult {
  std::string job_hash;
  std::string test_id;
  std::string protocol;
  std::string spec_json;                      // the resolved test spec
  std::string summary_json;                   // summary.json as the job wrote it
  std::optional<std::string> reference_json;  // the paper's values, if the campaign gave them
  std::string out_dir;
  std::vector<Artifact> artifacts;
  // Path of the named artifact ("test.h5"), or "" if there is none.
  std::string artifact_path(const std::string& name) const;
};

// Every done job of `campaign`, in the campaign's order.
std::vector<CampaignResult> campaign_results(Database& db, const std::string& campaign);

// Artifacts of one job.
std::vector<Artifact> job_artifacts(Database& db, const std::string& job_hash);

// Stores one fit (CSL, failure line, CSR-N curve, ...) for a campaign; returns its id.
std::int64_t record_fit(Database& db, const std::string& campaign, const std::string& kind,
                        const std::string& parameters_json, double now);

struct FitRow {
  std::int64_t id = 0;
  std::string campaign, kind, parameters_json;
  double created = 0;
};
// Fits of a campaign, newest first, optionally of one kind.
std::vector<FitRow> campaign_fits(Database& db, const std::string& campaign,
                                  const std::optional<std::string>& kind = std::nullopt);

}  // namespace shearlab::db
