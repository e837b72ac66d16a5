// How threaded runs share the pair loop (engine/gathered_sums.h) and that the sharing
// changes no bit: forces, torques and every energy sum are those of one thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <set>

#include "engine/gathered_sums.h"
#include "engine/neighbors.h"
#include "tests/engine/dense_packing.h"
#include "tests/engine/identical_states.h"

namespace shearlab::engine {
namespace {

// A list of pairs over n particles: i with i+1 .. i+span (wrapping off the end dropped),
// all touching.
PairList chain(std::size_t n, std::size_t span) {
  PairList l;
  l.first_offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j <= i + span && j < n; ++j) {
      l.first.push_back(static_cast<std::uint32_t>(i));
      l.second.push_back(static_cast<std::uint32_t>(j));
    }
    l.first_offset[i + 1] = static_cast<std::uint32_t>(l.first.size());
  }
  l.state.assign(l.first.size(), kTouching);
  return l;
}

// The same with the chain closed into a ring (i with i+1 .. i+span modulo n): the pairs
// that close it have a low first body and a high second one, as across a periodic
// boundary in a spatially sorted list.
PairList ring(std::size_t n, std::size_t span) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bodies;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = 1; d <= span; ++d) {
      const auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + d) % n);
      bodies.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(bodies.begin(), bodies.end());
  PairList l;
  l.first_offset.assign(n + 1, 0);
  for (const auto& [i, j] : bodies) {
    l.first.push_back(i);
    l.second.push_back(j);
    ++l.first_offset[i + 1];
  }
  for (std::size_t i = 0; i < n; ++i) l.first_offset[i + 1] += l.first_offset[i];
  l.state.assign(l.first.size(), kTouching);
  return l;
}

// Not a whole number of blocks, so that the last block is short.
constexpr std::size_t kChainParticles = 40 * kParticleBlock + 17;

// The sums of `l` cut for `threads` threads, which must give as many parts.
GatheredSums cut(const PairList& l, std::size_t n, int threads) {
  GatheredSums g;
  build_gathered_sums(n, l, threads, g);
  EXPECT_EQ(g.parts(), static_cast<std::size_t>(threads));
  return g;
}

void expect_cuts_whole_and_complete(const GatheredSums& g, std::size_t n, std::size_t m) {
  ASSERT_GE(g.parts(), 2u);
  ASSERT_EQ(g.particle_cut.size(), g.pair_cut.size());
  EXPECT_EQ(g.pair_cut.front(), 0u);
  EXPECT_EQ(g.pair_cut.back(), m);
  EXPECT_EQ(g.particle_cut.front(), 0u);
  EXPECT_EQ(g.particle_cut.back(), n);
  for (std::size_t p = 0; p + 1 < g.pair_cut.size(); ++p) {
    EXPECT_LE(g.pair_cut[p], g.pair_cut[p + 1]);
    EXPECT_LE(g.particle_cut[p], g.particle_cut[p + 1]);
    EXPECT_EQ(g.pair_cut[p] % kPairChunk, 0u) << p;  // energy chunks are never split
    EXPECT_EQ(g.particle_cut[p] % kParticleBlock, 0u) << p;
  }
}

}  // namespace

TEST(GatheredSums, cuts_are_whole_chunks_and_blocks_and_cover_everything) {
  const std::size_t n = kChainParticles;
  const PairList l = chain(n, 12);
  const GatheredSums g = cut(l, n, 4);
  expect_cuts_whole_and_complete(g, n, l.size());
  EXPECT_EQ(g.torques.size(), 2 * l.size());
}

TEST(GatheredSums, each_particle_lists_its_pairs_as_second_body_in_ascending_order) {
  const std::size_t n = 5 * kParticleBlock;
  const PairList l = chain(n, 7);
  GatheredSums g;
  build_gathered_sums(n, l, 2, g);
  ASSERT_EQ(g.by_second_offset.size(), n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> expected;
    for (std::uint32_t k = 0; k < l.size(); ++k)
      if (l.second[k] == i) expected.push_back(k);
    const std::vector<std::uint32_t> got(g.by_second.begin() + g.by_second_offset[i],
                                         g.by_second.begin() + g.by_second_offset[i + 1]);
    ASSERT_EQ(got, expected) << "particle " << i;
  }
}

