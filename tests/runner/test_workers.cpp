// Queue workers with real SQLite files and real processes (the fixture job program
// stands in for `shearlab sim`; it is a test fixture, not a simulation).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>

#include <map>
#include <random>
#include <set>
#include <sstream>

#include "db/database.h"
#include "db/queue.h"
#include "db/results.h"
#include "runner/verify.h"
#include "runner/worker.h"
#include "tests/runner/process_helpers.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
namespace fs = std::filesystem;

namespace {

const std::string kShearlab = SHEARLAB_BIN;
const std::string kFixture = FIXTURE_JOB;

std::vector<std::string> run_args(const fs::path& db, const std::vector<std::string>& extra) {
  std::vector<std::string> a = {kShearlab,       "--db",   db.string(),  "run",
                                "--job-command", kFixture, "--progress", "plain"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::map<std::string, int> events_per_job(db::Database& d, const std::string& kind) {
  db::Statement s(d, "SELECT job_hash, COUNT(*) FROM events WHERE kind = ?1 GROUP BY job_hash");
  s.bind(1, kind);
  std::map<std::string, int> out;
  while (s.step()) out[s.column_text(0)] = static_cast<int>(s.column_int(1));
  return out;
}

std::string integrity(db::Database& d) {
  db::Statement s(d, "PRAGMA integrity_check");
  s.step();
  return s.column_text(0);
}

void submit(const fs::path& db, const fs::path& campaign) {
  const auto r =
      test::run_shearlab("--db '" + db.string() + "' campaign submit '" + campaign.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace

TEST(Workers, eight_workers_on_500_jobs_never_run_a_job_twice_and_finish_all) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "many", 500);
  submit(db, dir / "c.json");
  const std::string run_log = (dir / "runs.log").string();
  std::vector<pid_t> pids;
  for (int i = 0; i < 8; ++i) {
    pids.push_back(test::spawn(run_args(db, {"--workers", "1", "--lease-s", "30"}),
                               {"FIXTURE_RUN_LOG=" + run_log},
                               (dir / ("worker" + std::to_string(i) + ".log")).string()));
  }
  for (auto pid : pids) EXPECT_EQ(test::wait_exit(pid), 0);
  // Every start of the job program is logged: 500 lines, 500 distinct tests.
  std::ifstream in(run_log);
  std::set<std::string> ids;
  std::set<std::string> pids_seen;
  std::string id, pid;
  int lines = 0;
  while (in >> id >> pid) {
    ++lines;
    ids.insert(id);
  }
  EXPECT_EQ(lines, 500);
  EXPECT_EQ(ids.size(), 500u);
  db::Database d(db);
  const auto counts = db::state_counts(d);
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0].done, 500);
  for (const auto& [job, n] : events_per_job(d, "claimed")) EXPECT_EQ(n, 1) << job;
  // the work was shared: more than one worker process ran jobs
  db::Statement s(d, "SELECT COUNT(DISTINCT owner) FROM events WHERE kind = 'done'");
  s.step();
  EXPECT_GT(s.column_int(0), 1);
}

TEST(Workers, sigkill_of_workers_at_random_moments_loses_nothing) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "kills", 20, 50);
  submit(db, dir / "c.json");
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_ms(30, 400);
  const std::vector<std::string> env = {"FIXTURE_SLEEP_MS=150"};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int kills = 0;
  auto done = [&] {
    db::Database d(db, db::Database::Mode::read_only);
    return db::state_counts(d)[0].done;
  };
  // Six rounds in which both worker processes die by SIGKILL at random moments (one of
  // them with its job mid-way, the fixture sleeping 150 ms per job), then one clean run.
  const auto log = (dir / "workers.log").string();
  auto attempts = [&] {  // jobs started so far, over all attempts
    db::Database d(db, db::Database::Mode::read_only);
    db::Statement s(d, "SELECT COALESCE(SUM(attempts), 0) FROM jobs");
    s.step();
    return s.column_int(0);
  };
  for (int round = 0; round < 6 && done() < 20; ++round) {
    const int started = attempts();
    const pid_t a = test::spawn(run_args(db, {"--workers", "2", "--lease-s", "1"}), env, log);
    const pid_t b = test::spawn(run_args(db, {"--workers", "1", "--lease-s", "1"}), env, log);
    // The random moments count from the first job this round starts: on a loaded machine
    // the workers' start-up alone can outlast the longest delay, and the kills then hit
    // no job at all.
    const auto wait_until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (attempts() == started && done() < 20 && std::chrono::steady_clock::now() < wait_until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const bool a_first = rng() % 2;
    for (const pid_t victim : {a_first ? a : b, a_first ? b : a}) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
      if (kill(victim, SIGKILL) == 0) ++kills;
      test::wait_exit(victim);
    }
  }
  while (done() < 20 && std::chrono::steady_clock::now() < deadline) {
    test::wait_exit(test::spawn(run_args(db, {"--workers", "2", "--lease-s", "1"}), env, log));
  }
  ASSERT_EQ(done(), 20) << "after " << kills << " kills";
  EXPECT_GE(kills, 6);
  {
    // the kills did hit running jobs: some needed more than one attempt
    db::Database d(db, db::Database::Mode::read_only);
    db::Statement s(d, "SELECT MAX(attempts) FROM jobs");
    s.step();
    EXPECT_GT(s.column_int(0), 1);
  }
  db::Database d(db);
  EXPECT_EQ(integrity(d), "ok");
  for (const auto& [job, n] : events_per_job(d, "done")) EXPECT_EQ(n, 1) << job;
  db::Statement s(d, "SELECT COUNT(*), COUNT(DISTINCT job_hash) FROM results");
  s.step();
  EXPECT_EQ(s.column_int(0), 20);
  EXPECT_EQ(s.column_int(1), 20);
  EXPECT_TRUE(runner::verify_artifacts(d, std::nullopt).empty());
  const auto results = db::campaign_results(d, "kills");
  ASSERT_EQ(results.size(), 20u);
  for (const auto& r : results) EXPECT_FALSE(r.artifact_path("test.h5").empty());
}

