#pragma once
#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <string>

namespace shearlab::engine {

// Where a test stands, as progress.json and the terminal show it.
struct ProgressState {
  std::string phase;  // generation | consolidation | shear | cyclic | done
  double gamma = 0;
  double cycle = 0;
  double fraction = 0;  // 0..1 of the whole test (estimated)
  std::string detail;   // e.g. "sigma_z 180.2 kPa"
};

// Rewrites progress.json at most every `interval` (atomically: temporary file + rename) and
// shows the progress on `out`: a one-line bar redrawn in place on a terminal, plain lines
// every `line_interval` otherwise. The ETA comes from the fraction's rate since the start.
class ProgressReporter {
 public:
  ProgressReporter(std::filesystem::path json_path, std::ostream* out, bool terminal,
                   double json_interval_s = 2.0, double line_interval_s = 30.0);
  void update(const ProgressState& s, bool force = false);
  void finish(const ProgressState& s);

 private:
  double eta_s(double fraction) const;
  void write_json(const ProgressState& s, double eta);
  std::filesystem::path json_path_;
  std::ostream* out_;
  bool terminal_;
  double json_interval_s_, line_interval_s_;
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_, last_json_, last_line_;
  double start_fraction_ = -1;
  bool drew_bar_ = false;
};

}  // namespace shearlab::engine
