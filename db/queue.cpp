#include "db/queue.h"

#include <cstdlib>
#include <set>

#include "core/errors.h"

namespace shearlab::db {

void log_event(Database& db, const std::string& kind, const std::optional<std::string>& job_hash,
               const std::optional<std::string>& campaign, const std::optional<std::string>& owner,
               const std::string& detail, double now) {
  Statement s(db,
              "INSERT INTO events (time, kind, job_hash, campaign, owner, detail) VALUES (?1, ?2, "
              "?3, ?4, ?5, ?6)");
  s.bind(1, now).bind(2, kind).bind(3, job_hash).bind(4, campaign).bind(5, owner).bind(6, detail);
  s.run();
}

SubmitReport submit_campaign(Database& db, const CampaignRecord& campaign,
                             const std::vector<NewJob>& jobs, double now) {
  SubmitReport report;
  Transaction tx(db);
  {
    Statement s(db, R"sql(
      INSERT INTO campaigns (name, description, source_path, campaign_json, campaign_hash, submitted_unix, updated_unix)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?6)
      ON CONFLICT (name) DO UPDATE SET description = excluded.description, source_path = excluded.source_path,
        campaign_json = excluded.campaign_json, campaign_hash = excluded.campaign_hash,
        updated_unix = excluded.updated_unix)sql");
    s.bind(1, campaign.name).bind(2, campaign.description).bind(3, campaign.source_path);
    s.bind(4, campaign.campaign_json).bind(5, campaign.campaign_hash).bind(6, now);
    s.run();
  }
  Statement(db, "DELETE FROM campaign_jobs WHERE campaign = ?1").bind(1, campaign.name).run();
  Statement insert(db, R"sql(
    INSERT OR IGNORE INTO jobs (job_hash, test_id, protocol, spec, reference, engine_version, max_attempts, created)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8))sql");
  // A superseded job comes back as it left: failed ones (finished set) stay failed until
  // `run --retry-failed`, pending ones are pending again.
  Statement revive(db, R"sql(
    UPDATE jobs SET state = CASE WHEN finished IS NOT NULL THEN 'failed' ELSE 'pending' END
    WHERE job_hash = ?1 AND state = 'superseded')sql");
  // The paper's reference values are not part of the identity: keep the latest.
  Statement refresh(db,
                    "UPDATE jobs SET reference = ?2 WHERE job_hash = ?1 AND reference IS NOT ?2");
  // Nor is max_attempts: a campaign that changes it means it for the jobs still to run.
  Statement refresh_attempts(db, R"sql(
    UPDATE jobs SET max_attempts = ?2
    WHERE job_hash = ?1 AND state != 'done' AND max_attempts != ?2)sql");
  // A pending job lowered to attempts it has already used would never be claimed again.
  Statement exhaust(db, R"sql(
    UPDATE jobs SET state = 'failed', finished = ?2,
      error = 'max_attempts lowered to ' || max_attempts || ' after ' || attempts || ' attempts'
    WHERE job_hash = ?1 AND state = 'pending' AND attempts >= max_attempts
    RETURNING error)sql");
  Statement link(
      db, "INSERT OR IGNORE INTO campaign_jobs (campaign, job_hash, position) VALUES (?1, ?2, ?3)");
  int position = 0;
  for (const auto& job : jobs) {
    insert.reset();
    insert.bind(1, job.job_hash).bind(2, job.test_id).bind(3, job.protocol).bind(4, job.spec_json);
    insert.bind(5, job.reference_json)
        .bind(6, job.engine_version)
        .bind(7, job.max_attempts)
        .bind(8, now);
    if (insert.run() == 1) {
      ++report.added;
    } else {
      ++report.existing;
      revive.reset();
      revive.bind(1, job.job_hash).run();
      refresh.reset();
      refresh.bind(1, job.job_hash).bind(2, job.reference_json).run();
      refresh_attempts.reset();
      refresh_attempts.bind(1, job.job_hash).bind(2, job.max_attempts).run();
      exhaust.reset();
      exhaust.bind(1, job.job_hash).bind(2, now);
      if (exhaust.step()) {
        const auto error = exhaust.column_text(0);
        while (exhaust.step()) {
        }
        log_event(db, "failed", job.job_hash, campaign.name, std::nullopt, error, now);
      }
    }
    link.reset();
    link.bind(1, campaign.name).bind(2, job.job_hash).bind(3, position++);
    link.run();
  }
  // Failed ones too: left failed, a job no campaign wants kept `run` exiting 1 and came
  // back with `run --retry-failed`.
  report.superseded = Statement(db, R"sql(
    UPDATE jobs SET state = 'superseded'
    WHERE state IN ('pending', 'failed') AND job_hash NOT IN (SELECT job_hash FROM campaign_jobs))sql")
                          .run();
  log_event(db, "submitted", std::nullopt, campaign.name, std::nullopt,
            std::to_string(report.added) + " added, " + std::to_string(report.existing) +
                " existing, " + std::to_string(report.superseded) + " superseded",
            now);
  tx.commit();
  return report;
}

