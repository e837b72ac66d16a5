#include "runner/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <utility>

namespace shearlab::runner {

void read_progress_file(const std::string& out_dir, JobProgress& p) {
  std::ifstream in(out_dir + "/progress.json");
  if (!in) return;
  try {
    const auto j = nlohmann::json::parse(in);
    auto num = [&](const char* key) -> std::optional<double> {
      if (j.contains(key) && j[key].is_number()) return j[key].get<double>();
      return std::nullopt;
    };
    if (j.contains("phase") && j["phase"].is_string()) p.phase = j["phase"].get<std::string>();
    p.gamma = num("gamma");
    p.cycle = num("cycle");
    p.fraction = num("fraction");
    p.eta_s = num("eta_s");
  } catch (const nlohmann::json::exception&) {
    // rewritten while we read it: keep the last good values
  }
}

void ProgressBoard::set(int worker, const JobProgress& p) {
  std::lock_guard lock(mutex_);
  slots_.at(static_cast<std::size_t>(worker)) = p;
}

void ProgressBoard::clear(int worker) {
  std::lock_guard lock(mutex_);
  slots_.at(static_cast<std::size_t>(worker)) = JobProgress{};
}

std::vector<JobProgress> ProgressBoard::snapshot() const {
  std::lock_guard lock(mutex_);
  return slots_;
}

void ProgressBoard::line(const std::string& text) {
  std::lock_guard lock(mutex_);
  lines_.push_back(text);
}

std::vector<std::string> ProgressBoard::take_lines() {
  std::lock_guard lock(mutex_);
  return std::exchange(lines_, {});
}

namespace {
std::string duration_text(double s) {
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  }
  return buf;
}
}  // namespace

std::string render_bar(const JobProgress& p, int width, double now) {
  const double f = std::clamp(p.fraction.value_or(0.0), 0.0, 1.0);
  const int filled = static_cast<int>(std::round(f * width));
  std::string bar(static_cast<std::size_t>(width) + 2, '.');
  bar.front() = '[';
  bar.back() = ']';
  for (int i = 0; i < filled; ++i) bar[static_cast<std::size_t>(i) + 1] = '#';
  char head[160];
  std::snprintf(head, sizeof head, "%-22.22s %-13.13s %s %3.0f%%", p.test_id.c_str(),
                p.phase.c_str(), bar.c_str(), 100 * f);
  std::string s = head;
  char tail[96];
  if (p.cycle && p.phase == "cyclic") {
    std::snprintf(tail, sizeof tail, "  cycle %.1f", *p.cycle);
    s += tail;
  } else if (p.gamma) {
    std::snprintf(tail, sizeof tail, "  gamma %.4f", *p.gamma);
    s += tail;
  }
  s += "  ETA " + (p.eta_s ? duration_text(*p.eta_s) : std::string("?"));
  s += "  (" + duration_text(now - p.started_unix) + ")";
  return s;
}

}  // namespace shearlab::runner
