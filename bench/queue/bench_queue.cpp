// Queue benchmark (a program, not a timed test): claim and complete N empty jobs with W
// workers, and report jobs per second and the per-job overhead.
//
//   bench_queue [--jobs 10000] [--workers 2] [--dir DIR]
//
// Three measurements in the same run:
//   A  database only: each worker thread loops claim -> complete (no process);
//   B  full worker path (runner::run_worker): claim, spec.json, child process (the
//      fixture job program, a test fixture that writes summary.json + test.h5),
//      heartbeat loop, SHA-256 of the artifacts, complete;
//   C  baseline for B: the same child processes started and awaited by W threads with
//      no queue at all. B - C is what the queue adds per job.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "db/database.h"
#include "db/queue.h"
#include "runner/child_process.h"
#include "runner/worker.h"

namespace fs = std::filesystem;
using namespace shearlab;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void submit_empty_jobs(const fs::path& db_path, int n) {
  db::Database d(db_path);
  std::vector<db::NewJob> jobs;
  for (int i = 0; i < n; ++i) {
    db::NewJob j;
    j.job_hash = "bench-" + std::to_string(i);
    j.test_id = "bench-" + std::to_string(i);
    j.protocol = "drained_monotonic";
    j.spec_json =
        R"({"test_id":"bench-)" + std::to_string(i) + R"(","protocol":"drained_monotonic"})";
    j.engine_version = "bench";
    jobs.push_back(std::move(j));
  }
  db::submit_campaign(d, {"bench", "", "", "{}", ""}, jobs, db::unix_now());
}

int done_jobs(const fs::path& db_path) {
  db::Database d(db_path, db::Database::Mode::read_only);
  return db::state_counts(d).at(0).done;
}

void report(const char* what, int n, int workers, double seconds) {
  std::printf("%-44s %8.2f s  %9.0f jobs/s  %7.3f ms per job per worker\n", what, seconds,
              n / seconds, 1e3 * seconds * workers / n);
}

}  // namespace

int main(int argc, char** argv) {
  int n = 10000, workers = 2;
  fs::path dir = fs::temp_directory_path() / ("shearlab-bench-queue-" + std::to_string(::getpid()));
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--jobs")) n = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--workers")) workers = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--dir")) dir = argv[i + 1];
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::printf("queue benchmark: %d jobs, %d workers, SQLite WAL in %s\n", n, workers, dir.c_str());

  // A: the database alone
  {
    const auto db_path = dir / "a.db";
    submit_empty_jobs(db_path, n);
    const auto t0 = Clock::now();
    std::vector<std::thread> threads;
    for (int w = 0; w < workers; ++w) {
      threads.emplace_back([&, w] {
        db::Database d(db_path);
        const db::ClaimOptions o{"bench:" + std::to_string(w), 60, (dir / "jobs-a").string(),
                                 std::nullopt, {}};
        while (auto job = db::claim_job(d, o, db::unix_now())) {
          if (!db::complete_job(d, job->job_hash, o.owner, "{}", {}, db::unix_now())) std::abort();
        }
      });
    }
    for (auto& t : threads) t.join();
    const double s = seconds_since(t0);
    if (done_jobs(db_path) != n) std::abort();
    report("A  claim + complete (database only)", n, workers, s);
  }

#ifdef FIXTURE_JOB
  // B and C alternate in rounds of n/rounds jobs, so that a change in the machine's load
  // (it is shared) hits both alike.
  const int rounds = 10;
  const int chunk = n / rounds;
  double b = 0, c = 0;
  const auto spec = dir / "spec.json";
  std::ofstream(spec) << R"({"test_id":"bench","protocol":"drained_monotonic"})";
  const auto db_path = dir / "b.db";
  submit_empty_jobs(db_path, chunk * rounds);
  for (int round = 0; round < rounds; ++round) {
    {  // C: child processes without a queue (the baseline)
      std::atomic<int> next{0};
      const auto t0 = Clock::now();
      std::vector<std::thread> threads;
      for (int w = 0; w < workers; ++w) {
        threads.emplace_back([&, w] {
          const auto out = dir / ("jobs-c-" + std::to_string(w));
          fs::create_directories(out);
          while (next.fetch_add(1) < chunk) {
            runner::ChildProcess child(runner::job_argv({FIXTURE_JOB}, spec.string(), out.string()),
                                       out / "job.log", out);
            while (!child.wait_for(1.0)) {
            }
          }
        });
      }
      for (auto& t : threads) t.join();
      c += seconds_since(t0);
    }
    {  // B: the real worker, chunk jobs in all
      const std::atomic<bool> stop{false};
      const auto t0 = Clock::now();
      std::vector<std::thread> threads;
      for (int w = 0; w < workers; ++w) {
        threads.emplace_back([&, w] {
          runner::WorkerOptions o;
          o.db_path = db_path;
          o.jobs_dir = dir / "jobs-b";
          o.job_command = {FIXTURE_JOB};
          o.index = w;
          o.owner = "bench:" + std::to_string(w);
          o.max_jobs = chunk / workers + (w < chunk % workers ? 1 : 0);
          runner::run_worker(o, stop, nullptr);
        });
      }
      for (auto& t : threads) t.join();
      b += seconds_since(t0);
    }
  }
  if (done_jobs(db_path) != chunk * rounds) std::abort();
  report("C  child processes alone (baseline)", chunk * rounds, workers, c);
  report("B  full worker path (run_worker + child)", chunk * rounds, workers, b);
  std::printf("B / C = %.2f; queue overhead per job (B - C) = %.3f ms per worker\n", b / c,
              1e3 * (b - c) * workers / (chunk * rounds));
#else
  std::printf("B, C skipped: built without the fixture job (SHEARLAB_BUILD_TESTS=OFF)\n");
#endif
  fs::remove_all(dir);
  return 0;
}
