#pragma once
// How a threaded run shares the pair loop without changing a bit. The particles are cut
// into contiguous ranges, one per thread; a pair belongs to the range of its first body
// (the list is sorted by first). A pair whose second body lies in a later range crosses
// between two threads: those are computed first and their loads kept, then each range
// sums its particles' loads in ascending pair order, exactly the order of the one-thread
// loop (every crossing pair into range r precedes all of r's own pairs, since first <
// second and the list is sorted by first). So forces do not depend on the thread count.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/contacts.h"
#include "engine/vec.h"

namespace shearlab::engine {

// Ranges start at multiples of this many particles (fewer, larger pieces to cut at).
constexpr std::uint32_t kParticleBlock = 64;
// Energies are summed per chunk of this many pairs, whatever the thread count.
constexpr std::size_t kPairChunk = 512;

// What a crossing pair gives its two bodies besides the force (kept in PairList::force).
struct CrossingLoad {
  Vec3 torque_first = Vec3::Zero();
  Vec3 torque_second = Vec3::Zero();
  double slip = 0.0, rolling = 0.0, dashpot = 0.0;  // J this step
};

// One pair's energy terms, kept in order when a range begins inside an energy chunk
// (forces.cpp continues the chunk's sum with them after the loop).
struct DeferredEnergy {
  double slip = 0.0, rolling = 0.0, dashpot = 0.0;
  double boundary_term = 0.0;  // subtracted from the boundary work if has_boundary
  bool has_boundary = false;
};

struct ThreadRanges {
  std::vector<std::uint32_t> begin;            // first particle of range r; begin.back() = n
  std::vector<std::uint32_t> crossing;         // pairs whose second is beyond their range, ascending
  std::vector<std::uint32_t> crossing_offset;  // range r's crossing pairs: [off[r], off[r+1])
  std::vector<std::uint32_t> incoming_offset;  // range r receives crossing[incoming[e]] for e in
  std::vector<std::uint32_t> incoming;         // [ioff[r], ioff[r+1]), ascending
  std::vector<CrossingLoad> load;              // per crossing pair, this step
  std::vector<DeferredEnergy> deferred;        // kPairChunk per range
  std::vector<std::uint32_t> deferred_count;   // per range, this step
  // Scratch of the cut: per block of second bodies, the first bodies of its pairs, ascending,
  // and the work of those pairs from each entry to the block's end; the work of the pairs
  // before each pair in list order.
  std::vector<std::uint32_t> by_second_offset, by_second_first;
  std::vector<float> by_second_work_after, work_before;

  std::size_t ranges() const { return begin.size() < 2 ? 0 : begin.size() - 1; }
  std::size_t memory_bytes() const;
  void clear();
};

// Cuts n particles into at most `threads` ranges of whole blocks with about equal work,
// and lists the crossing pairs of `pairs` (built for those n particles). A pair's work is
// 1 if it touches at the build (carries history) and kApartWork if not (the force loop
// screens a pair found apart only when it may have closed: contacts.h). A range's work is
// that of its own pairs (second body in it too) plus kCrossingWork times that of the
// pairs it owns that cross out of it: those are computed by all threads before, then
// walked again by their range to add their loads in order (a cut by particle count left
// the first range, which owns the pairs across the periodic boundary, 10-15 % more to do).
void build_thread_ranges(std::size_t n, const PairList& pairs, int threads, ThreadRanges& out);

}  // namespace shearlab::engine