TEST(GatheredSums, the_pair_cut_weighs_a_touching_pair_above_one_apart) {
  // The same pairs per particle everywhere, touching in the first half and apart in the
  // second: a pair found apart is screened only now and then (contacts.h), so the first
  // half holds most of the work (1 against 0.2 a pair: even at 0.3 m; a cut by pair count
  // would be at m / 2).
  const std::size_t n = 64 * kParticleBlock;
  PairList l = chain(n, 8);
  for (std::size_t k = 0; k < l.size(); ++k) l.state[k] = l.first[k] < n / 2 ? kTouching : 0;
  GatheredSums g;
  build_gathered_sums(n, l, 2, g);
  ASSERT_EQ(g.parts(), 2u);
  EXPECT_GT(g.pair_cut[1], l.size() / 4);
  EXPECT_LT(g.pair_cut[1], 3 * l.size() / 8);
}

TEST(GatheredSums, rebalancing_moves_work_away_from_the_slower_part) {
  const std::size_t n = 64 * kParticleBlock;
  const PairList l = chain(n, 8);
  GatheredSums g;
  build_gathered_sums(n, l, 2, g);
  const std::uint32_t pairs_before = g.pair_cut[1], particles_before = g.particle_cut[1];
  // Part 0 took three times as long on its pairs, part 1 twice as long on its particles.
  // With the time spread evenly within a part, half of the pairs' time (2 of 4) is 2/3 of
  // the way into part 0's pairs, and half of the particles' time (1.5 of 3) a quarter of
  // the way into part 1's particles.
  g.pair_seconds = {3.0, 1.0};
  g.particle_seconds = {1.0, 2.0};
  g.steps_timed = 100;
  g.rebalance(l);
  expect_cuts_whole_and_complete(g, n, l.size());
  EXPECT_NEAR(g.pair_cut[1], 2.0 / 3.0 * pairs_before, kPairChunk);
  EXPECT_NEAR(g.particle_cut[1], particles_before + 0.25 * (n - particles_before), kParticleBlock);
  EXPECT_EQ(g.pair_seconds, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(g.steps_timed, 0u);
}

namespace {

// A particle is owned by the part of its lowest pair (by its range's part if it has none)
// and shared exactly when it has pairs in another part too; each part zeroes exactly the
// particles it owns; the ranges tile the particles, each starting at the first body of its
// part's first pair.
void expect_owners(const GatheredSums& g, const PairList& l, std::size_t n) {
  ASSERT_EQ(g.owner.size(), n);
  ASSERT_EQ(g.shared.size(), n);
  ASSERT_EQ(g.zero_cut.size(), g.pair_cut.size());
  EXPECT_EQ(g.zero_cut.front(), 0u);
  EXPECT_EQ(g.zero_cut.back(), n);
  for (std::size_t p = 1; p + 1 < g.zero_cut.size(); ++p) EXPECT_EQ(g.zero_cut[p], l.first[g.pair_cut[p]]);
  const auto part_of = [&](const std::vector<std::uint32_t>& cut, std::size_t x) {
    std::size_t p = 0;
    while (!(x < cut[p + 1])) ++p;
    return p;
  };
  std::vector<int> zeroed(n, -1);  // the part that zeroes each particle
  for (std::size_t p = 0; p + 1 < g.zero_cut.size(); ++p) {
    for (std::size_t i = g.zero_cut[p]; i < g.zero_cut[p + 1]; ++i)
      if (g.owner[i] == p) zeroed[i] = static_cast<int>(p);
    for (std::size_t e = g.zero_extra_offset[p]; e < g.zero_extra_offset[p + 1]; ++e) {
      const std::uint32_t i = g.zero_extra[e];
      EXPECT_FALSE(g.zero_cut[p] <= i && i < g.zero_cut[p + 1]) << "particle " << i;
      EXPECT_EQ(zeroed[i], -1) << "particle " << i;
      zeroed[i] = static_cast<int>(p);
    }
  }
  std::size_t whole = 0, shared = 0, from_before = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t lowest = l.size(), highest = 0;
    for (std::size_t k = 0; k < l.size(); ++k) {
      if (l.first[k] != i && l.second[k] != i) continue;
      lowest = std::min(lowest, k);
      highest = std::max(highest, k);
    }
    const std::size_t owner = lowest < l.size() ? part_of(g.pair_cut, lowest) : part_of(g.zero_cut, i);
    const bool is_shared = lowest < l.size() && part_of(g.pair_cut, highest) != owner;
    ASSERT_EQ(g.owner[i], owner) << "particle " << i;
    ASSERT_EQ(g.shared[i] != 0, is_shared) << "particle " << i;
    ASSERT_EQ(zeroed[i], static_cast<int>(owner)) << "particle " << i;
    whole += !is_shared;
    shared += is_shared;
    from_before += owner != part_of(g.zero_cut, i);
  }
  // A shared particle is continued by the later of exactly two parts when its last pair
  // in its owner lies at least half a run before its first in the other (each chunk waiting
  // for one earlier part); the chunk of its first pair there waits for the owner's thread
  // to pass its last, and no other thread takes that pair from the owner.
  const std::size_t parts = g.parts();
  const auto at = [&](std::size_t p, std::size_t k) {
    return static_cast<double>(k - g.pair_cut[p]) / static_cast<double>(g.pair_cut[p + 1] - g.pair_cut[p]);
  };
  std::vector<std::uint8_t> wait_part(g.wait_part.size(), kNotContinued);
  std::vector<std::uint32_t> wait_pairs(g.wait_part.size(), 0), steal_floor(parts, 0);
  ASSERT_EQ(g.continued.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> parts_met;
    std::size_t last_in_owner = 0, first_in_later = 0;
    for (std::size_t k = 0; k < l.size(); ++k) {
      if (l.first[k] != i && l.second[k] != i) continue;
      const std::size_t p = part_of(g.pair_cut, k);
      if (std::find(parts_met.begin(), parts_met.end(), p) == parts_met.end()) {
        parts_met.push_back(p);
        if (parts_met.size() == 2) first_in_later = k;
      }
      if (p == g.owner[i]) last_in_owner = k;
    }
    const std::size_t c = first_in_later / kPairChunk;
    const bool lead =
        parts_met.size() == 2 && at(parts_met[1], first_in_later) - at(parts_met[0], last_in_owner) >= 0.5;
    const bool continued = lead && (wait_part[c] == kNotContinued || wait_part[c] == g.owner[i]);
    ASSERT_EQ(g.continued[i], continued ? parts_met[1] : kNotContinued) << "particle " << i;
    if (!continued) continue;
    wait_part[c] = g.owner[i];
    wait_pairs[c] = std::max<std::uint32_t>(wait_pairs[c], static_cast<std::uint32_t>(last_in_owner + 1));
    const auto floor = static_cast<std::uint32_t>(last_in_owner + 1);
    steal_floor[g.owner[i]] = std::max(steal_floor[g.owner[i]], floor);
  }
  EXPECT_EQ(std::vector<std::uint8_t>(g.wait_part.begin(), g.wait_part.end()), wait_part);
  EXPECT_EQ(std::vector<std::uint32_t>(g.wait_pairs.begin(), g.wait_pairs.end()), wait_pairs);
  EXPECT_EQ(g.steal_floor, steal_floor);
  // A block is its part's when every particle in it is owned whole or continued by it.
  for (std::size_t b = 0; b < g.block_owner.size(); ++b) {
    std::set<std::size_t> completing;
    for (std::size_t i = b * kParticleBlock; i < std::min(n, (b + 1) * kParticleBlock); ++i)
      completing.insert(!g.shared[i] ? g.owner[i] : g.continued[i] != kNotContinued ? g.continued[i] : kShared);
    ASSERT_EQ(g.block_owner[b], completing.size() == 1 ? *completing.begin() : kShared) << "block " << b;
  }
  // A chunk is marked owned exactly when its part owns (or continues) both bodies of each
  // of its pairs.
  ASSERT_EQ(g.chunk_owned.size(), (l.size() + kPairChunk - 1) / kPairChunk);
  std::size_t owned_chunks = 0;
  for (std::size_t k0 = 0; k0 < l.size(); k0 += kPairChunk) {
    const std::size_t p = part_of(g.pair_cut, k0);
    bool all = true;
    for (std::size_t k = k0; k < std::min(l.size(), k0 + kPairChunk); ++k)
      for (const std::uint32_t b : {l.first[k], l.second[k]}) all = all && (g.owner[b] == p || g.continued[b] == p);
    ASSERT_EQ(g.chunk_owned[k0 / kPairChunk] != 0, all) << "chunk " << k0 / kPairChunk;
    owned_chunks += all;
  }
  EXPECT_GT(owned_chunks, 0u);
  EXPECT_LT(owned_chunks, g.chunk_owned.size());  // the chunks at a cut are not
  EXPECT_GT(whole, n / 2);
  EXPECT_GT(shared, 0u);
  EXPECT_GE(from_before, shared);
}

}  // namespace