TEST(Workers, crashes_are_retried_in_the_same_folder_and_bad_specs_fail_at_once) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  nlohmann::json c = {{"name", "faults"},
                      {"max_attempts", 3},
                      {"defaults",
                       {{"specimen", {{"e0", 0.7}}},
                        {"consolidation", {{"sigma_z0_kPa", 100}}},
                        {"protocol", "drained_monotonic"}}},
                      {"tests",
                       {{{"test_id", "t-crash-once"}},
                        {{"test_id", "t-bad-spec"}},
                        {{"test_id", "t-always-crash"}},
                        {{"test_id", "t-ok"}}}}};
  std::ofstream(dir / "c.json") << c.dump();
  submit(db, dir / "c.json");
  const int rc = test::wait_exit(
      test::spawn(run_args(db, {"--workers", "2"}), {}, (dir / "run.log").string()));
  EXPECT_EQ(rc, 1);  // some jobs failed
  db::Database d(db, db::Database::Mode::read_only);
  std::map<std::string, db::JobRow> by_id;
  for (auto& r : db::list_jobs(d, {})) by_id[r.test_id] = r;
  EXPECT_EQ(by_id["t-ok"].state, "done");
  EXPECT_EQ(by_id["t-crash-once"].state, "done");
  EXPECT_EQ(by_id["t-crash-once"].attempts, 2);
  EXPECT_EQ(test::count_lines(fs::path(*by_id["t-crash-once"].out_dir) / "runs.log"),
            2);  // same folder
  EXPECT_EQ(by_id["t-bad-spec"].state, "failed");
  EXPECT_EQ(by_id["t-bad-spec"].attempts, 1);
  EXPECT_NE(by_id["t-bad-spec"].error->find("bad test spec"), std::string::npos)
      << *by_id["t-bad-spec"].error;
  EXPECT_EQ(by_id["t-always-crash"].state, "failed");
  EXPECT_EQ(by_id["t-always-crash"].attempts, 3);
  EXPECT_NE(by_id["t-always-crash"].error->find("signal"), std::string::npos)
      << *by_id["t-always-crash"].error;
  const auto status = test::run_shearlab("--db '" + db.string() + "' status");
  EXPECT_NE(status.output.find("t-always-crash (3 attempts)"), std::string::npos) << status.output;
}

