#include "db/results.h"

#include <regex>
#include <set>

#include "core/errors.h"

namespace shearlab::db {

namespace {

std::set<std::string> result_column_names(Database& db) {
  std::set<std::string> names;
  Statement s(db, "SELECT name FROM pragma_table_xinfo('results')");
  while (s.step()) names.insert(s.column_text(0));
  return names;
}

}  // namespace

void ensure_result_columns(Database& db, const std::vector<ResultColumn>& columns) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  static const std::regex json_path(R"(\$(\.[A-Za-z0-9_]+|\."[A-Za-z0-9_.]+")+)");
  // Cheap check first, without the write lock: usually nothing is missing.
  std::set<std::string> existing = result_column_names(db);
  bool any_missing = false;
  for (const auto& c : columns) any_missing = any_missing || !existing.count(c.name);
  if (!any_missing) return;
  Transaction tx(db);
  // Read again under the write lock: another process opening the same new file may have
  // added them since, and adding one twice fails ("duplicate column name").
  existing = result_column_names(db);
  for (const auto& c : columns) {
    if (existing.count(c.name)) continue;
    // Column definitions are code, not user input; still refuse anything odd because
    // they are spliced into DDL.
    if (!std::regex_match(c.name, identifier) || !std::regex_match(c.json_path, json_path) ||
        (c.source != "summary" && c.source != "spec") ||
        (c.sql_type != "REAL" && c.sql_type != "INTEGER" && c.sql_type != "TEXT")) {
      throw RuntimeError("database: bad result column definition " + c.name);
    }
    db.exec("ALTER TABLE results ADD COLUMN " + c.name + " " + c.sql_type +
            " GENERATED ALWAYS AS (json_extract(" + c.source + ", '" + c.json_path + "')) VIRTUAL");
    existing.insert(c.name);
  }
  tx.commit();
}

std::string CampaignResult::artifact_path(const std::string& name) const {
  for (const auto& a : artifacts) {
    if (a.name == name) return a.path;
  }
  return {};
}

std::vector<Artifact> job_artifacts(Database& db, const std::string& job_hash) {
  Statement s(db,
              "SELECT name, path, size, sha256 FROM artifacts WHERE job_hash = ?1 ORDER BY name");
  s.bind(1, job_hash);
  std::vector<Artifact> out;
  while (s.step())
    out.push_back({s.column_text(0), s.column_text(1), s.column_int(2), s.column_text(3)});
  return out;
}

std::vector<CampaignResult> campaign_results(Database& db, const std::string& campaign) {
  Statement s(db, R"sql(
    SELECT j.job_hash, j.test_id, j.protocol, j.spec, r.summary, j.reference, COALESCE(j.out_dir, '')
    FROM campaign_jobs cj JOIN jobs j ON j.job_hash = cj.job_hash JOIN results r ON r.job_hash = j.job_hash
    WHERE cj.campaign = ?1 AND j.state = 'done'
    ORDER BY cj.position)sql");
  s.bind(1, campaign);
  std::vector<CampaignResult> out;
  while (s.step()) {
    CampaignResult r;
    r.job_hash = s.column_text(0);
    r.test_id = s.column_text(1);
    r.protocol = s.column_text(2);
    r.spec_json = s.column_text(3);
    r.summary_json = s.column_text(4);
    r.reference_json = s.column_optional_text(5);
    r.out_dir = s.column_text(6);
    out.push_back(std::move(r));
  }
  for (auto& r : out) r.artifacts = job_artifacts(db, r.job_hash);
  return out;
}

std::int64_t record_fit(Database& db, const std::string& campaign, const std::string& kind,
                        const std::string& parameters_json, double now) {
  Statement s(db,
              "INSERT INTO fits (campaign, kind, parameters, created) VALUES (?1, ?2, ?3, ?4) "
              "RETURNING id");
  s.bind(1, campaign).bind(2, kind).bind(3, parameters_json).bind(4, now);
  if (!s.step()) throw RuntimeError("database: fit not recorded");
  const auto id = s.column_int(0);
  while (s.step()) {
  }
  return id;
}

std::vector<FitRow> campaign_fits(Database& db, const std::string& campaign,
                                  const std::optional<std::string>& kind) {
  Statement s(db, R"sql(
    SELECT id, campaign, kind, parameters, created FROM fits
    WHERE campaign = ?1 AND (?2 IS NULL OR kind = ?2) ORDER BY created DESC, id DESC)sql");
  s.bind(1, campaign).bind(2, kind);
  std::vector<FitRow> out;
  while (s.step()) {
    out.push_back({s.column_int(0), s.column_text(1), s.column_text(2), s.column_text(3),
                   s.column_double(4)});
  }
  return out;
}

}  // namespace shearlab::db