TEST(GatheredSums, a_part_owns_the_particles_whose_pairs_are_all_its_own) {
  // A chain shares only the particles within its span of a cut, each owned from the part
  // before its range, and none continued (its two parts' pairs lie together at the cut).
  const std::size_t n = kChainParticles;
  const PairList l = chain(n, 12);
  GatheredSums g = cut(l, n, 3);
  expect_owners(g, l, n);
  EXPECT_EQ(std::count(g.continued.begin(), g.continued.end(), kNotContinued), static_cast<std::ptrdiff_t>(n));
  // The owners follow the cuts when they move.
  g.pair_seconds = {3.0, 1.0, 1.0};
  g.particle_seconds = {1.0, 1.0, 1.0};
  const std::uint32_t before = g.pair_cut[1];
  g.rebalance(l);
  ASSERT_LT(g.pair_cut[1], before);
  expect_owners(g, l, n);
}

TEST(GatheredSums, a_rebalance_that_keeps_the_pair_cut_keeps_the_owners) {
  // Even pair times leave the pair cut where it is; uneven particle times still move the
  // particle cut. The owners, shared particles and blocks owned whole stay those of the cut.
  const std::size_t n = kChainParticles;
  const PairList l = chain(n, 12);
  GatheredSums g = cut(l, n, 3);
  const std::vector<std::uint32_t> pair_cut = g.pair_cut, particle_cut = g.particle_cut;
  const auto owner = g.owner;
  const auto shared = g.shared;
  const auto block_owner = g.block_owner;
  g.pair_seconds = {1.0, 1.0, 1.0};
  g.particle_seconds = {3.0, 1.0, 1.0};
  g.steps_timed = 100;
  g.rebalance(l);
  EXPECT_EQ(g.pair_cut, pair_cut);
  EXPECT_LT(g.particle_cut[1], particle_cut[1]);
  EXPECT_EQ(g.owner, owner);
  EXPECT_EQ(g.shared, shared);
  EXPECT_EQ(g.block_owner, block_owner);
  expect_owners(g, l, n);
  EXPECT_EQ(g.particle_seconds, (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(g.steps_timed, 0u);
}

TEST(GatheredSums, the_last_part_continues_the_particles_that_close_a_ring) {
  // The particles at the end of a ring are shared: the pairs that close it come first in
  // part 0's run, their own last in part 1's. Part 1 continues them; those at the cut in the
  // middle stay gathered.
  const std::size_t n = kChainParticles;
  const PairList l = ring(n, 12);
  for (int threads : {2, 3}) {
    GatheredSums g = cut(l, n, threads);
    expect_owners(g, l, n);
    const auto last = static_cast<std::uint8_t>(threads - 1);
    std::size_t continued = 0;
    for (std::size_t i = n - 12; i < n; ++i) continued += g.continued[i] == last;
    EXPECT_EQ(continued, 12u) << threads;  // every particle that the ring's closing pairs reach
    EXPECT_GT(g.steal_floor[0], 0u);
    EXPECT_EQ(g.block_owner.back(), last) << threads;  // the ring's last block: the last part completes it
  }
}

TEST(GatheredSums, one_thread_or_a_single_chunk_gives_no_parts) {
  GatheredSums g;
  build_gathered_sums(4 * kParticleBlock, chain(4 * kParticleBlock, 3), 1, g);
  EXPECT_EQ(g.parts(), 0u);
  build_gathered_sums(kParticleBlock, chain(kParticleBlock, 3), 8, g);  // fewer pairs than a chunk
  EXPECT_EQ(g.parts(), 0u);
}

TEST(GatheredSums, the_phase_clocks_count_every_threaded_step_within_its_time) {
  Simulation sim = test::dense_periodic_packing(1000, 0.58, 2);
  test::start_simple_shear(sim, 10.0);
  sim.step(1);
  const std::vector<GatheredSums::PhaseClock> before = sim.thread_phase_clocks();
  ASSERT_EQ(before.size(), 2u);
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(300);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<GatheredSums::PhaseClock>& after = sim.thread_phase_clocks();
  ASSERT_EQ(after.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(after[t].steps - before[t].steps, 300u) << t;
    const double pairs = after[t].pairs - before[t].pairs;
    const double phases = pairs + (after[t].own_blocks - before[t].own_blocks) +
                          (after[t].wait - before[t].wait) +
                          (after[t].claimed_blocks - before[t].claimed_blocks);
    EXPECT_GT(pairs, 0.0) << t;
    // The phases are parts of the steps (the clocks are read inside the step).
    EXPECT_LE(phases, wall) << t;
  }
  // One thread keeps no clocks.
  EXPECT_TRUE(test::dense_periodic_packing(300, 0.5, 1).thread_phase_clocks().empty());
}

TEST(Determinism, three_threads_give_the_one_thread_bits) {
  // 1,000 spheres in random order, sheared for 1,500 steps: the pairs reach across the
  // whole list, the cuts move every 100 steps with the measured times, and every force,
  // torque and energy sum is still the one-thread one.
  const Simulation a = test::sheared_dense_packing(1000, 1, 1500);
  const Simulation b = test::sheared_dense_packing(1000, 3, 1500);
  ASSERT_GT(a.neighbor_builds(), 1u);
  test::expect_identical_states(a, b);
}

TEST(Determinism, a_layered_packing_on_two_and_three_threads_gives_the_one_thread_bits) {
  // Neighbours near each other in the list: most particles are owned by one part (their
  // sums made in the pair loop) and whole blocks of them are advanced before the barrier,
  // the others gathered after it.
  const auto sheared = [](int threads) {
    Simulation sim = test::dense_periodic_packing(2000, 0.58, threads, 7, /*layered=*/true);
    test::start_simple_shear(sim, 10.0);
    sim.step(1200);
    return sim;
  };
  const Simulation a = sheared(1);
  // The parts of that list: each owns most of its particles and whole blocks of them.
  NeighborList list;
  list.set_threads(2);
  Particles p = a.particles();
  PeriodicCell cell = a.cell();
  list.build(p, cell, {}, 0.3e-3);
  const GatheredSums& g = list.gathered_sums();
  ASSERT_EQ(g.parts(), 2u);
  const auto shared = static_cast<std::size_t>(std::count(g.shared.begin(), g.shared.end(), 1));
  EXPECT_GT(shared, 0u);
  EXPECT_LT(shared, p.size() / 3);
  for (std::uint8_t part = 0; part < 2; ++part)
    EXPECT_GT(std::count(g.block_owner.begin(), g.block_owner.end(), part), 0) << int(part);
  test::expect_identical_states(a, sheared(2));
  test::expect_identical_states(a, sheared(3));
}

}  // namespace shearlab::engine