namespace {

// A running job whose lease expired on its last attempt will not be retried: it ends
// failed. The caller holds the transaction.
int fail_expired_last_attempts(Database& db, double now, const std::string& noticed_by) {
  // The error names the worker that stopped; the event is written by whoever noticed, so
  // that every transition leaves one.
  Statement s(db, R"sql(
    UPDATE jobs SET state = 'failed', finished = ?1, lease_expires = NULL,
      error = 'lease expired on attempt ' || attempts || ' of ' || max_attempts || ' (worker ' || owner || ' stopped)',
      owner = NULL
    WHERE state = 'running' AND lease_expires < ?1 AND attempts >= max_attempts
    RETURNING job_hash, error)sql");
  s.bind(1, now);
  std::vector<std::pair<std::string, std::string>> expired;
  while (s.step()) expired.emplace_back(s.column_text(0), s.column_text(1));
  for (const auto& [hash, error] : expired)
    log_event(db, "failed", hash, std::nullopt, noticed_by, error, now);
  return static_cast<int>(expired.size());
}

}  // namespace

int expire_last_attempts(Database& db, double now, const std::string& noticed_by) {
  Transaction tx(db);
  const int n = fail_expired_last_attempts(db, now, noticed_by);
  tx.commit();
  return n;
}

std::optional<ClaimedJob> claim_job(Database& db, const ClaimOptions& options, double now) {
  Transaction tx(db);
  fail_expired_last_attempts(db, now, options.owner);
  // A retry keeps the folder of its first attempt (checkpoint.h5 is there), whichever
  // jobs dir the new worker was given.
  // First a job whose lease expired (its worker died), else the oldest pending one. Each
  // branch walks the (state, rowid) index, so a claim costs the same with 10 or 10^5 jobs.
  Statement claim(db, R"sql(
    UPDATE jobs SET state = 'running', owner = ?2, attempts = attempts + 1, lease_expires = ?1 + ?3,
      heartbeat = ?1, started = ?1, out_dir = COALESCE(out_dir, ?4 || '/' || job_hash)
    WHERE job_hash = COALESCE(
      (SELECT job_hash FROM jobs
       WHERE state = 'running' AND lease_expires < ?1 AND attempts < max_attempts
         AND (?5 IS NULL OR job_hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign = ?5))
         AND job_hash NOT IN (SELECT value FROM json_each(?6))
       ORDER BY rowid LIMIT 1),
      (SELECT job_hash FROM jobs
       WHERE state = 'pending' AND attempts < max_attempts
         AND (?5 IS NULL OR job_hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign = ?5))
         AND job_hash NOT IN (SELECT value FROM json_each(?6))
       ORDER BY rowid LIMIT 1))
    RETURNING job_hash, test_id, protocol, spec, out_dir, attempts, max_attempts)sql");
  claim.bind(1, now)
      .bind(2, options.owner)
      .bind(3, options.lease_s)
      .bind(4, options.jobs_dir)
      .bind(5, options.campaign);
  std::string skip = "[";
  for (const auto& h : options.skip) {
    if (h.find_first_of("\"\\") != std::string::npos)
      throw RuntimeError("database: bad job hash " + h);
    skip += (skip.size() > 1 ? ",\"" : "\"") + h + "\"";
  }
  claim.bind(6, skip + "]");
  if (!claim.step()) {
    tx.commit();
    return std::nullopt;
  }
  ClaimedJob job;
  job.job_hash = claim.column_text(0);
  job.test_id = claim.column_text(1);
  job.protocol = claim.column_text(2);
  job.spec_json = claim.column_text(3);
  job.out_dir = claim.column_text(4);
  job.attempt = static_cast<int>(claim.column_int(5));
  job.max_attempts = static_cast<int>(claim.column_int(6));
  while (claim.step()) {
  }
  log_event(db, "claimed", job.job_hash, std::nullopt, options.owner,
            "attempt " + std::to_string(job.attempt) + " of " + std::to_string(job.max_attempts),
            now);
  tx.commit();
  return job;
}

