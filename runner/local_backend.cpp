#include "runner/local_backend.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <thread>

#include "db/database.h"
#include "db/queue.h"
#include "runner/stop_signal.h"

namespace shearlab::runner {
namespace {

std::string totals_line(db::Database& database, const std::optional<std::string>& campaign) {
  std::string s;
  for (const auto& c : db::state_counts(database)) {
    if (campaign && c.campaign != *campaign) continue;
    if (c.total() == c.superseded) continue;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s%s: %d/%d done, %d running, %d pending, %d failed",
                  s.empty() ? "" : " | ", c.campaign.c_str(), c.done, c.total() - c.superseded,
                  c.running, c.pending, c.failed);
    s += buf;
  }
  return s;
}

}  // namespace

WorkerStats run_local(const LocalRunOptions& options) {
  const auto& stop = install_stop_signal_handlers();
  ProgressMode mode = options.progress;
  if (mode == ProgressMode::automatic)
    mode = ::isatty(STDOUT_FILENO) ? ProgressMode::bars : ProgressMode::plain;
  ProgressBoard board(options.workers);
  std::vector<WorkerStats> stats(static_cast<std::size_t>(options.workers));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(options.workers));
  std::atomic<int> running{options.workers};
  std::atomic<bool> abort{false};
  // A worker that throws (database gone, disk full) stops the others too.
  std::atomic<bool> any_stop{false};
  std::vector<std::thread> threads;
  for (int i = 0; i < options.workers; ++i) {
    threads.emplace_back([&, i] {
      WorkerOptions w = options.worker;
      w.index = i;
      if (w.owner.empty()) w.owner = default_owner(i);
      try {
        stats[static_cast<std::size_t>(i)] =
            run_worker(w, any_stop, mode == ProgressMode::none ? nullptr : &board);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        abort.store(true);
      }
      --running;
    });
  }
  std::optional<db::Database> view;
  if (mode == ProgressMode::bars) {
    try {
      view.emplace(options.worker.db_path, db::Database::Mode::read_only);
    } catch (const std::exception&) {
      // no totals line; the bars still show
    }
  }
  int drawn = 0;
  auto last_draw = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  while (running.load() > 0) {
    if (stop.load() || abort.load()) any_stop.store(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (mode == ProgressMode::plain) {
      for (const auto& l : board.take_lines()) std::cout << l << '\n' << std::flush;
    } else if (mode == ProgressMode::bars &&
               std::chrono::steady_clock::now() - last_draw > std::chrono::milliseconds(300)) {
      last_draw = std::chrono::steady_clock::now();
      std::string frame;
      if (drawn > 0)
        frame += "\033[" + std::to_string(drawn) + "F\033[J";  // back over the last bars
      for (const auto& l : board.take_lines()) frame += l + "\n";
      drawn = 0;
      const double now = db::unix_now();
      for (const auto& p : board.snapshot()) {
        if (!p.busy) continue;
        frame += "  " + render_bar(p, 24, now) + "\n";
        ++drawn;
      }
      try {
        if (view) {
          frame += totals_line(*view, options.worker.campaign) + "\n";
          ++drawn;
        }
      } catch (const std::exception&) {
        // busy database: draw the totals next time
      }
      std::cout << frame << std::flush;
    }
  }
  for (auto& t : threads) t.join();
  if (mode != ProgressMode::none) {
    for (const auto& l : board.take_lines()) std::cout << l << '\n';
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  WorkerStats total;
  for (const auto& s : stats) {
    total.done += s.done;
    total.failed += s.failed;
    total.retried += s.retried;
    total.lost += s.lost;
    total.released += s.released;
  }
  return total;
}

}  // namespace shearlab::runner
