#pragma once
// How a threaded run sums pair loads without changing a bit. Each thread computes a
// contiguous run of whole energy chunks of the pair list (pair_cut, a "part"). A
// particle's loads are summed in ascending pair order, as the one-thread loop does, and
// its pairs in a lower part all come before those in a higher one. So the part holding a
// particle's lowest pair (its owner) adds its loads at once, from the zero it set before
// its pairs; a particle all of whose pairs lie in that part is complete when the part's
// pairs are. The others, shared between parts (in a spatially sorted list, a layer along
// each cut: 11 % of the particles of the shared 5,000-particle workload on two threads),
// have the loads of their pairs in later parts kept per pair; after a barrier each is
// continued over those in ascending order: first those where it is the second body (they
// all precede its own, since first < second and the list is sorted by first), then those
// where it is the first. That is again the one-thread order, so forces do not depend on
// the thread count. Two refinements keep that order (docs/performance.md, tenth round):
// a thread done early takes the chunks left at the end of another part (open_chunks), and
// a shared particle whose two parts meet it at opposite ends of their runs is continued by
// the later part in its own loop (continued). (Earlier schemes, docs/performance.md: the
// pairs crossing between particle ranges computed first, then each range, sixth round;
// every particle gathered, seventh round; only the shared particles, each over all its
// pairs, eighth round.)
#include <atomic>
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

// block_owner of a block with a particle that is shared or owned by another part.
constexpr std::uint8_t kShared = 0xff;
// `continued` of a particle no later part continues in the pair loop.
constexpr std::uint8_t kNotContinued = 0xfe;

