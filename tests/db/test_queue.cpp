// The SQLite queue with real database files: schema, guarded transitions, leases.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>

#include "core/errors.h"
#include "db/database.h"
#include "db/queue.h"
#include "db/results.h"
#include "db/schema.h"
#include "tests/support/temp_dir.h"

using namespace shearlab::db;

namespace {

std::vector<NewJob> jobs_named(std::initializer_list<const char*> ids) {
  std::vector<NewJob> out;
  for (const char* id : ids) {
    NewJob j;
    j.job_hash = std::string("hash-") + id;
    j.test_id = id;
    j.protocol = "drained_monotonic";
    j.spec_json = std::string(R"({"test_id":")") + id + R"(","shear":{"csr":0.1}})";
    j.engine_version = "0.1.0";
    j.max_attempts = 2;
    out.push_back(j);
  }
  return out;
}

CampaignRecord campaign(const std::string& name) { return {name, "d", "c.json", "{}", "h"}; }

ClaimOptions worker(const std::string& owner, double lease = 10) {
  return {owner, lease, "/jobs", std::nullopt, {}};
}

}  // namespace

TEST(Database, new_file_is_wal_and_at_the_current_schema_version) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  EXPECT_EQ(db.user_version(), schema_version());
  Statement s(db, "PRAGMA journal_mode");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_text(0), "wal");
}

TEST(Database, old_schema_is_migrated_forward_keeping_its_rows) {
  shearlab::test::TempDir dir;
  {
    Database db(dir / "q.db");
    submit_campaign(db, campaign("c"), jobs_named({"a"}), 1.0);
    // pretend the file was written by a build that only knew version 1
    db.exec("DROP TABLE slurm_arrays; PRAGMA user_version = 1");
  }
  Database db(dir / "q.db");
  EXPECT_EQ(db.user_version(), 2);
  Statement s(db, "SELECT COUNT(*) FROM slurm_arrays");
  EXPECT_TRUE(s.step());
  EXPECT_EQ(list_jobs(db, {}).size(), 1u);
}

TEST(Database, newer_schema_than_the_build_is_refused) {
  shearlab::test::TempDir dir;
  { Database(dir / "q.db").exec("PRAGMA user_version = 99"); }
  EXPECT_THROW(Database(dir / "q.db"), shearlab::RuntimeError);
}

TEST(Database, read_only_connection_cannot_write) {
  shearlab::test::TempDir dir;
  { Database db(dir / "q.db"); }
  Database ro(dir / "q.db", Database::Mode::read_only);
  EXPECT_THROW(ro.exec("DELETE FROM jobs"), shearlab::RuntimeError);
}

TEST(Database, transaction_rolls_back_unless_committed) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  {
    Transaction tx(db);
    db.exec("INSERT INTO fits (campaign, kind, parameters, created) VALUES ('c', 'csl', '{}', 0)");
  }
  Statement s(db, "SELECT COUNT(*) FROM fits");
  s.step();
  EXPECT_EQ(s.column_int(0), 0);
}

TEST(Queue, resubmission_adds_nothing_and_a_changed_job_adds_only_itself) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  auto r = submit_campaign(db, campaign("c"), jobs_named({"a", "b", "c"}), 1.0);
  EXPECT_EQ(r.added, 3);
  r = submit_campaign(db, campaign("c"), jobs_named({"a", "b", "c"}), 2.0);
  EXPECT_EQ(r.added, 0);
  EXPECT_EQ(r.existing, 3);
  auto changed = jobs_named({"a", "b", "c"});
  changed[1].job_hash = "hash-b2";
  r = submit_campaign(db, campaign("c"), changed, 3.0);
  EXPECT_EQ(r.added, 1);
  EXPECT_EQ(r.existing, 2);
  EXPECT_EQ(r.superseded, 1);  // the old b is no longer wanted
  JobFilter f;
  f.campaign = "c";
  EXPECT_EQ(list_jobs(db, f).size(), 3u);
}

TEST(Queue, claim_takes_each_job_once_in_order) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a", "b"}), 1.0);
  auto j1 = claim_job(db, worker("w1"), 2.0);
  auto j2 = claim_job(db, worker("w2"), 2.0);
  ASSERT_TRUE(j1 && j2);
  EXPECT_EQ(j1->test_id, "a");
  EXPECT_EQ(j2->test_id, "b");
  EXPECT_EQ(j1->attempt, 1);
  EXPECT_EQ(j1->out_dir, "/jobs/hash-a");
  EXPECT_FALSE(claim_job(db, worker("w3"), 2.0));
}

