#pragma once
// The job queue in SQLite. A claim is one UPDATE ... RETURNING inside BEGIN IMMEDIATE;
// every transition is guarded by the state (and owner) it leaves, and its row count is
// checked: a worker that lost its lease cannot overwrite another's work.
#include <optional>
#include <string>
#include <vector>

#include "db/database.h"

namespace shearlab::db {

struct Artifact {
  std::string name;  // "test.h5", "summary.json"
  std::string path;  // absolute
  std::int64_t size = 0;
  std::string sha256;
};

// A job as submitted: identity (the spec hash) and the resolved spec.
struct NewJob {
  std::string job_hash;
  std::string test_id;
  std::string protocol;
  std::string spec_json;
  std::optional<std::string> reference_json;  // the paper's values for this test, if any
  std::string engine_version;
  int max_attempts = 3;
};

struct CampaignRecord {
  std::string name;
  std::string description;
  std::string source_path;
  std::string campaign_json;
  std::string campaign_hash;
};

struct SubmitReport {
  int added = 0;       // new jobs
  int existing = 0;    // already in the database (same hash): left as they are
  int superseded = 0;  // pending or failed jobs no campaign wants any more
};

// Records the campaign and links it to exactly `jobs` (in order); inserts the jobs that
// are new. One transaction: on any error nothing changes.
SubmitReport submit_campaign(Database& db, const CampaignRecord& campaign,
                             const std::vector<NewJob>& jobs, double now);

struct ClaimedJob {
  std::string job_hash;
  std::string test_id;
  std::string protocol;
  std::string spec_json;
  std::string out_dir;
  int attempt = 0;  // 1 for the first try
  int max_attempts = 0;
};

struct ClaimOptions {
  std::string owner;                    // unique per worker
  double lease_s = 60;                  // the lease the worker must renew by heartbeat
  std::string jobs_dir;                 // out_dir = jobs_dir/job_hash on the first attempt
  std::optional<std::string> campaign;  // only jobs of this campaign
  std::vector<std::string> skip;        // job hashes this worker will not take again
};

// Claims the oldest pending job, or one whose lease expired (its worker died), in one
// statement. Running jobs whose lease expired on their last attempt end `failed` first.
std::optional<ClaimedJob> claim_job(Database& db, const ClaimOptions& options, double now);

// Ends `failed` the running jobs whose lease expired on their last attempt (what every
// claim does first), for a caller that waits on the queue without claiming.
int expire_last_attempts(Database& db, double now, const std::string& noticed_by);

// Jobs a claim at `now` could take: pending ones, and running ones whose lease expired
// with attempts left (their worker died). What a Slurm array must have a task for.
int count_claimable(Database& db, const std::optional<std::string>& campaign, double now);

// Renews the lease; false if this owner no longer holds the job (it was reclaimed).
bool heartbeat_job(Database& db, const std::string& job_hash, const std::string& owner,
                   double lease_s, double now);

// running -> done with its result and artifacts, atomically; false if the lease was lost
// (then nothing is written).
bool complete_job(Database& db, const std::string& job_hash, const std::string& owner,
                  const std::string& summary_json, const std::vector<Artifact>& artifacts,
                  double now);

// running -> pending (retry) or failed (permanent, or out of attempts); false if the
// lease was lost. Returns the new state in `new_state`.
bool fail_job(Database& db, const std::string& job_hash, const std::string& owner,
              const std::string& error, bool permanent, double now,
              std::string* new_state = nullptr);

// running -> pending without using up the attempt (a clean stop: SIGINT/SIGTERM, or a job
// folder still in use by an earlier attempt); `reason` goes into the event.
bool release_job(Database& db, const std::string& job_hash, const std::string& owner, double now,
                 const std::string& reason = "stopped by signal; resumes from its checkpoint");

// failed -> pending with attempts reset, for the given campaign (or every campaign when
// empty; a job no campaign lists is left alone).
int retry_failed(Database& db, const std::optional<std::string>& campaign, double now);

void log_event(Database& db, const std::string& kind, const std::optional<std::string>& job_hash,
               const std::optional<std::string>& campaign, const std::optional<std::string>& owner,
               const std::string& detail, double now);

struct StateCounts {
  std::string campaign;
  int pending = 0, running = 0, done = 0, failed = 0, superseded = 0;
  int total() const { return pending + running + done + failed + superseded; }
};

// Per campaign, in name order.
std::vector<StateCounts> state_counts(Database& db);

struct JobRow {
  std::string job_hash, test_id, protocol, state, spec_json;
  std::optional<std::string> owner, error, out_dir;
  int attempts = 0, max_attempts = 0;
  std::optional<double> lease_expires, heartbeat, started, finished;
  std::string campaigns;  // comma-separated
};

struct JobFilter {
  std::optional<std::string> campaign;
  std::optional<std::string> test_id;  // GLOB pattern
  std::optional<std::string> state;
  // Spec conditions: {"shear.csr", ">=", "0.12"} (ops = != < <= > >=).
  struct Param {
    std::string path, op, value;
  };
  std::vector<Param> params;
};

std::vector<JobRow> list_jobs(Database& db, const JobFilter& filter);

}  // namespace shearlab::db