struct GatheredSums {
  std::vector<std::uint32_t> pair_cut;      // part g computes pairs [pair_cut[g], pair_cut[g+1])
  // After the barrier part g's thread claims the blocks of particles
  // [particle_cut[g], particle_cut[g+1]) first.
  std::vector<std::uint32_t> particle_cut;
  // Particles [zero_cut[g], zero_cut[g+1]) are part g's range (its first particle starts
  // its pairs): before its pairs, part g zeroes the sums of those it owns, and of the
  // particles zero_extra[zero_extra_offset[g], zero_extra_offset[g+1]), owned by it and
  // lying in a later range (a particle's lowest pair may come before its range's part).
  std::vector<std::uint32_t> zero_cut;
  std::vector<std::uint32_t> zero_extra, zero_extra_offset;
  // Per particle: the part of its lowest pair, which adds its loads at once (its range's
  // part if it has no pair); and 1 if it has pairs in later parts too (shared: those
  // pairs keep their loads, and it is continued over them after the barrier).
  HugePageVector<std::uint8_t> owner;
  HugePageVector<std::uint8_t> shared;
  // A shared particle with pairs in just two parts, whose pairs in the owner come early in
  // its run and those in the other late in that one's (in a spatially sorted list, the
  // layer that the periodic wrap shares between the first and the last run): the later
  // part continues its sum at once in its own loop, once the owner's thread has passed
  // the particle's last pair there (`progress`, waited for before the chunk of its first
  // pair in the later part),
  // and advances it with the blocks it owns whole; nothing is kept per pair or gathered
  // for it. continued[i]: that part, or kNotContinued.
  HugePageVector<std::uint8_t> continued;
  // Per chunk: before it, its part's thread waits until part wait_part[c]'s thread has
  // passed pair wait_pairs[c] (kNotContinued: no wait), the last pair there of the
  // particles continued from this chunk on. Per part o: no chunk below steal_floor[o] (in
  // pairs) goes to another thread, so that its own thread does pass those pairs. (One
  // earlier part per chunk: a particle whose owner differs from the one its chunk already
  // waits for is not continued.)
  HugePageVector<std::uint8_t> wait_part;
  HugePageVector<std::uint32_t> wait_pairs;
  std::vector<std::uint32_t> steal_floor;
  // Per part, this step: its own thread's pairs below `pairs` are written back; once its
  // loop is done, `pairs` is the first pair it left to the others (pair_cut[g+1] if none).
  struct alignas(64) Progress {
    std::atomic<std::uint32_t> pairs{0};
  };
  std::vector<Progress> progress;
  // After part g's own thread is done with its run (its thread, or after the barrier).
  std::uint32_t left_from(std::size_t g) const { return progress[g].pairs.load(std::memory_order_relaxed); }
  // Per block of kParticleBlock particles: the part that owns all of them (or continues
  // them), or kShared. Such a block's sums are complete when its part's pairs are, so that
  // part's thread advances it before the barrier (the other threads never read its
  // particles after their own pairs with it).
  HugePageVector<std::uint8_t> block_owner;
  // Per energy chunk: 1 if its part owns both bodies of every pair in it (its loads then go
  // straight into the sums, without a test per body).
  HugePageVector<std::uint8_t> chunk_owned;
  // Who advances which block is decided as the step runs, so that a thread held up (the
  // host's other work preempts one now and then) leaves the other threads its blocks: a
  // thread advances a block it claims by setting the block's word to this step's epoch.
  // Before the barrier a thread advances the blocks its part owns whole until every
  // part's pairs are done; after it, its own run of blocks ascending, then the others' runs
  // from their ends. (Each block is advanced once, and its sums are kept per block, so
  // who advances it changes no bit.)
  HugePageVector<std::uint32_t> claimed;  // per block
  struct alignas(64) PartDone {
    std::atomic<std::uint32_t> epoch{0};  // the step whose pairs this part has finished
  };
  std::vector<PartDone> pairs_done;  // per part
  // A part's chunks not yet taken this step, [front, back) as front << 32 | back: its own
  // thread takes them from the front; a thread done with its own parts takes the others'
  // from the back, so that a thread held up leaves the rest of its pairs to the others.
  // Those keep every load per pair (as for a body the part does not own), and each
  // particle of the part with a pair from left_from(g) on is continued over those after
  // the barrier, in ascending order, like a shared one: the one-thread order again,
  // wherever the part's run was cut this step.
  struct alignas(64) OpenChunks {
    std::atomic<std::uint64_t> span{0};
  };
  std::vector<OpenChunks> open_chunks;  // per part
  std::vector<std::uint64_t> own_chunks;  // per part: chunks its own thread computed since the last rebalance
  std::uint32_t epoch = 0;           // this step's (never 0 while stepping)
  // No block claimed, no part done, epoch 0: at each cut, and when the epoch wraps.
  void restart_epochs();
  // Wall-clock seconds each thread spent in each phase of the threaded step, summed over
  // the steps since the sums were first cut for this many parts (`shearlab bench --phases`):
  // its pairs (zeroing its particles' sums first), the blocks it owns whole before the
  // barrier, the wait at the barrier, and the blocks it claimed after it.
  // (`stealing` is within `pairs`: the chunks taken from other parts, chunks_taken many;
  // so is `continued_wait`: the waits for an earlier part's thread to pass the pairs of the
  // particles this one continues, continued_waits many, counted only where one waited.)
  struct alignas(64) PhaseClock {
    double pairs = 0.0, own_blocks = 0.0, wait = 0.0, claimed_blocks = 0.0, stealing = 0.0, continued_wait = 0.0;
    std::uint64_t steps = 0, chunks_taken = 0, continued_waits = 0;
  };
  std::vector<PhaseClock> phase_clock;  // per thread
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
  void rebalance(const PairList& pairs);
  std::size_t memory_bytes() const;
  void clear();
};

// Cuts the pairs of `pairs` (over n particles) into `threads` runs of whole energy chunks
// with about equal work, and the particles into as many runs of whole blocks with about
// equal counts; finds each particle's owner; indexes the pairs by second body and zeroes
// the torques. A pair's work is
// 1 if it touches at the build (carries history) and kApartWork if not: the force loop
// screens a pair found apart only when it may have closed (contacts.h). One thread: clears.
void build_gathered_sums(std::size_t n, const PairList& pairs, int threads, GatheredSums& out);

}  // namespace shearlab::engine
