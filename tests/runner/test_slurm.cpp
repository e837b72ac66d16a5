// The Slurm backend against a real one-node Slurm (slurmctld, slurmd, munge) that the
// test starts itself under a temporary folder and stops by PID
// (tests/runner/slurm/start-slurm.sh, stop-slurm.sh). The jobs run the fixture job
// program (a test fixture, not a simulation) through `sbatch --array`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <sstream>

#include "db/database.h"
#include "db/queue.h"
#include "db/results.h"
#include "runner/campaign.h"
#include "runner/slurm_backend.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
namespace fs = std::filesystem;

namespace {

const fs::path kScripts = fs::path(SHEARLAB_SOURCE_DIR) / "tests" / "runner" / "slurm";

std::string missing_slurm_binaries() {
  std::string missing;
  for (const char* b :
       {"slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "sinfo", "munged", "munge"}) {
    const auto r = test::run_command(std::string("PATH=\"$PATH:/usr/sbin\" command -v ") + b);
    if (r.exit_code != 0) {
      if (!missing.empty()) missing += ", ";
      missing += b;
    }
  }
  return missing;
}

// 'a b' -> "'a b'" (paths here contain no quote); built by appending, which GCC 12's
// -Wrestrict does not misread as `"'" + string` can be.
std::string quoted(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

// Stops the private Slurm whatever way the test ends.
struct SlurmGuard {
  fs::path dir;
  ~SlurmGuard() { test::run_command(quoted(kScripts / "stop-slurm.sh") + " " + quoted(dir)); }
};

}  // namespace

TEST(Slurm, demo_campaign_runs_as_a_job_array_through_the_same_queue) {
  const auto missing = missing_slurm_binaries();
  if (!missing.empty()) GTEST_SKIP() << "Slurm binaries absent: " << missing;
  test::TempDir dir;
  const auto slurm_dir = dir / "slurm";
  SlurmGuard guard{slurm_dir};
  auto r = test::run_command(quoted(kScripts / "start-slurm.sh") + " " + quoted(slurm_dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  setenv("SLURM_CONF", (slurm_dir / "slurm.conf").c_str(), 1);

  const auto campaign_file = fs::path(SHEARLAB_SOURCE_DIR) / "campaigns" / "demo.json";
  const auto n_jobs = static_cast<int>(shearlab::runner::load_campaign(campaign_file).jobs.size());
  ASSERT_GT(n_jobs, 1);
  const auto db = dir / "q.db";
  const std::string pre = "--db " + quoted(db) + " ";
  r = test::run_shearlab(pre + "campaign submit " +
                         quoted(fs::path(SHEARLAB_SOURCE_DIR) / "campaigns" / "demo.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // SHEARLAB_SLURM_TEST_REAL_SIM=1 runs the demo's real simulations (`shearlab sim`)
  // instead of the fixture job program.
  const bool real_sim = std::getenv("SHEARLAB_SLURM_TEST_REAL_SIM") != nullptr;
  r = test::run_shearlab(pre + "run --backend slurm --workers 2 --wait --jobs-dir " +
                         quoted(dir / "jobs") +
                         (real_sim ? std::string() : " --job-command " + quoted(FIXTURE_JOB)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // MaxArraySize is 4 in the private Slurm: the jobs went in arrays of at most 4 tasks
  int arrays = 0;
  for (auto pos = r.output.find("submitted Slurm array"); pos != std::string::npos;
       pos = r.output.find("submitted Slurm array", pos + 1))
    ++arrays;
  EXPECT_EQ(arrays, (n_jobs + 3) / 4) << r.output;

  db::Database d(db, db::Database::Mode::read_only);
  const auto counts = db::state_counts(d);
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0].done, n_jobs) << r.output;
  // every job was claimed by its own array task (one process each)
  db::Statement s(d, "SELECT COUNT(DISTINCT owner), COUNT(*) FROM events WHERE kind = 'done'");
  s.step();
  EXPECT_EQ(s.column_int(0), n_jobs);
  EXPECT_EQ(s.column_int(1), n_jobs);
  EXPECT_EQ(db::campaign_results(d, "demo").size(), static_cast<size_t>(n_jobs));

  // status shows Slurm's view beside the database's
  r = test::run_shearlab(pre + "status");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  int completed = 0;
  std::istringstream words(r.output);
  for (std::string prev, word; words >> word; prev = word) {
    if (word == "COMPLETED") completed += std::atoi(prev.c_str());
  }
  EXPECT_EQ(completed, n_jobs) << r.output;
  unsetenv("SLURM_CONF");
}

TEST(Slurm, status_reads_a_schema_1_database_without_migrating_it) {
  test::TempDir dir;
  const auto db = dir / "v1.db";
  {
    db::Database d(db);
    // as a build that only knew version 1 left it
    d.exec("DROP TABLE slurm_arrays; PRAGMA user_version = 1");
  }
  const auto r = test::run_shearlab("--db " + quoted(db) + " status");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  db::Database ro(db, db::Database::Mode::read_only);
  EXPECT_EQ(ro.user_version(), 1);  // reading changed nothing
}

TEST(Slurm, arrays_stay_below_max_array_size) {
  using runner::array_chunks;
  EXPECT_EQ(array_chunks(5, 1001), std::vector<int>({5}));
  EXPECT_EQ(array_chunks(1001, 1001), std::vector<int>({1001}));  // indices 0..1000
  EXPECT_EQ(array_chunks(2500, 1001), std::vector<int>({1001, 1001, 498}));
  EXPECT_TRUE(array_chunks(0, 1001).empty());
  EXPECT_EQ(runner::parse_max_array_size("AccountingStorageType = (null)\n"
                                         "MaxArraySize            = 40001\nMaxJobCount = 10000\n"),
            40001);
  EXPECT_EQ(runner::parse_max_array_size("MaxJobCount = 10000\n"), runner::kDefaultMaxArraySize);
}
