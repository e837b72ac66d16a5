#include "engine/forces.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <omp.h>

#include "engine/contact/lane_vec.h"
#include "engine/contact/law.h"
#include "engine/write_prefetch.h"

namespace shearlab::engine {

namespace {

// The pair loop runs in three passes over batches of touching contacts:
//  1. screen: each listed pair's distance; a touching one has its particles' data copied
//     into the batch (one lane per contact), in ascending pair order;
//  2. law: the contact law on every lane, written so that the compiler vectorises it
//     across contacts (lane_vec.h, linear.h: no branches, no gathers);
//  3. write back: history, state and loads, and the sums into the particles, in ascending
//     pair order as before.
// Profiled: one contact at a time, each contact's chain of dependent operations (square
// root, divisions, the slip tests) left the core waiting; lanes keep it busy.
constexpr int kLanes = 64;

// Software prefetch in the pair loop (kPrefetch pairs ahead; on or off per call:
// PairPrefetch, forces.h).
constexpr std::size_t kPrefetch = 16;

// Page-aligned: the batch lives on the stack, and where it fell relative to a 4 KiB page
// moved with unrelated changes to the callers' frames; the same pair loop and lane pass
// then ran 8-11 % apart (perf: both functions slower, identical code). Aligned, one
// thread runs as fast as the best placement measured (10,000 steps, rolling off
// 4.80 s against 5.2-5.4 s unaligned in the same build).
struct alignas(4096) Batch {
  int n = 0;
  alignas(64) std::uint32_t pair[kLanes];
  alignas(64) double dx[kLanes], dy[kLanes], dz[kLanes], dist2[kLanes];
  alignas(64) double ri[kLanes], rj[kLanes], mi[kLanes], mj[kLanes], mui[kLanes], muj[kLanes];
  alignas(64) double vx[kLanes], vy[kLanes], vz[kLanes];  // v_j - v_i
  alignas(64) double ux[kLanes], uy[kLanes], uz[kLanes];  // velocity of j's image (0 if not imaged)
  alignas(64) double wix[kLanes], wiy[kLanes], wiz[kLanes], wjx[kLanes], wjy[kLanes], wjz[kLanes];
  // History in, new history out.
  alignas(64) double sx[kLanes], sy[kLanes], sz[kLanes], mx[kLanes], my[kLanes], mz[kLanes];
  // Results.
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes];
  alignas(64) double tix[kLanes], tiy[kLanes], tiz[kLanes], tjx[kLanes], tjy[kLanes], tjz[kLanes];
  alignas(64) double slip[kLanes], roll[kLanes], dash[kLanes];
  alignas(64) double sliding[kLanes], rolling_slip[kLanes], large_turn[kLanes];  // 1 or 0
  // The energy chunks whose pairs are in the batch: lanes [seg_start[g], next start)
  // belong to chunk seg_chunk[g] (its energies go to that chunk's sum).
  int nseg = 0;
  alignas(64) std::uint32_t seg_chunk[kLanes], seg_start[kLanes];
  // Screening (contacts.h): the pairs' approach bound and reach this step, and the pairs of
  // one chunk that are screened (in ascending order).
  double approach = 0.0, reach = 0.0;
  alignas(64) std::uint32_t screened[kPairChunk];
  // Threaded runs (gathered_sums.h): the loads go at once to the bodies part `part` owns,
  // and each pair's torques on its two bodies here (its force into the pair list) where a
  // body is owned by an earlier part, for gathered_pair_forces to add after the barrier;
  // null: one thread, all summed at once.
  Vec3* torques = nullptr;  // GatheredSums::torques
  const std::uint8_t* owner = nullptr;  // GatheredSums::owner
  const std::uint8_t* chunk_owned = nullptr;  // GatheredSums::chunk_owned
  const std::uint8_t* continued = nullptr;    // GatheredSums::continued
  std::uint8_t part = 0;  // kShared: a chunk taken from another part (all kept per pair)
  // Threaded and prefetching, where the CPU has it: the lines of the loads kept per pair
  // are fetched for writing (engine/write_prefetch.h; two threads on far cores 1.028 and
  // 1.114, paired).
  bool write_prefetch = false;
};

using contact::LaneVec;

// The law on lane c of the batch: reads the lane's inputs, writes its results (the new
// history over the old).
template <bool Rolling, bool RatioDamping, bool Exact>
SHEARLAB_INLINE void evaluate_lane(Batch& b, int c, const PairMixing& mix, double dt) {
  const double dist = std::sqrt(b.dist2[c]);
  const LaneVec d{b.dx[c], b.dy[c], b.dz[c]};
  contact::KinematicsT<LaneVec> kin;
  kin.normal = d * (1.0 / dist);
  kin.overlap = b.ri[c] + b.rj[c] - dist;
  kin.dt = dt;
  // Lever arms a_i = l_i n and a_j = -l_j n to the contact point at the middle of the
  // overlap: keeps angular momentum exact (the torques balance the pair's couple).
  const double li = b.ri[c] - 0.5 * kin.overlap;
  const double lj = b.rj[c] - 0.5 * kin.overlap;
  const LaneVec wi{b.wix[c], b.wiy[c], b.wiz[c]};
  const LaneVec wj{b.wjx[c], b.wjy[c], b.wjz[c]};
  // v_rel = v_j + w_j x a_j - v_i - w_i x a_i = v_j - v_i - (l_i w_i + l_j w_j) x n
  kin.relative_velocity = LaneVec{b.vx[c], b.vy[c], b.vz[c]} - (li * wi + lj * wj).cross(kin.normal) +
                          LaneVec{b.ux[c], b.uy[c], b.uz[c]};
  kin.relative_spin = wi - wj;
  const contact::Params prm = mix_ball_ball<RatioDamping>(mix, b.ri[c], b.rj[c], b.mi[c], b.mj[c], b.mui[c], b.muj[c]);
  contact::HistoryT<LaneVec> h;
  h.shear_force = {b.sx[c], b.sy[c], b.sz[c]};
  h.rolling_moment = {b.mx[c], b.my[c], b.mz[c]};
  const contact::OutcomeT<LaneVec> o = contact::evaluate_law<Rolling, Exact>(prm, kin, h);
  // T_i = a_i x (-F) + M = -l_i (n x F) + M;  T_j = a_j x F - M = -l_j (n x F) - M.
  const LaneVec nxf = kin.normal.cross(o.force);
  const LaneVec ti = o.rolling_moment - li * nxf;
  const LaneVec tj = -o.rolling_moment - lj * nxf;
  b.fx[c] = o.force.vx, b.fy[c] = o.force.vy, b.fz[c] = o.force.vz;
  b.tix[c] = ti.vx, b.tiy[c] = ti.vy, b.tiz[c] = ti.vz;
  b.tjx[c] = tj.vx, b.tjy[c] = tj.vy, b.tjz[c] = tj.vz;
  b.sx[c] = o.history.shear_force.vx, b.sy[c] = o.history.shear_force.vy, b.sz[c] = o.history.shear_force.vz;
  b.mx[c] = o.history.rolling_moment.vx, b.my[c] = o.history.rolling_moment.vy;
  b.mz[c] = o.history.rolling_moment.vz;
  b.slip[c] = o.slip_dissipation;
  b.roll[c] = o.rolling_dissipation;
  b.dash[c] = o.dashpot_dissipation;
  b.sliding[c] = o.sliding ? 1.0 : 0.0;
  b.rolling_slip[c] = o.rolling_slip ? 1.0 : 0.0;
  b.large_turn[c] = o.large_turn ? 1.0 : 0.0;
}

// Pass 2 over one batch, without the exact rescale of a large turn (redone per lane).
template <bool Rolling, bool RatioDamping>
SHEARLAB_INLINE void evaluate_lanes(Batch& b, const PairMixing& mix, double dt) {
  const int n = b.n;
#pragma GCC ivdep
  for (int c = 0; c < n; ++c) evaluate_lane<Rolling, RatioDamping, false>(b, c, mix, dt);
}

// Compiled three times: for CPUs with AVX-512 (8 lanes), with AVX2 (4 lanes) and for any
// x86-64 (SSE2, 2 lanes); the loader picks one at start-up. Lane arithmetic is IEEE in
// each and nothing is contracted into FMAs (CMakeLists.txt), so all give the same bits
// (checked: the bench's --series output is identical). AVX-512 over AVX2: +7 % on the
// shared workload (median of 8 alternating runs).
#define SHEARLAB_LANES_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
SHEARLAB_LANES_CLONES void evaluate_batch_rolling(Batch& b, const PairMixing& mix, double dt) {
  evaluate_lanes<true, false>(b, mix, dt);
}
SHEARLAB_LANES_CLONES void evaluate_batch_rolling_ratio(Batch& b, const PairMixing& mix, double dt) {
  evaluate_lanes<true, true>(b, mix, dt);
}
SHEARLAB_LANES_CLONES void evaluate_batch_plain(Batch& b, const PairMixing& mix, double dt) {
  evaluate_lanes<false, false>(b, mix, dt);
}
SHEARLAB_LANES_CLONES void evaluate_batch_ratio(Batch& b, const PairMixing& mix, double dt) {
  evaluate_lanes<false, true>(b, mix, dt);
}

template <bool Rolling>
void evaluate_batch(Batch& b, const PairMixing& mix, bool ratio_damping, double dt) {
  if constexpr (Rolling)
    ratio_damping ? evaluate_batch_rolling_ratio(b, mix, dt) : evaluate_batch_rolling(b, mix, dt);
  else
    ratio_damping ? evaluate_batch_ratio(b, mix, dt) : evaluate_batch_plain(b, mix, dt);
}

// The arrays of the pair loop, each a restrict parameter of the functions below: captured
// by a lambda or shared into an OpenMP region, the same pointers lose that promise and the
// compiler reloads them after every store (seen in the profile).
#define SHEARLAB_PAIR_ARRAYS                                                                             \
  const std::uint32_t *__restrict first, const std::uint32_t *__restrict second,                         \
      const Image *__restrict image, contact::History *__restrict history, std::uint8_t *__restrict state, \
      Vec3 *__restrict pair_force, float *__restrict screen_at
#define SHEARLAB_PAIR_ARGS first, second, image, history, state, pair_force, screen_at
#define SHEARLAB_PARTICLE_ARRAYS                                                                   \
  const Vec3 *__restrict x, const Vec3 *__restrict v, const Vec3 *__restrict w,                    \
      const PairBody *__restrict body
#define SHEARLAB_PARTICLE_ARGS x, v, w, body

// The rare redo of one lane whose contact plane turned by a large angle: from its old
// history, with the exact rescale.
template <bool Rolling>
SHEARLAB_INLINE void redo_exact(Batch& b, int c, const PairMixing& mix, bool ratio_damping, double dt,
                                const contact::History& h) {
  b.sx[c] = h.shear_force.x(), b.sy[c] = h.shear_force.y(), b.sz[c] = h.shear_force.z();
  b.mx[c] = h.rolling_moment.x(), b.my[c] = h.rolling_moment.y(), b.mz[c] = h.rolling_moment.z();
  if (ratio_damping)
    evaluate_lane<Rolling, true, true>(b, c, mix, dt);
  else
    evaluate_lane<Rolling, false, true>(b, c, mix, dt);
}

SHEARLAB_INLINE void store_history(const Batch& b, int c, contact::History* __restrict history,
                                   std::uint8_t* __restrict state) {
  const std::uint32_t k = b.pair[c];
  history[k].shear_force = Vec3(b.sx[c], b.sy[c], b.sz[c]);
  history[k].rolling_moment = Vec3(b.mx[c], b.my[c], b.mz[c]);
  state[k] = static_cast<std::uint8_t>(kTouching | (b.sliding[c] != 0.0 ? kSliding : 0) |
                                       (b.rolling_slip[c] != 0.0 ? kRollingSlip : 0));
}

// Pass 3 for the lanes of one batch: history, state, the loads (summed into the particles
// in ascending pair order, or kept per pair for gathered_pair_forces), and the energies,
// per chunk in the same order.
template <bool Rolling>
SHEARLAB_INLINE void write_back(Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell,
                                double dt, bool record, SHEARLAB_PAIR_ARRAYS, Vec3* __restrict fsum,
                                Vec3* __restrict tsum, EnergyIncrement* __restrict energy) {
  (void)screen_at;  // touching pairs keep their mark
  evaluate_batch<Rolling>(b, mix, ratio_damping, dt);
  // Threaded: where the loads of a body the part does not own go (one slot each, so that
  // their chains of additions stay apart). A local, so that stores to it cannot alias the
  // batch: in the batch, every store made the compiler reload the next lane's results.
  Vec3 sink[4];
  // The energies, chunk by chunk: a chunk's running sum is continued from where the last
  // batch left it, so each chunk sums its pairs in ascending order whatever the batches.
  for (int g = 0; g < b.nseg; ++g) {
    const std::uint32_t chunk = b.seg_chunk[g];
    const int c_end = g + 1 < b.nseg ? static_cast<int>(b.seg_start[g + 1]) : b.n;
    double friction = energy[chunk].friction, rolling = energy[chunk].rolling, dashpot = energy[chunk].dashpot,
           boundary = energy[chunk].boundary;
    // A chunk whose bodies its part owns all is summed as on one thread.
    const bool kept = b.torques && (b.part == kShared || !b.chunk_owned[chunk]);
    for (int c = static_cast<int>(b.seg_start[g]); c < c_end; ++c) {
      const std::uint32_t k = b.pair[c];
      if (b.large_turn[c] != 0.0) redo_exact<Rolling>(b, c, mix, ratio_damping, dt, history[k]);
      store_history(b, c, history, state);
      const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
      if (kept) {
        const std::uint32_t i = first[k], j = second[k];
        // (Never for a chunk taken from another part: kShared is no part.)
        const bool own_i = b.owner[i] == b.part || b.continued[i] == b.part;
        const bool own_j = b.owner[j] == b.part || b.continued[j] == b.part;
        const Vec3 ti(b.tix[c], b.tiy[c], b.tiz[c]), tj(b.tjx[c], b.tjy[c], b.tjz[c]);
        if (record || !(own_i && own_j)) {
          pair_force[k] = f;
          b.torques[2 * k] = ti;
          b.torques[2 * k + 1] = tj;
        }
        *(own_i ? fsum + i : &sink[0]) -= f;
        *(own_i ? tsum + i : &sink[1]) += ti;
        *(own_j ? fsum + j : &sink[2]) += f;
        *(own_j ? tsum + j : &sink[3]) += tj;
      } else {
        if (record) pair_force[k] = f;
        const std::uint32_t i = first[k], j = second[k];
        fsum[i] -= f;
        tsum[i] += Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
        fsum[j] += f;
        tsum[j] += Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
      }
      friction += b.slip[c];
      rolling += b.roll[c];
      dashpot += b.dash[c];
      // Work of the sheared boundary: the image moves with the shear velocity.
      const Image im = image[k];
      if (im[2] != 0) boundary -= f.dot(cell.image_velocity(im)) * dt;
    }
    energy[chunk] = EnergyIncrement{friction, rolling, dashpot, boundary};
  }
  // The next batch starts in the chunk where this one ended.
  if (b.nseg > 0) {
    b.seg_chunk[0] = b.seg_chunk[b.nseg - 1];
    b.seg_start[0] = 0;
    b.nseg = 1;
  }
  b.n = 0;
}

// Pass 1 for one pair: a touching pair's data into the next lane.
SHEARLAB_INLINE void fill_lane(Batch& b, std::uint32_t k, std::uint32_t i, std::uint32_t j, const Vec3& d,
                               double dist2, bool imaged, const Image& im, const PeriodicCell& cell,
                               const contact::History& h, SHEARLAB_PARTICLE_ARRAYS) {
  const int l = b.n++;
  b.pair[l] = k;
  b.dx[l] = d.x(), b.dy[l] = d.y(), b.dz[l] = d.z();
  b.dist2[l] = dist2;
  b.ri[l] = body[i].radius, b.rj[l] = body[j].radius;
  b.mi[l] = body[i].mass, b.mj[l] = body[j].mass;
  b.mui[l] = body[i].rolling_friction, b.muj[l] = body[j].rolling_friction;
  (void)x;
  const Vec3 dv = v[j] - v[i];
  const Vec3 u = imaged ? cell.image_velocity(im) : Vec3(Vec3::Zero());
  b.vx[l] = dv.x(), b.vy[l] = dv.y(), b.vz[l] = dv.z();
  b.ux[l] = u.x(), b.uy[l] = u.y(), b.uz[l] = u.z();
  b.wix[l] = w[i].x(), b.wiy[l] = w[i].y(), b.wiz[l] = w[i].z();
  b.wjx[l] = w[j].x(), b.wjy[l] = w[j].y(), b.wjz[l] = w[j].z();
  b.sx[l] = h.shear_force.x(), b.sy[l] = h.shear_force.y(), b.sz[l] = h.shear_force.z();
  b.mx[l] = h.rolling_moment.x(), b.my[l] = h.rolling_moment.y(), b.mz[l] = h.rolling_moment.z();
}

// Pass 1 for a pair found apart: the contact (and its memory) ends, as in PFC and LAMMPS;
// and the pair is not screened again until the approach bound has grown by its gap
// (capped where the bound stops holding: contacts.h), less a margin far above the
// round-off of the gap and of the bound's sums (1e-16 relative). A pair that was apart
// already holds zeros (force and, threaded, torques) and is not written again. (The
// screening itself is written out in the loop: through a helper returning the separation
// by reference, the loop ran 3.6 more instructions per pair, counted with callgrind.)
SHEARLAB_INLINE void found_apart(const Batch& b, std::size_t k, double dist2, double rsum,
                                 contact::History* __restrict history, std::uint8_t* __restrict state,
                                 Vec3* __restrict pair_force, float* __restrict screen_at) {
  if (state[k] != 0) {
    state[k] = 0;
    history[k] = contact::History{};
    pair_force[k] = Vec3::Zero();  // also when not recording: apart means zero
    if (b.torques) {
      b.torques[2 * k].setZero();
      b.torques[2 * k + 1].setZero();
    }
  }
  const double gap = std::min(std::sqrt(dist2), b.reach) - rsum;
  const double mark = b.approach + std::max(0.0, gap * (1.0 - 1e-6) - 1e-10 * b.reach);
  const float stored = static_cast<float>(mark);
  screen_at[k] = static_cast<double>(stored) > mark ? std::nextafter(stored, -HUGE_VALF) : stored;
}

// The pairs of [k0, k1) to screen this step, into b.screened.
SHEARLAB_INLINE std::size_t pairs_to_screen(Batch& b, std::size_t k0, std::size_t k1,
                                            const float* __restrict screen_at) {
  // Branch-free: the outcome is close to a coin toss per pair (about half are apart), and
  // the loop that follows then sees nearly only touching pairs, a branch it predicts.
  std::size_t n = 0;
  const double a = b.approach;
  for (std::size_t k = k0; k < k1; ++k) {
    b.screened[n] = static_cast<std::uint32_t>(k);
    n += screen_at[k] <= a ? 1 : 0;
  }
  return n;
}

// Passes 1 to 3 over the pairs [k_begin, k_end), chunk by chunk of kPairChunk pairs
// (k_begin at a chunk's start; the chunks' energy sums are those of the one-thread loop,
// whoever runs them), continuing the batch: the lanes it leaves are written back by the
// next call or by flush_batch. Not inlined into pair_range, which advances particles
// between the calls (the restrict promises hold within each call).
template <bool Rolling, bool Prefetch>
[[gnu::noinline]] void pair_chunks(std::size_t k_begin, std::size_t k_end, Batch& b, const PairMixing& mix,
                                   bool ratio_damping, const PeriodicCell& cell, double dt, bool record,
                                   SHEARLAB_PAIR_ARRAYS, SHEARLAB_PARTICLE_ARRAYS, Vec3* __restrict fsum,
                                   Vec3* __restrict tsum, EnergyIncrement* __restrict energy) {
  for (std::size_t c = k_begin / kPairChunk; c * kPairChunk < k_end; ++c) {
    const std::uint32_t chunk = static_cast<std::uint32_t>(c);
    energy[c] = EnergyIncrement{};
    if (b.nseg == kLanes)  // many chunks without touching pairs in a row
      write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, fsum, tsum, energy);
    b.seg_chunk[b.nseg] = chunk;
    b.seg_start[b.nseg] = static_cast<std::uint32_t>(b.n);
    ++b.nseg;
    const std::size_t k0 = std::max(k_begin, c * kPairChunk), k1 = std::min(k_end, (c + 1) * kPairChunk);
    const std::size_t ns = pairs_to_screen(b, k0, k1, screen_at);
    const bool kept_chunk = b.write_prefetch && (b.part == kShared || !b.chunk_owned[chunk]);
    for (std::size_t a = 0; a < ns; ++a) {
      const std::size_t k = b.screened[a];
      const std::uint32_t i = first[k];
      const std::uint32_t j = second[k];
      if constexpr (Prefetch) {
        // The particles of the pair kPrefetch ahead, and its history further ahead.
        const std::uint32_t jp = second[b.screened[std::min(a + kPrefetch, ns - 1)]];
        __builtin_prefetch(&x[jp]);
        __builtin_prefetch(&v[jp]);
        __builtin_prefetch(&w[jp]);
        __builtin_prefetch(&body[jp]);
        if (fsum) {
          __builtin_prefetch(&fsum[jp], 1);
          __builtin_prefetch(&tsum[jp], 1);
        }
        __builtin_prefetch(&history[b.screened[std::min(a + 2 * kPrefetch, ns - 1)]], 1);
      }
      const Image im = image[k];
      const bool imaged = (im[0] | im[1] | im[2]) != 0;
      const Vec3 shift = imaged ? cell.image_shift(im) : Vec3(Vec3::Zero());
      const Vec3 d = x[j] + shift - x[i];
      const double rsum = body[i].radius + body[j].radius;
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum) {
        found_apart(b, k, dist2, rsum, history, state, pair_force, screen_at);
        continue;
      }
      if (kept_chunk) {
        // Its loads are kept per pair (write_back), in lines the other core read at its
        // gather last step: fetched for writing now, a batch before the stores.
        prefetch_for_write(&pair_force[k]);
        prefetch_for_write(&b.torques[2 * k]);
        prefetch_for_write(&b.torques[2 * k + 1]);
      }
      fill_lane(b, static_cast<std::uint32_t>(k), i, j, d, dist2, imaged, im, cell, history[k],
                SHEARLAB_PARTICLE_ARGS);
      if (b.n == kLanes)
        write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, fsum, tsum, energy);
    }
  }
}

