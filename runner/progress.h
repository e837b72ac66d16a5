#pragma once
// What the workers are doing, for the progress display: one slot per worker, written by
// the worker thread, read by the display.
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shearlab::runner {

struct JobProgress {
  bool busy = false;
  std::string test_id;
  std::string job_hash;
  int attempt = 0;
  std::string phase = "starting";  // progress.json: consolidation | shear | cyclic | done
  std::optional<double> gamma, cycle, fraction, eta_s;
  double started_unix = 0;
};

// Reads a job's progress.json into `p`; leaves `p` as it was if the file is missing or
// half written.
void read_progress_file(const std::string& out_dir, JobProgress& p);

class ProgressBoard {
 public:
  explicit ProgressBoard(int workers) : slots_(static_cast<std::size_t>(workers)) {}
  void set(int worker, const JobProgress& p);
  void clear(int worker);
  std::vector<JobProgress> snapshot() const;

  // One line a plain (non-terminal) log gets: "[worker 2] done DEM-SS-D-100 (12.3 s)".
  void line(const std::string& text);
  std::vector<std::string> take_lines();

 private:
  mutable std::mutex mutex_;
  std::vector<JobProgress> slots_;
  std::vector<std::string> lines_;
};

// Renders one bar: "DEM-SS-D-100   shear   [#######.....]  45%  gamma 0.112  ETA 1m20s".
std::string render_bar(const JobProgress& p, int width, double now);

}  // namespace shearlab::runner