int count_claimable(Database& db, const std::optional<std::string>& campaign, double now) {
  // The same conditions as the two branches of claim_job.
  Statement s(db, R"sql(
    SELECT COUNT(*) FROM jobs
    WHERE attempts < max_attempts
      AND (state = 'pending' OR (state = 'running' AND lease_expires < ?1))
      AND (?2 IS NULL OR job_hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign = ?2)))sql");
  s.bind(1, now).bind(2, campaign);
  s.step();
  return static_cast<int>(s.column_int(0));
}

bool heartbeat_job(Database& db, const std::string& job_hash, const std::string& owner,
                   double lease_s, double now) {
  Statement s(db, R"sql(
    UPDATE jobs SET heartbeat = ?1, lease_expires = ?1 + ?2
    WHERE job_hash = ?3 AND state = 'running' AND owner = ?4)sql");
  s.bind(1, now).bind(2, lease_s).bind(3, job_hash).bind(4, owner);
  return s.run() == 1;
}

bool complete_job(Database& db, const std::string& job_hash, const std::string& owner,
                  const std::string& summary_json, const std::vector<Artifact>& artifacts,
                  double now) {
  Transaction tx(db);
  {
    Statement s(db, R"sql(
      UPDATE jobs SET state = 'done', owner = NULL, lease_expires = NULL, finished = ?1, error = NULL
      WHERE job_hash = ?2 AND state = 'running' AND owner = ?3)sql");
    s.bind(1, now).bind(2, job_hash).bind(3, owner);
    if (s.run() != 1) return false;  // lease lost: the destructor rolls back
  }
  {
    Statement s(db, R"sql(
      INSERT OR REPLACE INTO results (job_hash, test_id, protocol, spec, summary, recorded)
      SELECT job_hash, test_id, protocol, spec, ?1, ?2 FROM jobs WHERE job_hash = ?3)sql");
    s.bind(1, summary_json).bind(2, now).bind(3, job_hash);
    if (s.run() != 1) throw RuntimeError("database: result of job " + job_hash + " not recorded");
  }
  Statement(db, "DELETE FROM artifacts WHERE job_hash = ?1").bind(1, job_hash).run();
  Statement add(
      db, "INSERT INTO artifacts (job_hash, name, path, size, sha256) VALUES (?1, ?2, ?3, ?4, ?5)");
  for (const auto& a : artifacts) {
    add.reset();
    add.bind(1, job_hash).bind(2, a.name).bind(3, a.path).bind(4, a.size).bind(5, a.sha256);
    add.run();
  }
  log_event(db, "done", job_hash, std::nullopt, owner, "", now);
  tx.commit();
  return true;
}

bool fail_job(Database& db, const std::string& job_hash, const std::string& owner,
              const std::string& error, bool permanent, double now, std::string* new_state) {
  Transaction tx(db);
  Statement s(db, R"sql(
    UPDATE jobs SET
      state = CASE WHEN ?1 OR attempts >= max_attempts THEN 'failed' ELSE 'pending' END,
      finished = CASE WHEN ?1 OR attempts >= max_attempts THEN ?2 ELSE NULL END,
      owner = NULL, lease_expires = NULL, error = ?3
    WHERE job_hash = ?4 AND state = 'running' AND owner = ?5
    RETURNING state, attempts)sql");
  s.bind(1, permanent ? 1 : 0).bind(2, now).bind(3, error).bind(4, job_hash).bind(5, owner);
  if (!s.step()) return false;
  const std::string state = s.column_text(0);
  const auto attempts = s.column_int(1);
  while (s.step()) {
  }
  log_event(db, state == "failed" ? "failed" : "retry", job_hash, std::nullopt, owner,
            "attempt " + std::to_string(attempts) + ": " + error, now);
  tx.commit();
  if (new_state) *new_state = state;
  return true;
}

bool release_job(Database& db, const std::string& job_hash, const std::string& owner, double now,
                 const std::string& reason) {
  Transaction tx(db);
  Statement s(db, R"sql(
    UPDATE jobs SET state = 'pending', attempts = MAX(attempts - 1, 0), owner = NULL, lease_expires = NULL
    WHERE job_hash = ?1 AND state = 'running' AND owner = ?2)sql");
  s.bind(1, job_hash).bind(2, owner);
  if (s.run() != 1) return false;
  log_event(db, "released", job_hash, std::nullopt, owner, reason, now);
  tx.commit();
  return true;
}

