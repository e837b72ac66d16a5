#pragma once
// How a threaded run sums pair loads without changing a bit. Each thread computes a
// contiguous run of whole energy chunks of the pair list (pair_cut) and keeps each pair's
// force and torques; after a barrier each thread sums, for a contiguous run of particles
// (particle_cut), every particle's pairs in ascending pair order: those where it is the
// second body first (they all precede its own, since first < second and the list is sorted
// by first), then those where it is the first. That is the order of the one-thread loop,
// which adds each pair's loads to its two bodies at once, so forces do not depend on the
// thread count. (An earlier scheme computed the pairs that cross between particle ranges
// first, then each range in order: its crossing pairs cost twice a pair and its two
// phases waited on each other; see docs/performance.md, sixth round.)
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/contacts.h"
#include "engine/vec.h"

namespace shearlab::engine {

// Particle runs start at multiples of this many particles (the integrator's sums are kept
// per block of this size: integrator.h, kMotionChunk).
constexpr std::uint32_t kParticleBlock = 64;
// Energies are summed per chunk of this many pairs, whatever the thread count.
constexpr std::size_t kPairChunk = 512;

struct GatheredSums {
  std::vector<std::uint32_t> pair_cut;      // part g computes pairs [pair_cut[g], pair_cut[g+1])
  std::vector<std::uint32_t> particle_cut;  // and sums particles [particle_cut[g], particle_cut[g+1])
  HugePageVector<std::uint32_t> by_second_offset;  // particle i is the second body of pairs
  HugePageVector<std::uint32_t> by_second;         // by_second[e], e in [off[i], off[i+1]), ascending
  // Pair k's torques this step, [2k] on its first body and [2k+1] on its second (zero
  // while apart). Between steps the buffer is free: a rebuild carries the contacts'
  // history in it (NeighborList::build), so threaded runs hold no second buffer for that.
  HugePageVector<Vec3> torques;
  // Seconds each part spent on its pairs and on its particles since the last rebalance.
  std::vector<double> pair_seconds, particle_seconds;
  std::uint32_t steps_timed = 0;
  std::vector<std::uint32_t> scratch_cut;  // for rebalance

  std::size_t parts() const { return pair_cut.size() < 2 ? 0 : pair_cut.size() - 1; }
  // Moves the cuts so that the parts' measured times even out (the model above cannot
  // know which pairs reach into another core's cache, nor a slower core), then restarts
  // the clocks. The cuts change no bit, only who computes what.
  void rebalance();
  std::size_t memory_bytes() const;
  void clear();
};

// Cuts the pairs of `pairs` (over n particles) into `threads` runs of whole energy chunks
// with about equal work, and the particles into as many runs of whole blocks with about
// equal counts; indexes the pairs by second body and zeroes the torques. A pair's work is
// 1 if it touches at the build (carries history) and kApartWork if not: the force loop
// screens a pair found apart only when it may have closed (contacts.h). One thread: clears.
void build_gathered_sums(std::size_t n, const PairList& pairs, int threads, GatheredSums& out);

}  // namespace shearlab::engine