TEST(Queue, transitions_are_guarded_by_owner_and_state) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a"}), 1.0);
  auto j = claim_job(db, worker("w1"), 2.0);
  ASSERT_TRUE(j);
  EXPECT_FALSE(heartbeat_job(db, j->job_hash, "intruder", 10, 3.0));
  EXPECT_FALSE(complete_job(db, j->job_hash, "intruder", "{}", {}, 3.0));
  EXPECT_TRUE(heartbeat_job(db, j->job_hash, "w1", 10, 3.0));
  EXPECT_TRUE(complete_job(db, j->job_hash, "w1", R"({"e0":0.7})",
                           {{"test.h5", "/x/test.h5", 3, "abc"}}, 4.0));
  EXPECT_FALSE(complete_job(db, j->job_hash, "w1", "{}", {}, 5.0));  // already done
  EXPECT_FALSE(fail_job(db, j->job_hash, "w1", "late", false, 5.0));
  auto results = campaign_results(db, "c");
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].summary_json, R"({"e0":0.7})");
  EXPECT_EQ(results[0].artifact_path("test.h5"), "/x/test.h5");
}

TEST(Queue, expired_lease_is_reclaimed_and_the_old_owner_locked_out) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a"}), 1.0);
  auto first = claim_job(db, worker("dead", 5), 2.0);
  ASSERT_TRUE(first);
  EXPECT_FALSE(claim_job(db, worker("w2", 5), 6.0));  // lease runs to 7
  auto second = claim_job(db, worker("w2", 5), 7.5);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->attempt, 2);
  EXPECT_FALSE(heartbeat_job(db, "hash-a", "dead", 5, 8.0));
  // the second (last) attempt also dies: the job ends failed with the reason
  EXPECT_FALSE(claim_job(db, worker("w3", 5), 20.0));
  auto rows = list_jobs(db, {});
  EXPECT_EQ(rows[0].state, "failed");
  EXPECT_NE(rows[0].error->find("lease expired"), std::string::npos);
  // the transition to failed leaves its event like every other
  Statement s(db, "SELECT COUNT(*), MAX(detail) FROM events WHERE kind = 'failed'");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_int(0), 1);
  EXPECT_NE(s.column_text(1).find("lease expired"), std::string::npos);
}

TEST(Queue, failure_retries_until_max_attempts_then_fails_without_blocking_others) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a", "b"}), 1.0);
  std::string state;
  auto j = claim_job(db, worker("w"), 2.0);
  ASSERT_TRUE(fail_job(db, j->job_hash, "w", "crash", false, 3.0, &state));
  EXPECT_EQ(state, "pending");
  j = claim_job(db, worker("w"), 4.0);  // claims go by submission order: a again
  EXPECT_EQ(j->test_id, "a");
  ASSERT_TRUE(fail_job(db, j->job_hash, "w", "crash again", false, 5.0, &state));
  EXPECT_EQ(state, "failed");
  j = claim_job(db, worker("w"), 6.0);
  EXPECT_EQ(j->test_id, "b");
  ASSERT_TRUE(fail_job(db, j->job_hash, "w", "bad spec", true, 7.0, &state));
  EXPECT_EQ(state, "failed");  // permanent: no retry
  EXPECT_EQ(retry_failed(db, std::string("c"), 8.0), 2);
}

TEST(Queue, a_retry_keeps_the_folder_of_its_first_attempt) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a"}), 1.0);
  auto j = claim_job(db, worker("w1"), 2.0);
  ASSERT_TRUE(fail_job(db, j->job_hash, "w1", "crash", false, 3.0));
  ClaimOptions other = worker("w2");
  other.jobs_dir = "/elsewhere";
  j = claim_job(db, other, 4.0);
  EXPECT_EQ(j->out_dir, "/jobs/hash-a");
}

TEST(Queue, release_keeps_the_attempt_for_a_clean_restart) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a"}), 1.0);
  auto j = claim_job(db, worker("w"), 2.0);
  ASSERT_TRUE(release_job(db, j->job_hash, "w", 3.0));
  j = claim_job(db, worker("w"), 4.0);
  EXPECT_EQ(j->attempt, 1);
}

