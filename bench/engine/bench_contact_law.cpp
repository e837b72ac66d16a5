// The contact law alone (engine/contact/law.h) over a flat array of contacts, as the
// force loop calls it. Baseline in the same run: the normal force alone, so the cost of
// the shear and rolling parts reads as a ratio. The whole-engine figure is `shearlab bench`.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "engine/contact/law.h"

namespace {

using shearlab::engine::Vec3;
namespace contact = shearlab::engine::contact;

struct Workload {
  std::vector<contact::Kinematics> kinematics;
  std::vector<contact::History> history;
};

// Dense-packing-like contacts: overlaps of 1e-6 to 1e-5 m, sliding speeds of mm/s.
Workload make_workload(std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Workload w;
  for (std::size_t i = 0; i < n; ++i) {
    contact::Kinematics k;
    k.normal = Vec3(u(rng), u(rng), u(rng)).normalized();
    k.overlap = 1e-6 + 9e-6 * (0.5 + 0.5 * u(rng));
    k.relative_velocity = 1e-3 * Vec3(u(rng), u(rng), u(rng));
    k.relative_spin = Vec3(u(rng), u(rng), u(rng));
    k.dt = 3.3e-7;
    w.kinematics.push_back(k);
    contact::History h;
    h.shear_force = Vec3(u(rng), u(rng), u(rng));
    h.shear_force -= h.shear_force.dot(k.normal) * k.normal;
    w.history.push_back(h);
  }
  return w;
}

contact::Params workload_params(bool rolling) {
  contact::Params p;  // the shared benchmark workload's constants
  p.kn = 5e5;
  p.ks = 2.5e5;
  p.friction = 0.5;
  p.normal_damping = 0.05;
  if (rolling) {
    const double r_bar = 0.375e-3;
    p.kr = p.ks * r_bar * r_bar;
    p.rolling_limit_per_fn = 0.1 * r_bar;
  }
  return p;
}

void BM_NormalForceOnly(benchmark::State& state) {
  const auto w = make_workload(4096);
  const auto p = workload_params(false);
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& k : w.kinematics) sum += contact::normal_force(p, k).force;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.kinematics.size()));
}

void BM_ContactLaw(benchmark::State& state) {
  auto w = make_workload(4096);
  const auto p = workload_params(state.range(0) != 0);
  for (auto _ : state) {
    for (std::size_t i = 0; i < w.kinematics.size(); ++i) {
      const auto o = contact::evaluate(p, w.kinematics[i], w.history[i]);
      w.history[i] = o.history;
      benchmark::DoNotOptimize(o.force);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.kinematics.size()));
}

}  // namespace

BENCHMARK(BM_NormalForceOnly);
BENCHMARK(BM_ContactLaw)->Arg(0)->Arg(1)->ArgName("rolling");
BENCHMARK_MAIN();
