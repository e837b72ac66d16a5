#include "runner/slurm_backend.h"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "db/queue.h"
#include "runner/child_process.h"
#include "runner/stop_signal.h"

namespace shearlab::runner {
namespace {

namespace fs = std::filesystem;

// Pending jobs and those a dead worker left running with an expired lease: each needs an
// array task to claim it, or the job never completes.
int claimable_jobs(db::Database& database, const std::optional<std::string>& campaign) {
  return db::count_claimable(database, campaign, db::unix_now());
}

std::string task_script(const SlurmRunOptions& o) {
  std::string cmd =
      shell_quote(current_executable().string()) + " --db " +
      shell_quote(fs::absolute(o.db_path).string()) +
      " run --backend local --workers 1 --max-jobs 1" + " --no-wait --progress plain --jobs-dir " +
      shell_quote(fs::absolute(o.jobs_dir).string()) + " --lease-s " + std::to_string(o.lease_s);
  if (o.campaign) cmd += " --campaign " + shell_quote(*o.campaign);
  if (!o.job_command.empty()) {
    std::string line;
    for (const auto& a : o.job_command) {
      if (!line.empty()) line += ' ';
      line += shell_quote(a);
    }
    cmd += " --job-command " + shell_quote(line);
  }
  return "#!/bin/sh\n# One array task = one queue job, claimed through the database (shearlab "
         "run).\nexec " +
         cmd + "\n";
}

std::string submit_array(db::Database& database, const SlurmRunOptions& o, int tasks,
                         const std::string& after) {
  const fs::path dir = fs::absolute(o.jobs_dir) / "slurm";
  fs::create_directories(dir);
  const auto stamp = std::to_string(static_cast<long long>(db::unix_now() * 1000));
  const fs::path script = dir / ("array-" + stamp + ".sh");
  const std::string text = task_script(o);
  {
    std::ofstream out(script);
    out << text;
  }
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  std::string cmd = "sbatch --parsable --job-name=shearlab --array=0-" + std::to_string(tasks - 1) +
                    "%" + std::to_string(std::max(1, o.concurrency)) +
                    " --ntasks=1 --cpus-per-task=1 --chdir=" + shell_quote(dir.string()) +
                    " --output=" + shell_quote((dir / "%A_%a.out").string());
  if (!after.empty()) cmd += " --dependency=afterany:" + after;
  for (const auto& a : o.sbatch_args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " " + shell_quote(script.string()) + " 2>&1";
  int status = 0;
  std::string out = capture_command(cmd, &status);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (status != 0) throw RuntimeError("sbatch failed: " + out);
  // --parsable prints "jobid[;cluster]"
  const std::string id = out.substr(0, out.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw RuntimeError("sbatch printed no job id: " + out);
  }
  db::Statement s(database,
                  "INSERT INTO slurm_arrays (array_job_id, campaign, tasks, script, submitted) "
                  "VALUES (?1, ?2, ?3, ?4, ?5)");
  s.bind(1, id).bind(2, o.campaign).bind(3, tasks).bind(4, text).bind(5, db::unix_now());
  s.run();
  return id;
}

bool in_queue(const std::string& id) {
  int status = 0;
  const auto out = capture_command("squeue -h -j " + id + " -o %i 2>/dev/null", &status);
  return status == 0 && out.find_first_not_of(" \n") != std::string::npos;
}

}  // namespace

std::vector<int> array_chunks(int n, int max_array_size) {
  // Indices run 0..tasks-1 and must stay below MaxArraySize.
  const int most = std::max(1, max_array_size);
  std::vector<int> out;
  for (int left = n; left > 0; left -= most) out.push_back(std::min(left, most));
  return out;
}

int parse_max_array_size(const std::string& scontrol_config) {
  std::istringstream lines(scontrol_config);
  std::string line;
  while (std::getline(lines, line)) {
    const auto key = line.find("MaxArraySize");
    const auto eq = line.find('=', key);
    if (key == std::string::npos || eq == std::string::npos) continue;
    try {
      const int v = std::stoi(line.substr(eq + 1));
      if (v > 0) return v;
    } catch (const std::exception&) {
    }
  }
  return kDefaultMaxArraySize;
}

int max_array_size() {
  int status = 0;
  const auto text = capture_command("scontrol show config 2>/dev/null", &status);
  return status == 0 ? parse_max_array_size(text) : kDefaultMaxArraySize;
}

std::string shell_quote(const std::string& word) {
  std::string s = "'";
  for (char c : word) {
    if (c == '\'') {
      s += "'\\''";
    } else {
      s += c;
    }
  }
  return s + "'";
}

std::string capture_command(const std::string& command_line, int* status) {
  FILE* pipe = ::popen(command_line.c_str(), "r");
  if (!pipe) throw RuntimeError("cannot run: " + command_line);
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int st = ::pclose(pipe);
  if (status)
    *status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  return out;
}

bool slurm_available() {
  int status = 0;
  capture_command("command -v sbatch && command -v squeue && command -v scontrol", &status);
  return status == 0;
}

std::vector<std::string> run_on_slurm(db::Database& database, const SlurmRunOptions& options) {
  if (!slurm_available())
    throw RuntimeError("the slurm backend needs sbatch, squeue and scontrol on PATH");
  const auto& stop = install_stop_signal_handlers();
  std::vector<std::string> ids;
  for (int round = 0; round < (options.wait ? options.max_rounds : 1); ++round) {
    db::expire_last_attempts(database, db::unix_now(), "slurm submitter");
    const int n = claimable_jobs(database, options.campaign);
    if (n == 0) {
      // A task that died leaves its job running until the lease expires; with --wait that
      // job still needs a task, so wait for the lease rather than end as if complete.
      db::JobFilter running;
      running.campaign = options.campaign;
      running.state = "running";
      if (!options.wait || db::list_jobs(database, running).empty()) break;
      if (stop.load()) return ids;
      std::this_thread::sleep_for(std::chrono::duration<double>(options.poll_s));
      --round;
      continue;
    }
    // An array's task indices stay below MaxArraySize: more jobs go in several arrays,
    // each starting when the one before has ended, so that at most `concurrency` tasks run.
    std::vector<std::string> round_ids;
    for (const int tasks : array_chunks(n, max_array_size())) {
      const auto id = submit_array(database, options, tasks,
                                   round_ids.empty() ? std::string() : round_ids.back());
      round_ids.push_back(id);
      ids.push_back(id);
      std::cout << "submitted Slurm array " << id << ": " << tasks << " tasks, "
                << options.concurrency << " at a time\n"
                << std::flush;
    }
    if (!options.wait) break;
    for (const auto& id : round_ids) {
      std::string last;
      while (in_queue(id)) {
        if (stop.load()) {
          // Leave the arrays alone: their tasks stop cleanly on scancel's SIGTERM if the
          // user wants that; the jobs in the database stay resumable either way.
          std::cout << "stopped waiting; array " << id << " keeps running (scancel " << id
                    << " to stop it)\n";
          return ids;
        }
        std::map<std::string, int> by_state;
        for (const auto& t : slurm_tasks(id)) ++by_state[t.state];
        std::string line = "array " + id + ":";
        for (const auto& [state, count] : by_state) {
          line += ' ';
          line += std::to_string(count);
          line += ' ';
          line += state;
        }
        if (line != last) std::cout << line << '\n' << std::flush;
        last = line;
        std::this_thread::sleep_for(std::chrono::duration<double>(options.poll_s));
      }
      std::cout << "array " << id << " has left the queue\n";
    }
  }
  return ids;
}

std::vector<SlurmTask> slurm_tasks(const std::string& array_job_id) {
  std::vector<SlurmTask> out;
  int status = 0;
  // scontrol knows pending, running and (for MinJobAge) finished tasks; one line each.
  const auto text = capture_command(
      "scontrol -o show job " + shell_quote(array_job_id) + " 2>/dev/null", &status);
  if (status == 0) {
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      auto field = [&](const std::string& key) {
        const auto pos = line.find(" " + key + "=");
        if (pos == std::string::npos) return std::string();
        const auto start = pos + key.size() + 2;
        return line.substr(start, line.find(' ', start) - start);
      };
      const auto task = field("ArrayTaskId");
      out.push_back({array_job_id + "_" + (task.empty() ? "?" : task), field("JobState")});
    }
  }
  if (out.empty()) {
    const auto q = capture_command(
        "squeue -h -j " + shell_quote(array_job_id) + " -o '%i %T' 2>/dev/null", &status);
    std::istringstream lines(q);
    std::string id, state;
    while (lines >> id >> state) out.push_back({id, state});
  }
  return out;
}

std::vector<std::string> recorded_arrays(db::Database& database, int limit) {
  // A schema-1 file has no slurm_arrays table, and a read-only open does not migrate: it
  // recorded no array then.
  {
    db::Statement t(database,
                    "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'slurm_arrays'");
    if (!t.step()) return {};
  }
  db::Statement s(database,
                  "SELECT array_job_id FROM slurm_arrays ORDER BY submitted DESC LIMIT ?1");
  s.bind(1, limit);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.column_text(0));
  return out;
}

}  // namespace shearlab::runner
