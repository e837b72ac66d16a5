#include "runner/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "core/errors.h"

namespace shearlab::runner {

std::string ExitStatus::text() const {
  if (!exited())
    return std::string("killed by signal ") + std::to_string(signal) + " (" + strsignal(signal) +
           ")";
  return "exit code " + std::to_string(code);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv,
                           const std::filesystem::path& log_file,
                           const std::filesystem::path& work_dir) {
  if (argv.empty()) throw RuntimeError("empty job command");
  // Everything the child needs is prepared before fork: after it, only
  // async-signal-safe calls (the worker has other threads).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) throw RuntimeError("cannot open " + log_file.string() + ": " + std::strerror(errno));
  const pid_t parent = ::getpid();
  const std::string dir = work_dir.string();
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(log);
    throw RuntimeError(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the worker died before prctl took hold
    ::setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    if (std::strchr(args[0], '/')) {
      ::execv(args[0], args.data());
    } else {
      ::execvp(args[0], args.data());
    }
    const char msg[] = "job command could not be started (execv failed)\n";
    [[maybe_unused]] auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(log);
#ifdef SYS_pidfd_open
  pidfd_ = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
#endif
}

std::optional<ExitStatus> ChildProcess::wait_for(double seconds) {
  if (auto s = poll()) return s;
  if (pidfd_ >= 0) {
    pollfd p{pidfd_, POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(seconds * 1000));
    return poll();
  }
  // No pidfd: nap in short steps so that a short job is not waited on for long.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (auto s = poll()) return s;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return poll();
}

ChildProcess::~ChildProcess() {
  if (pidfd_ >= 0) ::close(pidfd_);
  if (pid_ > 0 && !status_) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
}

std::optional<ExitStatus> ChildProcess::poll() {
  if (status_) return status_;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == 0) return std::nullopt;
  if (r < 0) {
    if (errno == EINTR) return std::nullopt;
    throw RuntimeError(std::string("waitpid failed: ") + std::strerror(errno));
  }
  ExitStatus s;
  if (WIFEXITED(st)) {
    s.code = WEXITSTATUS(st);
  } else if (WIFSIGNALED(st)) {
    s.signal = WTERMSIG(st);
  }
  status_ = s;
  return status_;
}

ExitStatus ChildProcess::stop(double grace_s) {
  if (auto s = poll()) return *s;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto s = poll()) return *s;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  for (;;) {
    if (auto s = poll()) return *s;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::filesystem::path current_executable() {
  return std::filesystem::read_symlink("/proc/self/exe");
}

std::vector<std::string> job_argv(const std::vector<std::string>& command, const std::string& spec,
                                  const std::string& out) {
  std::vector<std::string> argv;
  bool placeholders = false;
  for (auto a : command) {
    for (const auto& [key, value] :
         {std::pair{std::string("{spec}"), spec}, std::pair{std::string("{out}"), out}}) {
      for (auto pos = a.find(key); pos != std::string::npos;
           pos = a.find(key, pos + value.size())) {
        a.replace(pos, key.size(), value);
        placeholders = true;
      }
    }
    argv.push_back(a);
  }
  if (!placeholders) {
    argv.push_back(spec);
    argv.push_back("--out");
    argv.push_back(out);
  }
  return argv;
}

std::vector<std::string> split_command(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool have = false;
  char quote = 0;
  for (char c : line) {
    if (quote) {
      if (c == quote) {
        quote = 0;
      } else {
        cur += c;
      }
    } else if (c == '\'' || c == '"') {
      quote = c;
      have = true;
    } else if (c == ' ' || c == '\t') {
      if (have || !cur.empty()) out.push_back(cur);
      cur.clear();
      have = false;
    } else {
      cur += c;
    }
  }
  if (have || !cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace shearlab::runner
