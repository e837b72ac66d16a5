#pragma once
// One job = one child process, so that a crash takes down that job only.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace shearlab::runner {

struct ExitStatus {
  int code = -1;   // exit code if it exited
  int signal = 0;  // the signal if it was killed
  bool exited() const { return signal == 0; }
  std::string text() const;
};

// A running child. It is put in its own process group (a terminal's ^C reaches the
// worker, which then stops the child cleanly) and dies with its worker
// (PR_SET_PDEATHSIG), so a SIGKILLed worker leaves no job behind writing files.
class ChildProcess {
 public:
  // Starts argv[0] with stdout and stderr appended to `log_file`, in `work_dir`.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log_file,
               const std::filesystem::path& work_dir);
  ~ChildProcess();  // kills a child that is still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  // The exit status once it has ended; nullopt while it runs.
  std::optional<ExitStatus> poll();
  // Waits up to `seconds` for the end (woken at once by it, through a pidfd).
  std::optional<ExitStatus> wait_for(double seconds);
  // SIGTERM, then SIGKILL after `grace_s`; waits for the end.
  ExitStatus stop(double grace_s);

 private:
  pid_t pid_ = -1;
  int pidfd_ = -1;  // -1 where the kernel has no pidfd_open: wait_for then naps
  std::optional<ExitStatus> status_;
};

// Path of the running executable (/proc/self/exe), for the default job command.
std::filesystem::path current_executable();

// Builds a job's argv from a command template: {spec} and {out} are replaced; without
// them, "<spec> --out <out>" is appended (the `shearlab sim` convention).
std::vector<std::string> job_argv(const std::vector<std::string>& command, const std::string& spec,
                                  const std::string& out);

// Splits a command line on spaces, honouring single and double quotes.
std::vector<std::string> split_command(const std::string& line);

}  // namespace shearlab::runner
