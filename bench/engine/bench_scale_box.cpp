// What one rescaling of the periodic box (Simulation::scale_box, called every 10 steps by
// the periodic vertical servo) costs against one step: a dense periodic packing, 2,000
// steps timed, then 200 rescalings. Prints both and their ratio (docs/performance.md).
//   build/bench/engine/bench_scale_box [particles]   (pin it: taskset -c 0 ...)
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "tests/engine/dense_packing.h"

using namespace shearlab::engine;

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 4000;
  Simulation sim = test::dense_periodic_packing(n, 0.62, 1);
  sim.step(200);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  sim.step(2000);
  const auto t1 = clock::now();
  for (int k = 0; k < 200; ++k) sim.scale_box(2, 1.0 - 1e-7);
  const auto t2 = clock::now();
  const double step = std::chrono::duration<double>(t1 - t0).count() / 2000;
  const double rescale = std::chrono::duration<double>(t2 - t1).count() / 200;
  std::printf("%zu particles: step %.3g s, scale_box %.3g s, ratio %.3f (one call per 10 steps: %.1f %%)\n", n, step,
              rescale, rescale / step, 10 * rescale / step);
}