TEST(Workers, sigterm_stops_cleanly_and_the_next_run_resumes) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "stop", 2);
  submit(db, dir / "c.json");
  const pid_t pid = test::spawn(run_args(db, {"--workers", "2"}), {"FIXTURE_SLEEP_MS=20000"},
                                (dir / "run.log").string());
  // wait until both jobs run
  for (int i = 0; i < 200; ++i) {
    db::Database d(db, db::Database::Mode::read_only);
    if (db::state_counts(d)[0].running == 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  kill(pid, SIGTERM);
  EXPECT_EQ(test::wait_exit(pid), 128 + SIGTERM);
  {
    db::Database d(db, db::Database::Mode::read_only);
    const auto jobs = db::list_jobs(d, {});
    for (const auto& j : jobs) {
      EXPECT_EQ(j.state, "pending") << j.test_id;
      EXPECT_EQ(j.attempts, 0) << j.test_id;  // a clean stop uses up no attempt
      EXPECT_TRUE(fs::exists(fs::path(*j.out_dir) / "checkpoint.h5")) << "the job can resume";
    }
  }
  EXPECT_EQ(test::wait_exit(
                test::spawn(run_args(db, {"--workers", "2"}), {}, (dir / "run.log").string())),
            0);
  db::Database d(db, db::Database::Mode::read_only);
  EXPECT_EQ(db::state_counts(d)[0].done, 2);
  for (const auto& r : db::campaign_results(d, "stop")) {
    EXPECT_TRUE(nlohmann::json::parse(r.summary_json)["resumed"].get<bool>()) << r.test_id;
  }
}

TEST(Workers, heartbeat_keeps_a_long_job_from_being_reclaimed) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "long", 1);
  submit(db, dir / "c.json");
  // the job takes 3 s; the lease is 1 s; a second worker waits to grab it if it expires
  const std::vector<std::string> env = {"FIXTURE_SLEEP_MS=3000"};
  const pid_t a = test::spawn(run_args(db, {"--workers", "1", "--lease-s", "1"}), env,
                              (dir / "a.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const pid_t b = test::spawn(run_args(db, {"--workers", "1", "--lease-s", "1"}), env,
                              (dir / "b.log").string());
  EXPECT_EQ(test::wait_exit(a), 0);
  EXPECT_EQ(test::wait_exit(b), 0);
  db::Database d(db, db::Database::Mode::read_only);
  const auto jobs = db::list_jobs(d, {});
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].state, "done");
  EXPECT_EQ(jobs[0].attempts, 1);
  EXPECT_EQ(test::count_lines(fs::path(*jobs[0].out_dir) / "runs.log"), 1);
}

