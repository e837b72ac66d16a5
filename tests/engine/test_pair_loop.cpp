// The pair loop hands each run of particles over (RangeDone) as soon as their sums are
// complete, on one thread and on two where one thread takes the other's chunks:
// compute_pair_forces, forces.h.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <utility>
#include <thread>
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

// Two threads, the second part's thread done early and taking chunks from the end of the
// first part (GatheredSums::open_chunks): what each block held when it was handed over
// (from either thread, once), and the energies.
struct SharedHandover {
  const Particles* particles = nullptr;
  std::vector<std::atomic<int>> times;
  std::vector<Vec3> force, torque;

  explicit SharedHandover(const Particles& p) : particles(&p), times(p.size()), force(p.size()), torque(p.size()) {}
  static void call(void* context, std::size_t begin, std::size_t end) {
    SharedHandover& h = *static_cast<SharedHandover*>(context);
    for (std::size_t i = begin; i < end; ++i) {
      h.times[i].fetch_add(1, std::memory_order_relaxed);
      h.force[i] = h.particles->force[i];
      h.torque[i] = h.particles->torque[i];
    }
  }
};

bool same_energies(const EnergyIncrement& a, const EnergyIncrement& b) {
  return std::memcmp(&a, &b, sizeof(EnergyIncrement)) == 0;
}

TEST(PairLoop, chunks_taken_from_a_part_held_up_give_the_one_thread_sums_each_block_handed_over_once) {
  Simulation sim = test::dense_periodic_packing(3000, 0.6, 1, 7, /*layered=*/true);
  test::start_simple_shear(sim, 10.0);
  sim.step(50);
  const Particles start = sim.particles();
  PeriodicCell cell = sim.cell();
  NeighborList list;
  list.set_threads(2);
  Particles p = start;
  list.build(p, cell, {}, sim.settings().skin);
  const PairList pairs_at_start = list.pairs();
  const std::size_t n = p.size();
  std::vector<EnergyIncrement> chunks;
  Particles reference = start;
  PairList reference_pairs = pairs_at_start;
  const EnergyIncrement e1 = compute_pair_forces(reference, cell, sim.settings().contact, sim.timestep(),
                                                 reference_pairs, list.gathered_sums(), chunks, 1, false);
  // Most of the pairs to part 0 (as if part 1's thread had been slow twice): part 1's
  // thread ends early and takes part 0's chunks from its end while part 0's thread works.
  GatheredSums& g = list.gathered_sums();
  for (int r = 0; r < 2; ++r) {
    g.pair_seconds = {1.0, 30.0};
    g.rebalance(pairs_at_start);
  }
  ASSERT_GT(g.pair_cut[1], 4 * pairs_at_start.size() / 5);
  std::size_t runs_taken = 0;
  for (int run = 0; run < 20; ++run) {
    const std::uint64_t taken_before = g.phase_clock[0].chunks_taken + g.phase_clock[1].chunks_taken;
    Particles q = start;
    PairList pairs = pairs_at_start;
    SharedHandover h(q);
    const EnergyIncrement e2 = compute_pair_forces(q, cell, sim.settings().contact, sim.timestep(), pairs, g,
                                                   chunks, 2, false, {&SharedHandover::call, &h});
    const bool taken = g.phase_clock[0].chunks_taken + g.phase_clock[1].chunks_taken > taken_before;
    runs_taken += taken;
    EXPECT_TRUE(same_energies(e1, e2)) << "run " << run;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(h.times[i].load(), 1) << "particle " << i << ", run " << run;
      ASSERT_TRUE(same_bits(h.force[i], reference.force[i])) << "particle " << i << ", run " << run;
      ASSERT_TRUE(same_bits(h.torque[i], reference.torque[i])) << "particle " << i << ", run " << run;
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      ASSERT_EQ(pairs.state[k], reference_pairs.state[k]) << "pair " << k << ", run " << run;
      ASSERT_TRUE(same_bits(pairs.history[k].shear_force, reference_pairs.history[k].shear_force)) << "pair " << k;
      ASSERT_TRUE(same_bits(pairs.history[k].rolling_moment, reference_pairs.history[k].rolling_moment))
          << "pair " << k;
    }
    // A part's own thread stopped short of its end exactly when chunks were taken.
    EXPECT_EQ(g.left_from(0) < g.pair_cut[1] || g.left_from(1) < g.pair_cut[2], taken) << "run " << run;
  }
  // A test of taken chunks, not only of one thread doing it all (with one core the two
  // threads take turns, and the second may start only once the first is done).
  if (std::thread::hardware_concurrency() > 1) {
    EXPECT_GT(runs_taken, 0u);
  }
}

}  // namespace
}  // namespace shearlab::engine