TEST(Results, generated_columns_expose_summary_scalars_to_sql) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  ensure_result_columns(db, {{"final_e", "summary", "$.final.e", "REAL"},
                             {"n_liq_gamma_da_7_5", "summary", "$.n_liq.\"gamma_da_7.5\"", "REAL"},
                             {"spec_csr", "spec", "$.shear.csr", "REAL"}});
  ensure_result_columns(db, {{"final_e", "summary", "$.final.e", "REAL"}});  // idempotent
  submit_campaign(db, campaign("c"), jobs_named({"a"}), 1.0);
  auto j = claim_job(db, worker("w"), 2.0);
  ASSERT_TRUE(complete_job(db, j->job_hash, "w",
                           R"({"final":{"e":0.71},"n_liq":{"gamma_da_7.5":12}})", {}, 3.0));
  Statement s(db, "SELECT final_e, n_liq_gamma_da_7_5, spec_csr FROM results WHERE final_e > 0.7");
  ASSERT_TRUE(s.step());
  EXPECT_DOUBLE_EQ(s.column_double(0), 0.71);
  EXPECT_DOUBLE_EQ(s.column_double(1), 12);
  EXPECT_DOUBLE_EQ(s.column_double(2), 0.1);
}

TEST(Results, fits_are_recorded_and_listed_newest_first) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  record_fit(db, "c", "csl", R"({"Gamma":0.805})", 1.0);
  const auto id = record_fit(db, "c", "csl", R"({"Gamma":0.8})", 2.0);
  record_fit(db, "c", "failure_line", R"({"phi_deg":30})", 3.0);
  const auto fits = campaign_fits(db, "c", std::string("csl"));
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].id, id);
  EXPECT_THROW(record_fit(db, "c", "csl", "not json", 4.0), shearlab::RuntimeError);
}

TEST(Queue, list_filters_by_spec_parameter) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  auto jobs = jobs_named({"a", "b"});
  jobs[1].spec_json = R"({"test_id":"b","shear":{"csr":0.14}})";
  submit_campaign(db, campaign("c"), jobs, 1.0);
  JobFilter f;
  f.params.push_back({"shear.csr", ">", "0.12"});
  const auto rows = list_jobs(db, f);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].test_id, "b");
  f.params = {};
  f.test_id = "a*";
  EXPECT_EQ(list_jobs(db, f).size(), 1u);
}

TEST(Queue, claimable_count_includes_jobs_whose_worker_died) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a", "b", "c"}), 1.0);
  ASSERT_TRUE(claim_job(db, worker("dead", 5), 2.0));    // a: lease to 7, attempt 1 of 2
  ASSERT_TRUE(claim_job(db, worker("alive", 50), 2.0));  // b: lease to 52
  EXPECT_EQ(count_claimable(db, std::nullopt, 3.0), 1);  // c
  EXPECT_EQ(count_claimable(db, std::nullopt, 8.0), 2);  // c, and a reclaimable
  EXPECT_EQ(count_claimable(db, std::string("other"), 8.0), 0);
  // a claim at that moment takes exactly what was counted
  EXPECT_TRUE(claim_job(db, worker("w", 5), 8.0));
  EXPECT_TRUE(claim_job(db, worker("w", 5), 8.0));
  EXPECT_FALSE(claim_job(db, worker("w", 5), 8.0));
}

TEST(Queue, failed_jobs_no_campaign_wants_are_superseded_and_not_retried) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a", "b"}), 1.0);
  auto j = claim_job(db, worker("w"), 2.0);
  ASSERT_TRUE(fail_job(db, j->job_hash, "w", "bad spec", true, 3.0));  // a: failed
  auto changed = jobs_named({"a", "b"});
  changed[0].job_hash = "hash-a2";  // the campaign now wants another a
  const auto r = submit_campaign(db, campaign("c"), changed, 4.0);
  EXPECT_EQ(r.superseded, 1);
  for (const auto& c : state_counts(db)) EXPECT_EQ(c.failed, 0) << c.campaign;
  EXPECT_EQ(retry_failed(db, std::nullopt, 5.0), 0);
  // wanted again, it comes back as it left: failed, until --retry-failed
  submit_campaign(db, campaign("c"), jobs_named({"a", "b"}), 6.0);
  JobFilter f;
  f.test_id = "a";
  f.state = "failed";
  ASSERT_EQ(list_jobs(db, f).size(), 1u);
  EXPECT_EQ(list_jobs(db, f)[0].job_hash, "hash-a");
}