// The lanes left in the batch.
template <bool Rolling>
[[gnu::noinline]] void flush_batch(Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell,
                                   double dt, bool record, SHEARLAB_PAIR_ARRAYS, Vec3* __restrict fsum,
                                   Vec3* __restrict tsum, EnergyIncrement* __restrict energy) {
  write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, fsum, tsum, energy);
}

// Lists in the caches (below kPassFrom particles): the pair loop advances the particles
// (RangeDone) as it passes them, while they are still in the core's L1 and L2; the shared
// workload ran 2.5-4 % faster so on one thread, 2.4 % on two (medians of paired
// alternating runs). Past the caches they go in a pass of their own after the loop: passed
// in the loop, 135,000 particles ran 5 % slower on one thread and 10 % on two, 40,000 2 %
// on one.
constexpr std::size_t kPassFrom = kPrefetchFrom;

// The blocks of kParticleBlock particles passed (the motion sums are kept per block). A
// particle's sums are complete once no pair with a first body at or below it is still to
// come or in the batch: the list is sorted by first body, and first < second, so all its
// pairs (as second body too) lie before. One thread (no block_owner): every block.
// Threaded: the blocks the part owns whole (none of their particles has a pair in another
// part: gathered_sums.h), marked claimed so that no thread advances them again.
struct PassedBlocks {
  RangeDone done;
  const std::uint8_t* block_owner = nullptr;
  std::uint32_t* claimed = nullptr;
  std::uint32_t epoch = 0;
  std::uint8_t part = 0;
  std::size_t n = 0;              // particles; 0: nothing to advance
  std::size_t next = 0, end = 0;  // the blocks [next, end) not yet passed
  bool in_loop = false;           // after each chunk (kPassFrom), else all at the loop's end

