#include "runner/worker.h"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "db/database.h"
#include "db/queue.h"
#include "runner/child_process.h"
#include "runner/sha256.h"

namespace shearlab::runner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Exit code of `shearlab sim` for a bad spec (InputError): retrying cannot help.
constexpr int kBadInputExit = 2;

void write_file_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw RuntimeError("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

std::string tail_of(const fs::path& file, std::size_t max_chars) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// Reads summary.json and checksums the artifacts; throws RuntimeError naming what is
// wrong (the job then counts as failed and is retried).
std::vector<db::Artifact> collect_artifacts(const fs::path& dir, std::string& summary_text) {
  std::vector<db::Artifact> out;
  for (const auto* list : {&required_artifacts(), &optional_artifacts()}) {
    const bool required = list == &required_artifacts();
    for (const auto& name : *list) {
      const fs::path p = dir / name;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) {
        if (required) throw RuntimeError("the job exited 0 but wrote no " + name);
        continue;
      }
      out.push_back({name, fs::absolute(p).string(), static_cast<std::int64_t>(fs::file_size(p)),
                     sha256_file_hex(p)});
    }
  }
  std::ifstream in(dir / "summary.json", std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  summary_text = s.str();
  try {
    const auto j = nlohmann::json::parse(summary_text);
    if (!j.is_object()) throw RuntimeError("summary.json is not a JSON object");
    summary_text = j.dump();  // compact, valid: the results' generated columns read it
  } catch (const nlohmann::json::exception& e) {
    throw RuntimeError(std::string("summary.json is not valid JSON: ") + e.what());
  }
  return out;
}

}  // namespace

const std::vector<std::string>& required_artifacts() {
  static const std::vector<std::string> names = {"summary.json", "test.h5"};
  return names;
}

const std::vector<std::string>& optional_artifacts() {
  static const std::vector<std::string> names = {"test.xmf"};
  return names;
}

std::string default_owner(int index) {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  return std::string(host) + ":" + std::to_string(::getpid()) + ":" + std::to_string(index);
}