TEST(Workers, corrupted_or_missing_artifacts_are_detected) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "art", 3);
  submit(db, dir / "c.json");
  ASSERT_EQ(test::wait_exit(
                test::spawn(run_args(db, {"--workers", "2"}), {}, (dir / "run.log").string())),
            0);
  auto r = test::run_shearlab("--db '" + db.string() + "' status --verify");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::vector<db::CampaignResult> results;
  {
    db::Database d(db, db::Database::Mode::read_only);
    results = db::campaign_results(d, "art");
  }
  ASSERT_EQ(results.size(), 3u);
  {
    // same size, one byte changed
    std::fstream f(results[0].artifact_path("test.h5"),
                   std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(10);
    f.put('#');
  }
  fs::remove(results[1].artifact_path("summary.json"));
  r = test::run_shearlab("--db '" + db.string() + "' status --verify");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(results[0].test_id + ": " + results[0].artifact_path("test.h5") +
                          ": sha256 differs"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(results[1].artifact_path("summary.json") + ": missing"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find(results[2].test_id + ":"), std::string::npos) << r.output;
}

TEST(Workers, export_and_query_read_the_results) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "exp", 3);
  submit(db, dir / "c.json");
  ASSERT_EQ(test::wait_exit(
                test::spawn(run_args(db, {"--workers", "1"}), {}, (dir / "run.log").string())),
            0);
  const std::string pre = "--db '" + db.string() + "' ";
  auto r = test::run_shearlab(pre + "export --csv --campaign exp");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 4);
  EXPECT_NE(r.output.find("final_e"), std::string::npos);
  r = test::run_shearlab(pre + "export --json");
  const auto rows = nlohmann::json::parse(r.output);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0]["summary"]["final"]["e"], 0.7);
  EXPECT_EQ(rows[0]["artifacts"].size(), 2u);
  r = test::run_shearlab(pre +
                         "query --sql \"SELECT COUNT(*) AS n FROM results WHERE spec_seed >= 1\"");
  EXPECT_EQ(r.output, "n\n2\n");
  r = test::run_shearlab(pre + "query --sql \"UPDATE jobs SET state = 'pending'\"");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("only a query that reads"), std::string::npos) << r.output;
  r = test::run_shearlab(pre + "query --param seed=2");
  EXPECT_NE(r.output.find("job-2\t"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("job-1\t"), std::string::npos) << r.output;
}

namespace {

// A queue of one fixture-like job in `dir`, with `max_attempts` 1 so that a lost lease
// ends it `failed` at the next claim by anyone.
void submit_one(const fs::path& db_file, int max_attempts = 1) {
  db::Database d(db_file);
  db::NewJob j;
  j.job_hash = "hash-one";
  j.test_id = "one";
  j.protocol = "drained_monotonic";
  j.spec_json = R"({"test_id":"one"})";
  j.engine_version = "0";
  j.max_attempts = max_attempts;
  db::submit_campaign(d, {"c", "", "c.json", "{}", "h"}, {j}, db::unix_now());
}

// Once the worker under test has claimed the job, claims (and so expires jobs whose lease
// ran out) every 50 ms until `done`, as another worker would; returns how many it took.
int claim_until(const fs::path& db_file, const std::atomic<bool>& done) {
  db::Database d(db_file);
  db::JobFilter running;
  running.state = "running";
  while (!done.load() && db::list_jobs(d, running).empty())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  int taken = 0;
  while (!done.load()) {
    if (db::claim_job(d, {"other", 30, "/elsewhere", std::nullopt, {}}, db::unix_now())) ++taken;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return taken;
}

// One job submitted to DIR/q.db, and a worker for it alone with a lease of 1 s that runs
// `command` as the job.
runner::WorkerOptions one_job_with_a_short_lease(const test::TempDir& dir, std::vector<std::string> command) {
  submit_one(dir / "q.db");
  runner::WorkerOptions o;
  o.db_path = dir / "q.db";
  o.jobs_dir = dir / "jobs";
  o.job_command = std::move(command);
  o.lease_s = 1;
  o.max_jobs = 1;
  return o;
}

}  // namespace

TEST(Workers, lease_is_renewed_while_a_slow_child_is_stopped) {
  test::TempDir dir;
  const auto db_file = dir / "q.db";
  // ignores SIGTERM: the worker waits its full stop grace before SIGKILL
  runner::WorkerOptions o =
      one_job_with_a_short_lease(dir, {"/bin/sh", "-c", "trap '' TERM; touch {out}/started; sleep 30", "{spec}"});
  o.stop_grace_s = 3;
  std::atomic<bool> stop{false}, done{false};
  std::thread stopper([&] {
    while (!fs::exists(dir / "jobs" / "hash-one" / "started"))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    stop.store(true);
  });
  std::thread other([&] { EXPECT_EQ(claim_until(db_file, done), 0); });
  const auto stats = runner::run_worker(o, stop, nullptr);
  done.store(true);
  stopper.join();
  other.join();
  EXPECT_EQ(stats.released, 1);
  db::Database d(db_file, db::Database::Mode::read_only);
  const auto jobs = db::list_jobs(d, {});
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].state, "pending") << jobs[0].error.value_or("");
}