  void pass(std::size_t complete) {
    std::size_t run = next;  // consecutive blocks to advance go in one call
    for (; next < end && std::min(n, (next + 1) * kParticleBlock) <= complete; ++next) {
      if (!block_owner) continue;
      if (block_owner[next] != part) {
        advance(run, next);
        run = next + 1;
      } else {
        std::atomic_ref<std::uint32_t>(claimed[next]).store(epoch, std::memory_order_relaxed);
      }
    }
    advance(run, next);
  }
  void advance(std::size_t c0, std::size_t c1) const {
    if (c0 < c1) done.call(done.context, c0 * kParticleBlock, std::min(n, c1 * kParticleBlock));
  }
};

template <bool Rolling>
using PairChunks = decltype(&pair_chunks<Rolling, false>);

template <bool Rolling>
PairChunks<Rolling> pair_chunks_for(bool prefetch) {
  return prefetch ? pair_chunks<Rolling, true> : pair_chunks<Rolling, false>;
}

// Passes 1 to 3 over the pairs [k_begin, k_end), k_begin at the start of an energy chunk
// (batches run on across chunks): in one call, or chunk by chunk (to pass particles in the
// loop, or threaded, each chunk taken first: `take`, false once the others have taken the
// rest), advancing the particles passed after each; those complete at the end when the loop
// ends. Returns the first pair not computed (k_end unless the others took the rest).
template <bool Rolling, class Take>
std::size_t pair_range(PairChunks<Rolling> chunks, std::size_t k_begin, std::size_t k_end, bool by_chunk, Take take,
                       Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell, double dt,
                       bool record, PairList& pairs, Particles& p, EnergyIncrement* energy, PassedBlocks& passed) {
  const std::uint32_t* first = pairs.first.data();
  b.n = 0;
  b.nseg = 0;
  std::size_t k0 = k_begin;
  while (k0 < k_end) {
    const std::size_t k1 = by_chunk || passed.in_loop ? std::min(k_end, (k0 / kPairChunk + 1) * kPairChunk) : k_end;
    if (!take(k0)) break;
    chunks(k0, k1, b, mix, ratio_damping, cell, dt, record, first, pairs.second.data(), pairs.image.data(),
           pairs.history.data(), pairs.state.data(), pairs.force.data(), pairs.screen_at.data(), p.position.data(),
           p.velocity.data(), p.angular_velocity.data(), p.pair_body.data(), p.force.data(), p.torque.data(), energy);
    if (passed.in_loop && k1 < k_end) passed.pass(first[b.n > 0 ? b.pair[0] : k1]);
    k0 = k1;
  }
  flush_batch<Rolling>(b, mix, ratio_damping, cell, dt, record, first, pairs.second.data(), pairs.image.data(),
                       pairs.history.data(), pairs.state.data(), pairs.force.data(), pairs.screen_at.data(),
                       p.force.data(), p.torque.data(), energy);
  // A particle below the first pair left has all its pairs before it (sorted by first).
  passed.pass(k0 < k_end ? first[k0] : p.size());
  return k0;
}