WorkerStats run_worker(const WorkerOptions& options, const std::atomic<bool>& stop,
                       ProgressBoard* board) {
  WorkerStats stats;
  db::Database database(options.db_path);
  const std::string owner = options.owner.empty() ? default_owner(options.index) : options.owner;
  std::vector<std::string> command = options.job_command;
  if (command.empty()) command = {current_executable().string(), "sim"};
  fs::create_directories(options.jobs_dir);
  const std::string jobs_dir = fs::absolute(options.jobs_dir).lexically_normal().string();
  const db::ClaimOptions claim{owner, options.lease_s, jobs_dir, options.campaign};
  const auto say = [&](const std::string& text) {
    if (board) board->line("[" + owner + "] " + text);
  };

  int claims = 0;
  while (!stop.load() && (options.max_jobs < 0 || claims < options.max_jobs)) {
    auto job = db::claim_job(database, claim, db::unix_now());
    if (!job) {
      if (!options.wait_for_running) break;
      db::JobFilter running;
      running.campaign = options.campaign;
      running.state = "running";
      if (db::list_jobs(database, running).empty()) break;
      const auto until = Clock::now() + std::chrono::duration<double>(options.idle_poll_s);
      while (!stop.load() && Clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    ++claims;
    const fs::path dir = job->out_dir;
    std::unique_ptr<ChildProcess> child;
    try {
      fs::create_directories(dir);
      // Same spec, same dir on every attempt: a restarted job resumes from checkpoint.h5.
      write_file_atomically(dir / "spec.json", job->spec_json);
      child = std::make_unique<ChildProcess>(
          job_argv(command, (dir / "spec.json").string(), dir.string()), dir / "job.log", dir);
    } catch (const std::exception& e) {
      // A full disk or a missing program: this job fails (and is retried); the worker goes on.
      std::string state;
      if (db::fail_job(database, job->job_hash, owner, std::string("could not start: ") + e.what(),
                       false, db::unix_now(), &state)) {
        ++(state == "failed" ? stats.failed : stats.retried);
      }
      say("could not start " + job->test_id + ": " + e.what());
      continue;
    }
    JobProgress progress;
    progress.busy = true;
    progress.test_id = job->test_id;
    progress.job_hash = job->job_hash;
    progress.attempt = job->attempt;
    progress.started_unix = db::unix_now();
    if (board) board->set(options.index, progress);
    say("start " + job->test_id + " (attempt " + std::to_string(job->attempt) + "/" +
        std::to_string(job->max_attempts) + ")");

    std::optional<ExitStatus> status;
    bool lease_lost = false;
    bool stopped = false;
    {
      const auto heartbeat_every = std::chrono::duration<double>(options.lease_s / 3.0);
      auto next_heartbeat = Clock::now() + heartbeat_every;
      auto next_progress = Clock::now() + std::chrono::milliseconds(250);
      for (;;) {
        // Woken at once when the child ends; otherwise every 100 ms for the stop flag,
        // the heartbeat and the progress file.
        status = child->wait_for(0.1);
        if (status) break;
        if (stop.load()) {
          status = child->stop(options.stop_grace_s);
          stopped = true;
          break;
        }
        const auto now = Clock::now();
        if (now >= next_heartbeat) {
          if (!db::heartbeat_job(database, job->job_hash, owner, options.lease_s, db::unix_now())) {
            // Someone reclaimed it (we were too slow): stop, and write nothing.
            lease_lost = true;
            child->stop(options.stop_grace_s);
            break;
          }
          next_heartbeat = now + heartbeat_every;
        }
        if (board && now >= next_progress) {
          read_progress_file(dir.string(), progress);
          board->set(options.index, progress);
          next_progress = now + std::chrono::milliseconds(250);
        }
      }
    }
    const double elapsed = db::unix_now() - progress.started_unix;
    char took[32];
    std::snprintf(took, sizeof took, "%.1f s", elapsed);
    if (lease_lost) {
      ++stats.lost;
      say("lost the lease of " + job->test_id + "; another worker has it");
    } else if (stopped) {
      if (db::release_job(database, job->job_hash, owner, db::unix_now())) ++stats.released;
      say("stopped " + job->test_id + " (" + status->text() + "); it resumes on the next run");
    } else if (status->exited() && status->code == 0) {
      std::string summary;
      std::vector<db::Artifact> artifacts;
      std::string problem;
      try {
        artifacts = collect_artifacts(dir, summary);
      } catch (const std::exception& e) {
        problem = e.what();
      }
      if (problem.empty()) {
        if (db::complete_job(database, job->job_hash, owner, summary, artifacts, db::unix_now())) {
          ++stats.done;
          say("done " + job->test_id + " (" + took + ")");
        } else {
          ++stats.lost;
          say("finished " + job->test_id + " but had lost its lease; result dropped");
        }
      } else {
        std::string state;
        if (db::fail_job(database, job->job_hash, owner, problem, false, db::unix_now(), &state)) {
          ++(state == "failed" ? stats.failed : stats.retried);
        }
        say("failed " + job->test_id + ": " + problem);
      }
    } else {
      const bool permanent = status->exited() && status->code == kBadInputExit;
      std::string error = status->text();
      if (permanent) error += " (bad test spec)";
      const auto log = tail_of(dir / "job.log", 600);
      if (!log.empty()) error += ": " + log;
      std::string state;
      if (db::fail_job(database, job->job_hash, owner, error, permanent, db::unix_now(), &state)) {
        ++(state == "failed" ? stats.failed : stats.retried);
        say((state == "failed" ? "failed " : "will retry ") + job->test_id + ": " + status->text());
      } else {
        ++stats.lost;
      }
    }
    if (board) board->clear(options.index);
  }
  return stats;
}

}  // namespace shearlab::runner