TEST(Workers, lease_is_renewed_while_a_large_artifact_is_hashed) {
  test::TempDir dir;
  const auto db_file = dir / "q.db";
  // A sparse 512 MiB test.h5: written at once, hashed in seconds, far beyond the lease.
  const runner::WorkerOptions o = one_job_with_a_short_lease(
      dir, {"/bin/sh", "-c", "truncate -s 512M {out}/test.h5 && echo '{\"e0\":0.7}' > {out}/summary.json",
            "{spec}"});
  std::atomic<bool> stop{false}, done{false};
  std::thread other([&] { EXPECT_EQ(claim_until(db_file, done), 0); });
  const auto stats = runner::run_worker(o, stop, nullptr);
  done.store(true);
  other.join();
  EXPECT_EQ(stats.done, 1);
  EXPECT_EQ(stats.lost, 0);
  db::Database d(db_file, db::Database::Mode::read_only);
  EXPECT_EQ(db::list_jobs(d, {})[0].state, "done");
}

TEST(Workers, a_spec_that_cannot_be_written_is_retried_not_failed_as_bad_input) {
  test::TempDir dir;
  const auto db_file = dir / "q.db";
  submit_one(db_file, 3);
  // The job folder's spec.json.tmp leads to /dev/full: every write to it fails with
  // ENOSPC, as on a full disk.
  const auto job_dir = dir / "jobs" / "hash-one";
  fs::create_directories(job_dir);
  fs::create_symlink("/dev/full", job_dir / "spec.json.tmp");
  runner::WorkerOptions o;
  o.db_path = db_file;
  o.jobs_dir = dir / "jobs";
  o.job_command = {kFixture};
  o.max_jobs = 1;
  std::atomic<bool> stop{false};
  const auto stats = runner::run_worker(o, stop, nullptr);
  EXPECT_EQ(stats.retried, 1);
  EXPECT_EQ(stats.failed, 0);
  EXPECT_FALSE(fs::exists(job_dir / "runs.log")) << "the job program must not have run";
  db::Database d(db_file, db::Database::Mode::read_only);
  const auto jobs = db::list_jobs(d, {});
  EXPECT_EQ(jobs[0].state, "pending");
  EXPECT_NE(jobs[0].error.value_or("").find("cannot write"), std::string::npos)
      << jobs[0].error.value_or("");
}