// pair_range's `take` where no other thread takes chunks.
constexpr auto all_chunks = [](std::size_t) { return true; };

// The screening bound of this step (contacts.h), read by every batch.
SHEARLAB_INLINE void start_batch(Batch& b, const PairList& pairs) {
  b.approach = pairs.approach;
  b.reach = pairs.reach;
}

// One thread: the whole list as a single range, the loads summed at once.
template <bool Rolling>
void serial_pair_forces(Particles& p, const PeriodicCell& cell, const PairMixing& mix, double dt,
                                   PairList& pairs, EnergyIncrement* chunk_sums, bool record, RangeDone done,
                                   bool prefetch) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i].setZero();
    p.torque[i].setZero();
  }
  Batch b;  // on the stack: the step allocates nothing
  start_batch(b, pairs);
  PassedBlocks passed;
  if (done.call) {
    passed.done = done;
    passed.n = n;
    passed.end = (n + kParticleBlock - 1) / kParticleBlock;
    passed.in_loop = n < kPassFrom;
  }
  pair_range<Rolling>(pair_chunks_for<Rolling>(prefetch), 0, pairs.size(), false, all_chunks, b, mix,
                      mix.ratio_damping(), cell, dt, record, pairs, p, chunk_sums, passed);
}

// More threads (gathered_sums.h): first each thread zeroes the sums of the particles its
// parts own and computes its parts' pairs, a contiguous run of whole energy chunks each
// (pair_cut), adding their loads at once to the particles the part owns and keeping them
// per pair where a body is owned by an earlier part; it advances (`done`) the blocks of
// particles its part owns whole and alone (their sums are complete, and no other thread
// reads them) as its loop passes them (PassedBlocks; past the caches, after its loop while
// other parts' pairs still run). After the barrier the threads claim the remaining blocks
// (each first its own contiguous run, particle_cut, then the others' from their far ends),
// continue each shared particle's sum over its pairs in later parts in ascending order
// (those where it is the second body, all of them before those where it is the first,
// since first < second and the list is sorted by first, then its own) and advance the
// block. Both sums are in the one-thread order and each block's motion
// sums are its own, so every bit is the one-thread one whoever does what. Contiguous runs
// keep most of a thread's pairs and particles in its own core's cache (shared out
// dynamically from the start, the gather read half its data from the other core's and ran
// 8-20 % slower). Every kRebalanceSteps calls the cuts follow the times each run took
// (GatheredSums::rebalance).
constexpr std::uint32_t kRebalanceSteps = 100;

