// How fast each core streams through a buffer its own caches can hold, one core at a time
// (pinned), so that a paired benchmark can say in which rounds the cores were alike.
//
// On a shared host a core's caches can be taken by a neighbour: on one two-core machine
// the same 1 MiB stream ran at 50 GB/s on one core and 18 GB/s on the other, for seconds
// at a time and on either core in turn, while a pure arithmetic loop ran alike on both.
// Two threads then run at the pace of the slower core, one thread at whichever it gets:
// bench/engine/thread_ratio.sh runs this before and after each round (docs/performance.md).
//
// It also times a cache line handed back and forth between the first core and each other
// one: the threaded step hands over lines at every cut and at the barrier, and on the same
// machine two threads ran 1.76 times one in some rounds and 1.35 times in others, with
// the streams alike on both cores and a round trip of 415-495 ns in the slow ones.
//
// Usage: core_probe [KIB [MILLISECONDS]]   (default 1024 KiB, 40 ms per core)
// Prints one line: "cpu0 GBPS cpu1 GBPS ... roundtrip0-1 NS ... slowest/fastest RATIO"
// (the ratio of the streams, last, for scripts).
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

// GB/s of a read-modify-write stream over `buffer` for about `ms` milliseconds.
double stream_rate(std::vector<double>& buffer, double ms) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  std::size_t passes = 0;
  double elapsed = 0.0;
  do {
    for (double& x : buffer) x = x * 0.999 + 1.0;
    ++passes;
    elapsed = std::chrono::duration<double, std::milli>(clock::now() - start).count();
  } while (elapsed < ms);
  // Read and written: two bytes moved per byte of the buffer and pass.
  return 2.0 * static_cast<double>(buffer.size() * sizeof(double) * passes) / (elapsed * 1e-3) / 1e9;
}

void pin(std::thread::native_handle_type t, int cpu) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  pthread_setaffinity_np(t, sizeof one, &one);
}

// Nanoseconds for one round trip of a cache line between cores a and b.
double round_trip_ns(int a, int b) {
  alignas(64) static std::atomic<long> turn{0};
  constexpr long kTrips = 100000;
  turn.store(0);
  std::thread other([] {
    for (long i = 0; i < kTrips; ++i) {
      while (turn.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      turn.store(2 * i + 2, std::memory_order_release);
    }
  });
  pin(other.native_handle(), b);
  pin(pthread_self(), a);
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < kTrips; ++i) {
    turn.store(2 * i + 1, std::memory_order_release);
    while (turn.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  other.join();
  return ns / kTrips;
}

}  // namespace

int main(int argc, char** argv) {
  const long kib = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 1024;
  const double ms = argc > 2 ? std::strtod(argv[2], nullptr) : 40.0;
  if (kib < 4 || kib > (1L << 22) || !(ms > 0.0 && ms <= 10000.0)) {
    std::fprintf(stderr, "core_probe: KIB must be in [4, 4194304] and MILLISECONDS in (0, 10000]\n");
    return 2;
  }
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
    std::perror("core_probe: sched_getaffinity");
    return 1;
  }
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &allowed)) cpus.push_back(cpu);
  std::vector<double> buffer(static_cast<std::size_t>(kib) * 1024 / sizeof(double), 1.0);
  std::string line;
  double slowest = 0.0, fastest = 0.0;
  char item[64];
  for (const int cpu : cpus) {
    pin(pthread_self(), cpu);
    stream_rate(buffer, ms / 4);  // into this core's caches first
    const double rate = stream_rate(buffer, ms);
    slowest = fastest == 0.0 ? rate : std::min(slowest, rate);
    fastest = std::max(fastest, rate);
    std::snprintf(item, sizeof item, "cpu%d %.1f ", cpu, rate);
    line += item;
  }
  for (std::size_t k = 1; k < cpus.size(); ++k) {
    std::snprintf(item, sizeof item, "roundtrip%d-%d %.0f ", cpus[0], cpus[k], round_trip_ns(cpus[0], cpus[k]));
    line += item;
  }
  sched_setaffinity(0, sizeof allowed, &allowed);
  std::printf("%sslowest/fastest %.3f\n", line.c_str(), fastest > 0.0 ? slowest / fastest : 0.0);
  return 0;
}