TEST(Workers, a_job_folder_in_use_by_a_paused_attempt_is_not_run_twice) {
  test::TempDir dir;
  const auto db_file = dir / "q.db";
  submit_one(db_file, 3);
  const auto jobs_dir = fs::absolute(dir / "jobs");
  const auto job_dir = jobs_dir / "hash-one";
  {
    // A worker claims the job with a short lease and is then paused: its child runs on,
    // and holds the folder, while the lease expires.
    db::Database d(db_file);
    ASSERT_TRUE(
        db::claim_job(d, {"paused", 0.2, jobs_dir.string(), std::nullopt, {}}, db::unix_now()));
  }
  fs::create_directories(job_dir);
  const int fd = ::open((job_dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  runner::WorkerOptions o;
  o.db_path = db_file;
  o.jobs_dir = jobs_dir;
  o.job_command = {kFixture};
  std::atomic<bool> stop{false};
  const auto stats = runner::run_worker(o, stop, nullptr);
  ::close(fd);
  EXPECT_EQ(stats.done, 0);
  EXPECT_FALSE(fs::exists(job_dir / "runs.log")) << "a second child ran in the folder";
  db::Database d(db_file, db::Database::Mode::read_only);
  const auto jobs = db::list_jobs(d, {});
  EXPECT_EQ(jobs[0].state, "pending");
  EXPECT_EQ(jobs[0].attempts, 1);  // the paused attempt's; the refused one gave its back
  db::Statement s(d, "SELECT detail FROM events WHERE kind = 'released'");
  ASSERT_TRUE(s.step());
  EXPECT_NE(s.column_text(0).find("still in use"), std::string::npos) << s.column_text(0);
}

TEST(Database, concurrent_first_opens_of_a_new_file_all_succeed) {
  test::TempDir dir;
  for (int round = 0; round < 3; ++round) {
    const auto db = dir / ("new" + std::to_string(round) + ".db");
    std::vector<pid_t> pids;
    for (int i = 0; i < 6; ++i) {
      // names built by appending: GCC 12's -Wrestrict misreads `"c" + std::to_string(i)`
      std::string name = "c";
      name += std::to_string(i);
      std::string prefix = "p";
      prefix += std::to_string(i);
      const auto c = dir / (name + ".json");
      test::write_fixture_campaign(c, name, 2, 3, prefix);
      pids.push_back(test::spawn({kShearlab, "--db", db.string(), "campaign", "submit", c.string()},
                                 {}, (dir / ("submit" + std::to_string(i) + ".log")).string()));
    }
    for (auto pid : pids) EXPECT_EQ(test::wait_exit(pid), 0) << "round " << round;
    db::Database d(db, db::Database::Mode::read_only);
    EXPECT_EQ(db::state_counts(d).size(), 6u);
  }
  for (int i = 0; i < 6; ++i) {
    std::ifstream in(dir / ("submit" + std::to_string(i) + ".log"));
    std::stringstream s;
    s << in.rdbuf();
    EXPECT_EQ(s.str().find("failed"), std::string::npos) << s.str();
  }
}

TEST(Workers, query_run_and_export_refuse_what_would_select_nothing_or_write) {
  test::TempDir dir;
  const auto db = dir / "q.db";
  test::write_fixture_campaign(dir / "c.json", "msg", 2);
  submit(db, dir / "c.json");
  const std::string pre = "--db '" + db.string() + "' ";
  const auto expect_2 = [&](const std::string& args, const std::string& says) {
    const auto r = test::run_shearlab(pre + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << args << ": " << r.output;
  };
  expect_2("query --param 'shear[=1'", "shear[");
  expect_2("query --param 'sede=1'", "not a field of the test spec");
  expect_2("query --param 'seed=abc'", "not a number");
  expect_2("query --param 'protocol=sideways'", "not one of");
  expect_2("query --sql 'SELECT 1; SELECT 2'", "one statement");
  expect_2("query --sql \"VACUUM INTO '" + (dir / "copy.db").string() + "'\"", "VACUUM");
  EXPECT_FALSE(fs::exists(dir / "copy.db"));
  expect_2("query --sql \"ATTACH '" + (dir / "other.db").string() + "' AS o\"", "ATTACH");
  expect_2("query --sql 'PRAGMA query_only = OFF'", "--sql");
  expect_2("run --campaign nosuch --job-command " + kFixture, "nosuch");
  expect_2("status --campaign nosuch", "nosuch");
  expect_2("export --csv --campaign nosuch", "nosuch");
  auto r = test::run_shearlab(pre + "query --sql 'PRAGMA table_info(jobs)'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = test::run_shearlab(pre + "query --param 'protocol=drained_monotonic' --param 'seed>=1'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("job-1\t"), std::string::npos) << r.output;
  // REALs in text output read back to the same double
  r = test::run_shearlab(pre + "query --sql 'SELECT 0.1 + 0.2 AS x'");
  EXPECT_EQ(r.output, "x\n0.30000000000000004\n");
}

TEST(Workers, a_db_that_is_not_ours_is_bad_input_naming_the_file) {
  test::TempDir dir;
  const auto text = dir / "notes.txt";
  {
    std::ofstream out(text);
    for (int i = 0; i < 100; ++i) out << "these are notes, not a database\n";
  }
  test::write_fixture_campaign(dir / "c.json", "c", 1);
  for (const std::string& args :
       std::vector<std::string>{"status", "campaign submit '" + (dir / "c.json").string() + "'"}) {
    const auto r = test::run_shearlab("--db '" + text.string() + "' " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(text.string()), std::string::npos) << r.output;
  }
}