// Until `pairs` reaches `at`: spinning a while, then asleep (with more threads than cores
// the thread waited for may need this core: spinning on, or yielding, the tests ran 10-20
// times slower side by side).
void wait_for(const std::atomic<std::uint32_t>& pairs, std::uint32_t at) {
  for (int spins = 0; spins < 2000; ++spins) {
    if (pairs.load(std::memory_order_acquire) >= at) return;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  for (std::uint32_t v = pairs.load(std::memory_order_acquire); v < at; v = pairs.load(std::memory_order_acquire))
    pairs.wait(v, std::memory_order_acquire);
}

void publish(std::atomic<std::uint32_t>& pairs, std::uint32_t at) {
  pairs.store(at, std::memory_order_release);
  pairs.notify_all();
}

template <bool Rolling>
void gathered_pair_forces(Particles& p, const PeriodicCell& cell, const PairMixing& mix, double dt,
                                     PairList& pairs, GatheredSums& sums, EnergyIncrement* chunk_sums, int threads,
                                     bool record, RangeDone done, bool prefetch) {
  const bool ratio_damping = mix.ratio_damping();
  const std::size_t n = p.size();
  Vec3* pair_force = pairs.force.data();
  const std::uint32_t* off = pairs.first_offset.data();
  const std::uint32_t* by_second_offset = sums.by_second_offset.data();
  const std::uint32_t* by_second = sums.by_second.data();
  const std::uint32_t* pair_cut = sums.pair_cut.data();
  const std::uint32_t* particle_cut = sums.particle_cut.data();
  const std::uint32_t* zero_cut = sums.zero_cut.data();
  const std::uint8_t* owner = sums.owner.data();
  const std::uint8_t* shared = sums.shared.data();
  const std::uint8_t* continued = sums.continued.data();
  const std::uint8_t* wait_part = sums.wait_part.data();
  const std::uint32_t* wait_pairs = sums.wait_pairs.data();
  const std::uint32_t* steal_floor = sums.steal_floor.data();
  GatheredSums::Progress* progress = sums.progress.data();
  const auto left_from = [progress](std::size_t g) {  // GatheredSums::left_from, for the lambdas below
    return progress[g].pairs.load(std::memory_order_relaxed);
  };
  const std::uint32_t* zero_extra = sums.zero_extra.data();
  const std::uint32_t* zero_extra_offset = sums.zero_extra_offset.data();
  const std::uint8_t* block_owner = sums.block_owner.data();
  GatheredSums::OpenChunks* open_chunks = sums.open_chunks.data();
  std::uint64_t* own_chunks = sums.own_chunks.data();
  const std::uint32_t* first = pairs.first.data();
  const std::size_t blocks = sums.block_owner.size();
  Vec3* torques = sums.torques.data();
  Vec3* fsum = p.force.data();
  Vec3* tsum = p.torque.data();
  const auto chunks = pair_chunks_for<Rolling>(prefetch);
  const bool write_prefetch = prefetch && write_prefetch_available();  // with the loop's prefetching
  const bool pass_in_loop = n < kPassFrom;
  const std::size_t parts = sums.parts();
  double* pair_seconds = sums.pair_seconds.data();
  double* particle_seconds = sums.particle_seconds.data();
  GatheredSums::PhaseClock* phase_clock = sums.phase_clock.data();

  // The shared particles of [i0, i1), each continued from its owner's sum over its pairs
  // in later parts, in ascending order. A pair apart holds zeros, and adding a zero changes
  // no sum (one started at +0 by additions never holds -0), so every such pair is added,
  // without a branch; a pair with a body its part does not own holds this step's loads
  // (write_back).
  const auto gather_shared = [=](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) {
      // Its pairs from here on keep their loads per pair: those of later parts, and those
      // of its own part that other threads took (GatheredSums::open_chunks).
      const bool summed = !shared[i] || continued[i] != kNotContinued;  // in the pair loop, by one part
      const std::uint32_t later = left_from(shared[i] && summed ? continued[i] : owner[i]);
      if (summed) {  // complete unless it has a pair among those taken
        const std::uint32_t s1 = by_second_offset[i + 1];
        if (off[i + 1] <= std::max(off[i], later) && !(s1 > by_second_offset[i] && by_second[s1 - 1] >= later))
          continue;
      }
      Vec3 f = fsum[i], t = tsum[i];
      std::uint32_t e = by_second_offset[i];
      while (e < by_second_offset[i + 1] && by_second[e] < later) ++e;
      for (; e < by_second_offset[i + 1]; ++e) {
        const std::uint32_t k = by_second[e];
        f += pair_force[k];
        t += torques[2 * k + 1];
      }
      for (std::uint32_t k = std::max(off[i], later); k < off[i + 1]; ++k) {
        f -= pair_force[k];
        t += torques[2 * k];
      }
      fsum[i] = f;
      tsum[i] = t;
    }
  };
  // This step's epoch marks the blocks claimed and the parts done (gathered_sums.h).
  if (++sums.epoch == 0) {
    sums.restart_epochs();
    sums.epoch = 1;
  }
  const std::uint32_t epoch = sums.epoch;
  std::uint32_t* claimed = sums.claimed.data();
  GatheredSums::PartDone* pairs_done = sums.pairs_done.data();
  const auto claim = [=](std::size_t c) {
    std::atomic_ref<std::uint32_t> word(claimed[c]);
    return word.load(std::memory_order_relaxed) != epoch && word.exchange(epoch, std::memory_order_relaxed) != epoch;
  };
  const auto all_pairs_done = [=] {
    for (std::size_t g = 0; g < parts; ++g)
      if (pairs_done[g].epoch.load(std::memory_order_acquire) != epoch) return false;
    return true;
  };
  const auto advance_block = [=](std::size_t c) {
    const std::size_t i0 = c * kParticleBlock, i1 = std::min(n, i0 + kParticleBlock);
    const std::uint8_t o = block_owner[c];
    if (o == kShared || left_from(o) < pair_cut[o + 1]) gather_shared(i0, i1);
    if (done.call) done.call(done.context, i0, i1);
  };

  // Each part's chunks open for this step (before the region: every thread sees them).
  for (std::size_t g = 0; g < parts; ++g) {
    // (Cuts fall on chunk starts, the last at the list's end; a part may be empty.)
    const std::uint64_t c0 = pair_cut[g] / kPairChunk;
    const std::uint64_t c1 = pair_cut[g + 1] > pair_cut[g] ? (pair_cut[g + 1] + kPairChunk - 1) / kPairChunk : c0;
    open_chunks[g].span.store(c0 << 32 | c1, std::memory_order_relaxed);
    progress[g].pairs.store(pair_cut[g], std::memory_order_relaxed);
  }
  // The chunk at the front of part g's span (its own thread), or at its back (another).
  // The front takes a quarter of what is open at once (at least one chunk): a locked
  // exchange per chunk cost 2-3 us per step (perf).
  const auto take_front = [=](std::size_t g) -> std::uint64_t {  // the chunk after those taken
    std::atomic<std::uint64_t>& span = open_chunks[g].span;
    std::uint64_t s = span.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = s >> 32, back = s & 0xffffffffu;
      if (front >= back) return front;
      const std::uint64_t to = front + std::max<std::uint64_t>(1, (back - front) / 4);
      if (span.compare_exchange_weak(s, to << 32 | back, std::memory_order_relaxed)) return to;
    }
  };
  // (Not below the part's steal floor: its own thread must pass those pairs.)
  const auto take_back = [=](std::size_t g, std::size_t& chunk) {
    std::atomic<std::uint64_t>& span = open_chunks[g].span;
    const std::uint64_t floor = (steal_floor[g] + kPairChunk - 1) / kPairChunk;
    std::uint64_t s = span.load(std::memory_order_relaxed);
    while ((s >> 32) < (s & 0xffffffffu) && (s & 0xffffffffu) > floor)
      if (span.compare_exchange_weak(s, s - 1, std::memory_order_relaxed)) {
        chunk = (s & 0xffffffffu) - 1;
        return true;
      }
    return false;
  };

