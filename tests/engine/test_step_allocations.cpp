// The stepping loop allocates nothing (the project's standard): every heap allocation of
// this test binary is counted, and a stretch of steps between two neighbour rebuilds,
// long enough for the threaded run to re-cut its work twice (every 100 steps), must make
// none, on one thread and on two.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/engine/dense_packing.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace shearlab::engine;

namespace {

void expect_steps_allocate_nothing(int threads) {
  Simulation sim = test::dense_periodic_packing(1000, 0.6, threads);
  test::start_simple_shear(sim, 1.0);  // slow: no rebuild in the stretch below
  sim.step(10);                          // the first build, the thread team, the scratch
  const std::uint64_t builds = sim.neighbor_builds();
  const long before = g_allocations.load();
  sim.step(250);
  const long made = g_allocations.load() - before;
  ASSERT_EQ(sim.neighbor_builds(), builds) << "a rebuild in the stretch: the test would not test the step alone";
  EXPECT_EQ(made, 0) << threads << " thread(s)";
}

}  // namespace

TEST(Step, allocates_nothing_on_one_thread) { expect_steps_allocate_nothing(1); }

TEST(Step, allocates_nothing_on_two_threads_while_the_work_is_re_cut) { expect_steps_allocate_nothing(2); }
