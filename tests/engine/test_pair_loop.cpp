// The one-thread pair loop hands each run of particles over (RangeDone) as soon as their
// sums are complete: compute_pair_forces, forces.h.
#include <gtest/gtest.h>

#include <cstring>
#include <utility>
#include <vector>

#include "dense_packing.h"
#include "engine/forces.h"
#include "engine/neighbors.h"

namespace shearlab::engine {
namespace {

// What each particle's sums were when its run was handed over.
struct Handover {
  const Particles* particles = nullptr;
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::vector<Vec3> force, torque;

  static void call(void* context, std::size_t begin, std::size_t end) {
    Handover& h = *static_cast<Handover*>(context);
    h.runs.emplace_back(begin, end);
    for (std::size_t i = begin; i < end; ++i) {
      h.force[i] = h.particles->force[i];
      h.torque[i] = h.particles->torque[i];
    }
  }
};

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

TEST(PairLoop, one_thread_hands_over_each_block_once_its_sums_are_complete) {
  // Sheared for a while, so that pairs touch, slide and carry history.
  Simulation sim = test::dense_periodic_packing(2000, 0.6, 1);
  test::start_simple_shear(sim, 10.0);
  sim.step(50);
  Particles p = sim.particles();
  PeriodicCell cell = sim.cell();
  NeighborList list;
  list.set_threads(1);
  list.build(p, cell, {}, sim.settings().skin);
  const std::size_t n = p.size();
  std::vector<EnergyIncrement> chunks;
  // The sums at the end of the loop, from the same inputs.
  Particles reference = p;
  PairList pairs = list.pairs();
  compute_pair_forces(reference, cell, sim.settings().contact, sim.timestep(), pairs, list.gathered_sums(), chunks, 1,
                      false);

  Handover h;
  h.particles = &p;
  h.force.assign(n, Vec3::Constant(-1.0));
  h.torque.assign(n, Vec3::Constant(-1.0));
  compute_pair_forces(p, cell, sim.settings().contact, sim.timestep(), list.pairs(), list.gathered_sums(), chunks, 1,
                      false, {&Handover::call, &h});
  // Runs of whole blocks, in order, each particle once, while the loop goes on.
  ASSERT_GT(h.runs.size(), 3u);
  std::size_t at = 0;
  for (const auto& [begin, end] : h.runs) {
    EXPECT_EQ(begin, at);
    EXPECT_GT(end, begin);
    if (end != n) {
      EXPECT_EQ(end % kParticleBlock, 0u) << end;
    }
    at = end;
  }
  EXPECT_EQ(at, n);
  std::size_t touched = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(same_bits(h.force[i], reference.force[i])) << "particle " << i;
    EXPECT_TRUE(same_bits(h.torque[i], reference.torque[i])) << "particle " << i;
    touched += reference.force[i].squaredNorm() > 0.0 ? 1 : 0;
  }
  EXPECT_GT(touched, n / 2);  // a test of sums, not of zeros
}

}  // namespace
}  // namespace shearlab::engine