#pragma omp parallel num_threads(threads)
  {
    Batch b;  // per thread, on its stack: the step allocates nothing
    start_batch(b, pairs);
    b.torques = torques;
    b.owner = owner;
    b.chunk_owned = sums.chunk_owned.data();
    b.continued = continued;
    b.write_prefetch = write_prefetch;
    const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
    const double t_start = omp_get_wtime();
    double waited = 0.0;  // on earlier parts' threads, for the particles this one continues
    std::uint64_t waits = 0;
    // The sums this thread's parts own: in their ranges, and owned from a later range.
    for (std::size_t g = me; g < parts; g += team) {
      for (std::size_t i = zero_cut[g]; i < zero_cut[g + 1]; ++i) {
        if (owner[i] != g) continue;
        fsum[i].setZero();
        tsum[i].setZero();
      }
      for (std::uint32_t e = zero_extra_offset[g]; e < zero_extra_offset[g + 1]; ++e) {
        fsum[zero_extra[e]].setZero();
        tsum[zero_extra[e]].setZero();
      }
    }
    for (std::size_t g = me; g < parts; g += team) {
      const double t0 = omp_get_wtime();
      b.part = static_cast<std::uint8_t>(g);
      PassedBlocks passed;
      if (done.call && pass_in_loop) {
        passed.done = done;
        passed.block_owner = block_owner;
        passed.claimed = claimed;
        passed.epoch = epoch;
        passed.part = b.part;
        passed.n = n;
        passed.next = zero_cut[g] / kParticleBlock;
        passed.end = std::min<std::size_t>(blocks, (zero_cut[g + 1] + kParticleBlock - 1) / kParticleBlock);
        passed.in_loop = true;
      }
      std::uint64_t upto = pair_cut[g] / kPairChunk;  // chunks below upto are this thread's
      const std::size_t left = pair_range<Rolling>(
          chunks, pair_cut[g], pair_cut[g + 1], true,
          [&](std::size_t k0) {
            // Its pairs below the batch's first lane are written back; the particles it
            // continues wait for the earlier parts' threads to pass theirs.
            publish(progress[g].pairs, static_cast<std::uint32_t>(b.n > 0 ? b.pair[0] : k0));
            const std::uint8_t o = wait_part[k0 / kPairChunk];
            if (o != kNotContinued && progress[o].pairs.load(std::memory_order_acquire) < wait_pairs[k0 / kPairChunk]) {
              const double w0 = omp_get_wtime();
              wait_for(progress[o].pairs, wait_pairs[k0 / kPairChunk]);
              waited += omp_get_wtime() - w0;
              ++waits;
            }
            if (k0 / kPairChunk < upto) return true;
            upto = take_front(g);
            return k0 / kPairChunk < upto;
          },
          b, mix, ratio_damping, cell, dt, record, pairs, p, chunk_sums, passed);
      publish(progress[g].pairs, static_cast<std::uint32_t>(left));
      if (left > pair_cut[g]) own_chunks[g] += (left + kPairChunk - 1) / kPairChunk - pair_cut[g] / kPairChunk;
      pair_seconds[g] += omp_get_wtime() - t0;
      pairs_done[g].epoch.store(epoch, std::memory_order_release);
    }
    // Then the other parts' chunks still open, from their backs, every load kept per pair
    // (no part owns a body here).
    const double t_steal = omp_get_wtime();
    std::uint64_t stolen = 0;
    b.part = kShared;
    PassedBlocks none;  // a taken chunk completes no particle
    for (std::size_t step = 1; step < parts; ++step) {
      const std::size_t g = (me + step) % parts;
      std::size_t c;
      while (take_back(g, c)) {
        const std::size_t k0 = std::max<std::size_t>(pair_cut[g], c * kPairChunk);
        const std::size_t k1 = std::min<std::size_t>(pair_cut[g + 1], (c + 1) * kPairChunk);
        pair_range<Rolling>(chunks, k0, k1, false, all_chunks, b, mix, ratio_damping, cell, dt,
                            record, pairs, p, chunk_sums, none);
        ++stolen;
      }
    }
    const double t_pairs = omp_get_wtime();
    // The blocks a part owns whole not passed in its loop (past the caches) are complete
    // once its pairs are: advanced while the other parts' pairs run.
    if (done.call) {
      for (std::size_t g = me; g < parts; g += team) {
        // Only below the chunks the others took, if they took any.
        const std::size_t c1 =
            left_from(g) < pair_cut[g + 1]
                ? first[left_from(g)] / kParticleBlock
                : std::min<std::size_t>(blocks, (zero_cut[g + 1] + kParticleBlock - 1) / kParticleBlock);
        for (std::size_t c = zero_cut[g] / kParticleBlock; c < c1 && !all_pairs_done(); ++c)
          if (block_owner[c] == g && claim(c)) advance_block(c);
      }
    }
    const double t_own = omp_get_wtime();
#pragma omp barrier
    // Every other block: this thread's run first, ascending, then the other runs from
    // their ends, where their own threads come last.
    const double t0 = omp_get_wtime();
    for (std::size_t step = 0; step < parts; ++step) {
      const std::size_t g = (me + step) % parts;
      const std::size_t c0 = particle_cut[g] / kParticleBlock;
      const std::size_t c1 = (particle_cut[g + 1] + kParticleBlock - 1) / kParticleBlock;
      if (step == 0) {
        for (std::size_t c = c0; c < c1; ++c)
          if (claim(c)) advance_block(c);
      } else {
        for (std::size_t c = c1; c > c0; --c)
          if (claim(c - 1)) advance_block(c - 1);
      }
    }
    if (me < parts) {
      const double t_end = omp_get_wtime();
      particle_seconds[me] += t_end - t0;
      GatheredSums::PhaseClock& clock = phase_clock[me];
      clock.pairs += t_pairs - t_start;
      clock.own_blocks += t_own - t_pairs;
      clock.wait += t0 - t_own;
      clock.claimed_blocks += t_end - t0;
      clock.stealing += t_pairs - t_steal;
      clock.chunks_taken += stolen;
      clock.continued_wait += waited;
      clock.continued_waits += waits;
      ++clock.steps;
    }
  }
  if (++sums.steps_timed == kRebalanceSteps) sums.rebalance(pairs);
}

}  // namespace

EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell_in, const ContactModel& model, double dt,
                                    PairList& pairs, GatheredSums& sums, std::vector<EnergyIncrement>& chunks,
                                    int threads, bool record_pair_forces, RangeDone done, PairPrefetch prefetch) {
  const PairMixing mix(model);
  const bool fetch = prefetch == PairPrefetch::by_size ? p.size() >= kPrefetchFrom : prefetch == PairPrefetch::on;
  const PeriodicCell cell = cell_in;
  const std::size_t nchunks = (pairs.size() + kPairChunk - 1) / kPairChunk;
  if (chunks.size() < nchunks) chunks.resize(nchunks);
  const bool rolling = model.rolling_resistance;
  if (threads <= 1 || sums.parts() < 2) {
    if (rolling)
      serial_pair_forces<true>(p, cell, mix, dt, pairs, chunks.data(), record_pair_forces, done, fetch);
    else
      serial_pair_forces<false>(p, cell, mix, dt, pairs, chunks.data(), record_pair_forces, done, fetch);
  } else if (rolling) {
    gathered_pair_forces<true>(p, cell, mix, dt, pairs, sums, chunks.data(), threads, record_pair_forces, done, fetch);
  } else {
    gathered_pair_forces<false>(p, cell, mix, dt, pairs, sums, chunks.data(), threads, record_pair_forces, done,
                                fetch);
  }
  // The chunks' sums in chunk order: the same total whoever computed each chunk.
  EnergyIncrement total;
  for (std::size_t c = 0; c < nchunks; ++c) total += chunks[c];
  return total;
}

