#include "db/schema.h"

#include <array>
#include <string>

#include "core/errors.h"
#include "db/database.h"

namespace shearlab::db {
namespace {

// Migration i takes the schema from version i to i+1. Never edit a released migration:
// append a new one.
constexpr std::array<const char*, 2> kMigrations = {
    // 0 -> 1: campaigns, jobs, results, artifacts, events, fits
    R"sql(
CREATE TABLE campaigns (
  name           TEXT PRIMARY KEY,
  description    TEXT NOT NULL DEFAULT '',
  source_path    TEXT NOT NULL,
  campaign_json  TEXT NOT NULL,
  campaign_hash  TEXT NOT NULL,
  submitted_unix REAL NOT NULL,
  updated_unix   REAL NOT NULL
);
CREATE TABLE jobs (
  job_hash       TEXT PRIMARY KEY,
  test_id        TEXT NOT NULL,
  protocol       TEXT NOT NULL,
  spec           TEXT NOT NULL,
  reference      TEXT,
  engine_version TEXT NOT NULL,
  state          TEXT NOT NULL DEFAULT 'pending'
                 CHECK (state IN ('pending', 'running', 'done', 'failed', 'superseded')),
  attempts       INTEGER NOT NULL DEFAULT 0,
  max_attempts   INTEGER NOT NULL DEFAULT 3 CHECK (max_attempts >= 1),
  owner          TEXT,
  lease_expires  REAL,
  heartbeat      REAL,
  error          TEXT,
  out_dir        TEXT,
  created        REAL NOT NULL,
  started        REAL,
  finished       REAL
);
CREATE INDEX jobs_by_state ON jobs (state);
CREATE TABLE campaign_jobs (
  campaign TEXT NOT NULL REFERENCES campaigns (name) ON DELETE CASCADE,
  job_hash TEXT NOT NULL REFERENCES jobs (job_hash),
  position INTEGER NOT NULL,
  PRIMARY KEY (campaign, job_hash)
);
CREATE INDEX campaign_jobs_by_job ON campaign_jobs (job_hash);
CREATE TABLE results (
  job_hash TEXT PRIMARY KEY REFERENCES jobs (job_hash),
  test_id  TEXT NOT NULL,
  protocol TEXT NOT NULL,
  spec     TEXT NOT NULL,
  summary  TEXT NOT NULL,
  recorded REAL NOT NULL
);
CREATE TABLE artifacts (
  job_hash TEXT NOT NULL REFERENCES jobs (job_hash),
  name     TEXT NOT NULL,
  path     TEXT NOT NULL,
  size     INTEGER NOT NULL,
  sha256   TEXT NOT NULL,
  PRIMARY KEY (job_hash, name)
);
CREATE TABLE events (
  id       INTEGER PRIMARY KEY,
  time     REAL NOT NULL,
  kind     TEXT NOT NULL,
  job_hash TEXT,
  campaign TEXT,
  owner    TEXT,
  detail   TEXT
);
CREATE INDEX events_by_job ON events (job_hash);
CREATE TABLE fits (
  id         INTEGER PRIMARY KEY,
  campaign   TEXT NOT NULL,
  kind       TEXT NOT NULL,
  parameters TEXT NOT NULL CHECK (json_valid(parameters)),
  created    REAL NOT NULL
);
)sql",
    // 1 -> 2: Slurm job arrays submitted for the queue, so `status` can ask Slurm about them
    R"sql(
CREATE TABLE slurm_arrays (
  array_job_id TEXT PRIMARY KEY,
  campaign     TEXT,
  tasks        INTEGER NOT NULL,
  script       TEXT NOT NULL,
  submitted    REAL NOT NULL
);
)sql",
};

}  // namespace

int schema_version() { return static_cast<int>(kMigrations.size()); }

void migrate(Database& db) {
  for (;;) {
    Transaction tx(db);  // BEGIN IMMEDIATE: two processes opening a new file migrate once
    const int v = db.user_version();
    if (v > schema_version()) {
      throw RuntimeError("database: " + db.file().string() + " has schema version " +
                         std::to_string(v) + ", newer than this build knows (" +
                         std::to_string(schema_version()) + ")");
    }
    if (v == schema_version()) {
      tx.commit();
      return;
    }
    db.exec(kMigrations[static_cast<std::size_t>(v)]);
    db.exec("PRAGMA user_version = " + std::to_string(v + 1));
    tx.commit();
  }
}

}  // namespace shearlab::db
