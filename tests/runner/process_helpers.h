#pragma once
// Helpers for tests that run real `shearlab` processes side by side.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace shearlab::test {

// Starts a process (no shell) with extra environment variables; returns its pid.
inline pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env = {},
                   const std::string& log = "/dev/null") {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    if (FILE* f = freopen(log.c_str(), "a", stdout)) (void)f;
    dup2(STDOUT_FILENO, STDERR_FILENO);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Waits for a pid; returns its exit code, or 128 + signal.
inline int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// A campaign of n fixture jobs with ids <prefix>-<seed>; written to `file`.
inline void write_fixture_campaign(const std::filesystem::path& file, const std::string& name,
                                   int n, int max_attempts = 3, const std::string& prefix = "job") {
  nlohmann::json seeds = nlohmann::json::array();
  for (int i = 0; i < n; ++i) seeds.push_back(i);
  nlohmann::json c = {
      {"name", name},
      {"max_attempts", max_attempts},
      {"defaults", {{"specimen", {{"e0", 0.7}}}, {"consolidation", {{"sigma_z0_kPa", 100}}}}},
      {"matrix",
       {{{"id", prefix + "-{seed}"},
         {"test", {{"protocol", "drained_monotonic"}}},
         {"axes", {{"seed", seeds}}}}}}};
  std::ofstream(file) << c.dump(1);
}

inline int count_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  int n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace shearlab::test