EnergyIncrement compute_wall_forces(const Particles& p, const std::vector<Wall>& walls, const ContactModel& model,
                                    double dt, WallContactList& contacts, std::vector<WallLoad>& loads) {
  EnergyIncrement sum;
  for (auto& l : loads) l = WallLoad{};
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::uint32_t i = contacts.particle[k];
    const Wall& wall = walls[contacts.wall[k]];
    const double ri = p.radius[i];
    const WallGap g = wall_gap(wall, p.position[i]);
    const Vec3& point = g.point;
    if (g.gap >= ri || !g.in_front) {
      contacts.state[k] = 0;
      contacts.history[k] = contact::History{};
      contacts.force[k].setZero();
      contacts.torque[k].setZero();
      contacts.point[k] = point;
      continue;
    }
    // Body 1 = the particle, body 2 = the wall.
    contact::Kinematics kin;
    kin.normal = g.normal;  // from ball to wall
    kin.overlap = ri - g.gap;
    kin.dt = dt;
    const Vec3 arm = point - p.position[i];
    const Vec3 vwall = wall.velocity_at(point);
    kin.relative_velocity = vwall - (p.velocity[i] + p.angular_velocity[i].cross(arm));
    kin.relative_spin = p.angular_velocity[i] - wall.angular_velocity;
    const contact::Params prm =
        ball_wall_params(model, ri, p.mass[i], p.rolling_friction[i], wall.friction, wall.rolling_friction);
    const contact::Outcome o = contact::evaluate(prm, kin, contacts.history[k]);
    contacts.history[k] = o.history;
    const Vec3 f_particle = -o.force;
    contacts.force[k] = f_particle;
    contacts.torque[k] = arm.cross(f_particle) + o.rolling_moment;
    contacts.point[k] = point;
    contacts.state[k] = static_cast<std::uint8_t>(kTouching | (o.sliding ? kSliding : 0) |
                                                  (o.rolling_slip ? kRollingSlip : 0));
    WallLoad& load = loads[contacts.wall[k]];
    load.force += o.force;
    load.torque += (point - wall.hinge).cross(o.force) - o.rolling_moment;
    ++load.contacts;
    sum.friction += o.slip_dissipation;
    sum.rolling += o.rolling_dissipation;
    sum.dashpot += o.dashpot_dissipation;
    sum.boundary += (f_particle.dot(vwall) + o.rolling_moment.dot(wall.angular_velocity)) * dt;
  }
  return sum;
}

}  // namespace shearlab::engine
