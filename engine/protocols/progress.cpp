#include "engine/protocols/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <ostream>

namespace shearlab::engine {

ProgressReporter::ProgressReporter(std::filesystem::path json_path, std::ostream* out,
                                   bool terminal, double json_interval_s, double line_interval_s)
    : json_path_(std::move(json_path)),
      out_(out),
      terminal_(terminal),
      json_interval_s_(json_interval_s),
      line_interval_s_(line_interval_s),
      start_(Clock::now()),
      last_json_(start_ - std::chrono::hours(1)),
      last_line_(start_ - std::chrono::hours(1)) {}

double ProgressReporter::eta_s(double fraction) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double done = fraction - start_fraction_;
  if (done <= 1e-6 || elapsed <= 0) return -1;
  return elapsed * (1.0 - fraction) / done;
}

namespace {
std::string format_eta(double s) {
  if (s < 0) return "--";
  char b[32];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}
// JSON has no NaN/Inf: those become null.
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
}  // namespace

void ProgressReporter::write_json(const ProgressState& s, double eta) {
  const auto partial = std::filesystem::path(json_path_.string() + ".partial");
  {
    std::ofstream f(partial);
    if (!f) return;  // progress is advisory: a full disk must not stop the test
    f << "{\"phase\": \"" << s.phase << "\", \"gamma\": " << number(s.gamma)
      << ", \"cycle\": " << number(s.cycle) << ", \"fraction\": " << number(s.fraction)
      << ", \"eta_s\": " << (eta < 0 ? std::string("null") : number(eta))
      << ", \"updated_unix\": " << static_cast<long long>(std::time(nullptr)) << "}\n";
  }
  std::error_code ec;
  std::filesystem::rename(partial, json_path_, ec);
}

void ProgressReporter::update(const ProgressState& s, bool force) {
  const auto now = Clock::now();
  if (start_fraction_ < 0) start_fraction_ = s.fraction;
  const double eta = eta_s(s.fraction);
  if (force || std::chrono::duration<double>(now - last_json_).count() >= json_interval_s_) {
    write_json(s, eta);
    last_json_ = now;
  }
  if (!out_) return;
  const double since_line = std::chrono::duration<double>(now - last_line_).count();
  if (terminal_ ? since_line < 0.25 && !force : since_line < line_interval_s_ && !force) return;
  last_line_ = now;
  char head[160];
  std::snprintf(head, sizeof head, "%-13s gamma %7.4f  cycle %6.2f  %5.1f%%  ETA %s",
                s.phase.c_str(), s.gamma, s.cycle, 100.0 * s.fraction, format_eta(eta).c_str());
  if (terminal_) {
    constexpr int width = 24;
    const int filled = static_cast<int>(std::clamp(s.fraction, 0.0, 1.0) * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    *out_ << "\r[" << bar << "] " << head << "  " << s.detail << "\033[K" << std::flush;
    drew_bar_ = true;
  } else {
    *out_ << head << "  " << s.detail << "\n" << std::flush;
  }
}

void ProgressReporter::finish(const ProgressState& s) {
  update(s, true);
  if (out_ && terminal_ && drew_bar_) *out_ << "\n" << std::flush;
}

}  // namespace shearlab::engine
