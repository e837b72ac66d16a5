#include "runner/worker.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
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
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  out << text;
  // A full disk shows only when the buffer is flushed, i.e. at close: checked before that,
  // an empty spec.json went into place and the job "failed" as a bad spec (exit 2).
  out.close();
  if (!out) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw RuntimeError("cannot write " + tmp.string() + " (disk full?)");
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

// Exclusive use of a job folder (flock on DIR/.lock) for as long as it lives. A lease
// only orders the database: a worker that is paused (SIGSTOP, ^Z) keeps its child running
// while its lease expires, and the worker that reclaims the job must not start a second
// child in the same folder. The lock dies with the worker's process (a SIGKILLed worker's
// child dies too, PR_SET_PDEATHSIG), so it never outlives the attempt that holds it.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const fs::path file = dir / ".lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw RuntimeError("cannot open " + file.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      if (err != EWOULDBLOCK)
        throw RuntimeError("cannot lock " + file.string() + ": " + std::strerror(err));
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// Renews the lease of the worker's current job from a thread and connection of its own,
// so the lease holds for as long as the job is in hand: while the child runs, through the
// child's stop grace (20 s) and while the artifacts are hashed (minutes for a large
// test.h5), not only while the worker's own loop happens to be heartbeating.
class LeaseKeeper {
 public:
  LeaseKeeper(const fs::path& db_path, std::string owner, double lease_s)
      : database_(db_path), owner_(std::move(owner)), lease_s_(lease_s) {
    thread_ = std::thread([this] { loop(); });
  }
  ~LeaseKeeper() {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LeaseKeeper(const LeaseKeeper&) = delete;
  LeaseKeeper& operator=(const LeaseKeeper&) = delete;

  void keep(const std::string& job_hash) {
    std::lock_guard lock(mutex_);
    job_hash_ = job_hash;
    lost_ = false;
    next_ = Clock::now() + interval();
  }
  void drop() {
    std::lock_guard lock(mutex_);
    job_hash_.clear();
  }
  // True once a renewal found the job no longer ours (another worker reclaimed it).
  bool lost() const { return lost_.load(); }

 private:
  Clock::duration interval() const {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(lease_s_ / 3.0));
  }
  void loop() {
    std::unique_lock lock(mutex_);
    while (!quit_) {
      wake_.wait_until(lock, next_);
      if (quit_) break;
      if (Clock::now() < next_) continue;
      next_ = Clock::now() + interval();
      if (job_hash_.empty()) continue;
      const std::string job = job_hash_;
      // Not under the lock: keep()/drop() must not wait for the busy timeout.
      lock.unlock();
      bool held = true;
      try {
        held = db::heartbeat_job(database_, job, owner_, lease_s_, db::unix_now());
      } catch (const std::exception&) {
        // A busy or briefly unreachable database: try again at the next interval (the
        // lease is three intervals long).
      }
      lock.lock();
      if (!held && job_hash_ == job) lost_ = true;
    }
  }

  db::Database database_;
  std::string owner_;
  double lease_s_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string job_hash_;
  Clock::time_point next_ = Clock::now();
  std::atomic<bool> lost_{false};
  bool quit_ = false;
  std::thread thread_;
};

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
  if (!std::isfinite(options.lease_s) || options.lease_s <= 0)
    throw InputError("", "lease_s", "must be a finite number of seconds > 0");
  WorkerStats stats;
  db::Database database(options.db_path);
  const std::string owner = options.owner.empty() ? default_owner(options.index) : options.owner;
  std::vector<std::string> command = options.job_command;
  if (command.empty()) command = {current_executable().string(), "sim"};
  fs::create_directories(options.jobs_dir);
  const std::string jobs_dir = fs::absolute(options.jobs_dir).lexically_normal().string();
  db::ClaimOptions claim{owner, options.lease_s, jobs_dir, options.campaign, {}};
  LeaseKeeper lease(options.db_path, owner, options.lease_s);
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
    lease.keep(job->job_hash);
    const fs::path dir = job->out_dir;
    std::unique_ptr<ChildProcess> child;
    std::optional<FolderLock> folder;
    try {
      fs::create_directories(dir);
      folder.emplace(dir);
      if (!folder->held()) {
        // An earlier attempt's child still writes there (its worker paused past its
        // lease): hand the job back untouched and leave it to a later claim.
        db::release_job(database, job->job_hash, owner, db::unix_now(),
                        "job folder still in use by an earlier attempt; left for a later run");
        lease.drop();
        claim.skip.push_back(job->job_hash);
        --claims;
        say("left " + job->test_id + ": its folder is still in use by an earlier attempt");
        continue;
      }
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
      lease.drop();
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
      auto next_progress = Clock::now() + std::chrono::milliseconds(250);
      for (;;) {
        // Woken at once when the child ends; otherwise every 100 ms for the stop flag,
        // the lease and the progress file.
        status = child->wait_for(0.1);
        if (status) break;
        if (stop.load()) {
          status = child->stop(options.stop_grace_s);
          stopped = true;
          break;
        }
        if (lease.lost()) {
          // Someone reclaimed it (we were too slow): stop, and write nothing.
          lease_lost = true;
          child->stop(options.stop_grace_s);
          break;
        }
        const auto now = Clock::now();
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
    lease.drop();
    if (board) board->clear(options.index);
  }
  return stats;
}

}  // namespace shearlab::runner