int retry_failed(Database& db, const std::optional<std::string>& campaign, double now) {
  Transaction tx(db);
  Statement s(db, R"sql(
    UPDATE jobs SET state = 'pending', attempts = 0, error = NULL, finished = NULL
    WHERE state = 'failed'
      AND job_hash IN (SELECT job_hash FROM campaign_jobs WHERE ?1 IS NULL OR campaign = ?1))sql");
  s.bind(1, campaign);
  const int n = s.run();
  log_event(db, "retry_failed", std::nullopt, campaign, std::nullopt, std::to_string(n) + " jobs",
            now);
  tx.commit();
  return n;
}

std::vector<StateCounts> state_counts(Database& db) {
  Statement s(db, R"sql(
    SELECT COALESCE(cj.campaign, '(no campaign)'), j.state, COUNT(*)
    FROM jobs j LEFT JOIN campaign_jobs cj ON cj.job_hash = j.job_hash
    GROUP BY 1, 2 ORDER BY 1)sql");
  std::vector<StateCounts> out;
  while (s.step()) {
    const auto name = s.column_text(0);
    if (out.empty() || out.back().campaign != name) out.push_back(StateCounts{name});
    auto& c = out.back();
    const auto state = s.column_text(1);
    const int n = static_cast<int>(s.column_int(2));
    if (state == "pending") c.pending = n;
    if (state == "running") c.running = n;
    if (state == "done") c.done = n;
    if (state == "failed") c.failed = n;
    if (state == "superseded") c.superseded = n;
  }
  return out;
}

std::vector<JobRow> list_jobs(Database& db, const JobFilter& filter) {
  static const std::set<std::string> ops = {"=", "!=", "<", "<=", ">", ">="};
  std::string sql = R"sql(
    SELECT j.job_hash, j.test_id, j.protocol, j.state, j.spec, j.owner, j.error, j.out_dir, j.attempts,
      j.max_attempts, j.lease_expires, j.heartbeat, j.started, j.finished,
      (SELECT group_concat(campaign, ',') FROM campaign_jobs c WHERE c.job_hash = j.job_hash)
    FROM jobs j WHERE 1)sql";
  int n = 0;
  std::vector<std::pair<int, std::string>> text_binds;
  std::vector<std::pair<int, double>> number_binds;
  if (filter.campaign) {
    sql += " AND j.job_hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign = ?" +
           std::to_string(++n) + ")";
    text_binds.emplace_back(n, *filter.campaign);
  }
  if (filter.test_id) {
    sql += " AND j.test_id GLOB ?" + std::to_string(++n);
    text_binds.emplace_back(n, *filter.test_id);
  }
  if (filter.state) {
    sql += " AND j.state = ?" + std::to_string(++n);
    text_binds.emplace_back(n, *filter.state);
  }
  for (const auto& p : filter.params) {
    if (!ops.count(p.op))
      throw InputError("command line", "--param", "unknown operator '" + p.op + "'");
    sql += " AND json_extract(j.spec, ?" + std::to_string(++n) + ")";
    text_binds.emplace_back(n, "$." + p.path);
    sql += " " + p.op + " ?" + std::to_string(++n);
    char* end = nullptr;
    const double x = std::strtod(p.value.c_str(), &end);
    if (!p.value.empty() && end && *end == '\0') {
      number_binds.emplace_back(n, x);
    } else {
      text_binds.emplace_back(n, p.value);
    }
  }
  sql += " ORDER BY j.rowid";
  Statement s(db, sql);
  for (const auto& [i, v] : text_binds) s.bind(i, v);
  for (const auto& [i, v] : number_binds) s.bind(i, v);
  std::vector<JobRow> out;
  auto opt_double = [&](int i) {
    return s.is_null(i) ? std::nullopt : std::optional<double>(s.column_double(i));
  };
  while (s.step()) {
    JobRow r;
    r.job_hash = s.column_text(0);
    r.test_id = s.column_text(1);
    r.protocol = s.column_text(2);
    r.state = s.column_text(3);
    r.spec_json = s.column_text(4);
    r.owner = s.column_optional_text(5);
    r.error = s.column_optional_text(6);
    r.out_dir = s.column_optional_text(7);
    r.attempts = static_cast<int>(s.column_int(8));
    r.max_attempts = static_cast<int>(s.column_int(9));
    r.lease_expires = opt_double(10);
    r.heartbeat = opt_double(11);
    r.started = opt_double(12);
    r.finished = opt_double(13);
    r.campaigns = s.column_text(14);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace shearlab::db