TEST(Queue, resubmission_applies_a_changed_max_attempts_to_unfinished_jobs) {
  shearlab::test::TempDir dir;
  Database db(dir / "q.db");
  submit_campaign(db, campaign("c"), jobs_named({"a", "b"}), 1.0);  // max_attempts 2
  auto j = claim_job(db, worker("w"), 2.0);
  ASSERT_TRUE(fail_job(db, j->job_hash, "w", "crash", false, 3.0));  // a: pending, 1 used
  j = claim_job(db, worker("w"), 4.0);
  ASSERT_TRUE(complete_job(db, j->job_hash, "w", "{}", {}, 5.0));  // a done on attempt 2
  auto more = jobs_named({"a", "b"});
  for (auto& n : more) n.max_attempts = 5;
  submit_campaign(db, campaign("c"), more, 6.0);
  std::map<std::string, JobRow> by_id;
  for (auto& r : list_jobs(db, {})) by_id[r.test_id] = r;
  EXPECT_EQ(by_id["a"].max_attempts, 2);  // done: its record stays as it ran
  EXPECT_EQ(by_id["b"].max_attempts, 5);
  // lowered below what a pending job has used: it ends failed instead of waiting forever
  j = claim_job(db, worker("w"), 7.0);
  ASSERT_TRUE(fail_job(db, j->job_hash, "w", "crash", false, 8.0));  // b: pending, 1 used
  auto fewer = jobs_named({"a", "b"});
  for (auto& n : fewer) n.max_attempts = 1;
  submit_campaign(db, campaign("c"), fewer, 9.0);
  JobFilter f;
  f.test_id = "b";
  const auto b = list_jobs(db, f);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].state, "failed");
  EXPECT_NE(b[0].error->find("max_attempts lowered to 1"), std::string::npos) << *b[0].error;
}

TEST(Database, sqlite_file_of_another_program_is_refused_and_left_unchanged) {
  shearlab::test::TempDir dir;
  const auto file = dir / "other.db";
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE notes (x); INSERT INTO notes VALUES (1)", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  try {
    Database db(file);
    FAIL() << "opened a foreign file";
  } catch (const shearlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("notes"), std::string::npos) << e.what();
  }
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(raw,
                     "SELECT (SELECT COUNT(*) FROM sqlite_master), journal_mode FROM "
                     "pragma_journal_mode",
                     -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 1);  // only its own table
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 1)), "delete");
  sqlite3_finalize(s);
  sqlite3_close(raw);
}

TEST(Database, a_file_that_is_not_sqlite_is_bad_input_naming_the_file) {
  shearlab::test::TempDir dir;
  const auto file = dir / "notes.txt";
  {
    std::ofstream out(file);
    for (int i = 0; i < 100; ++i) out << "these are notes, not a database\n";
  }
  for (auto mode : {Database::Mode::read_write, Database::Mode::read_only}) {
    try {
      Database db(file, mode);
      FAIL() << "opened a text file";
    } catch (const shearlab::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not an SQLite database"), std::string::npos)
          << e.what();
    }
  }
}

namespace {

// Makes a folder unwritable even for root (chattr +i), or by its mode for anyone else;
// undone on destruction so that the temporary folder can be removed.
struct ReadOnlyFolder {
  std::filesystem::path dir;
  bool done = false;
  explicit ReadOnlyFolder(const std::filesystem::path& d) : dir(d) {
    if (::geteuid() == 0) {
      done = std::system(("chattr +i '" + dir.string() + "' 2>/dev/null").c_str()) == 0;
    } else {
      std::filesystem::permissions(
          dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
      done = true;
    }
  }
  ~ReadOnlyFolder() {
    if (::geteuid() == 0) {
      [[maybe_unused]] int rc =
          std::system(("chattr -i '" + dir.string() + "' 2>/dev/null").c_str());
    } else {
      std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
    }
  }
};

}  // namespace

TEST(Database, a_database_in_a_read_only_folder_can_be_read) {
  shearlab::test::TempDir dir;
  const auto folder = dir / "ro";
  std::filesystem::create_directories(folder);
  {
    Database db(folder / "q.db");
    submit_campaign(db, campaign("c"), jobs_named({"a", "b"}), 1.0);
  }  // the last connection merges the WAL into the file and removes it
  ASSERT_FALSE(std::filesystem::exists(folder / "q.db-wal"));
  ReadOnlyFolder ro(folder);
  if (!ro.done) GTEST_SKIP() << "cannot make a folder read-only here";
  Database db(folder / "q.db", Database::Mode::read_only);
  EXPECT_EQ(list_jobs(db, {}).size(), 2u);
  EXPECT_EQ(state_counts(db).at(0).pending, 2);
  // a writer is told which file it cannot write
  try {
    Database rw(folder / "q.db");
    submit_campaign(rw, campaign("c"), jobs_named({"a"}), 2.0);
    FAIL() << "wrote into a read-only folder";
  } catch (const shearlab::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find((folder / "q.db").string()), std::string::npos)
        << e.what();
  }
}
