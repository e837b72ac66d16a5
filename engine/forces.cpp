#include "engine/forces.h"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "engine/contact/lane_vec.h"
#include "engine/contact/law.h"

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

// Software prefetch in the pair loop, for lists past the caches: with 135,000 particles
// (110 MB) the loop waited on the second particle's data and the pair's history (perf:
// the first loads of each), and prefetching them kPrefetch pairs ahead ran 15-20 % faster
// (`shearlab bench --tile 3`); with 5,000 (4 MB, mostly in the core's 2 MB L2 and the L3
// slice next to it) the same prefetches cost 2-3 %. So they are on above kPrefetchFrom.
constexpr std::size_t kPrefetch = 16;
constexpr std::size_t kPrefetchFrom = 20000;  // particles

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
  // A lane's index into the crossing loads (crossing_chunk, threaded runs), and crossing
  // pairs computed before whose loads go in before lane side_lane[e] (pair_range).
  alignas(64) std::uint32_t lane_load[kLanes];
  int ns = 0;
  alignas(64) std::uint32_t side_pair[kLanes], side_load[kLanes], side_lane[kLanes], side_chunk[kLanes];
  // The energy chunks whose pairs are in the batch: lanes [seg_start[g], next start)
  // belong to chunk seg_chunk[g] (its energies go to that chunk's sum).
  int nseg = 0;
  alignas(64) std::uint32_t seg_chunk[kLanes], seg_start[kLanes];
  // The chunk in which this thread's range begins, if it begins inside one: an earlier
  // range sums that chunk's first part, so this range's part is kept in order in
  // `deferred` and continued after the loop (the one-thread sum, to the bit).
  std::uint32_t deferred_chunk = 0xffffffffu;
  DeferredEnergy* deferred = nullptr;
  std::uint32_t ndeferred = 0;
  // Screening (contacts.h): the pairs' approach bound and reach this step, and the pairs of
  // one chunk that are screened (in ascending order).
  double approach = 0.0, reach = 0.0;
  alignas(64) std::uint32_t screened[kPairChunk];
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
      Vec3 *__restrict pair_force, double *__restrict screen_at
#define SHEARLAB_PAIR_ARGS first, second, image, history, state, pair_force, screen_at
#define SHEARLAB_PARTICLE_ARRAYS                                                                   \
  const Vec3 *__restrict x, const Vec3 *__restrict v, const Vec3 *__restrict w,                    \
      const double *__restrict r, const double *__restrict mass, const double *__restrict mu_r
#define SHEARLAB_PARTICLE_ARGS x, v, w, r, mass, mu_r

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

// One pair's energies: summed into its chunk's running sums, or kept for later (deferred).
SHEARLAB_INLINE void add_energy(Batch& b, bool defer, double slip, double roll, double dash, bool has_boundary,
                                double boundary_term, double& friction, double& rolling, double& dashpot,
                                double& boundary) {
  if (defer) {
    b.deferred[b.ndeferred++] = DeferredEnergy{slip, roll, dash, boundary_term, has_boundary};
    return;
  }
  friction += slip;
  rolling += roll;
  dashpot += dash;
  if (has_boundary) boundary -= boundary_term;
}

// A crossing pair's loads on its first body, as the one-thread loop adds them.
SHEARLAB_INLINE void add_crossing(Batch& b, int e, bool defer, const PeriodicCell& cell, double dt,
                                  const std::uint32_t* __restrict first, const Image* __restrict image,
                                  const Vec3* __restrict pair_force, const CrossingLoad* __restrict load,
                                  Vec3* __restrict fsum, Vec3* __restrict tsum, double& friction, double& rolling,
                                  double& dashpot, double& boundary) {
  const std::uint32_t k = b.side_pair[e];
  const CrossingLoad& q = load[b.side_load[e]];
  const Vec3 f = pair_force[k];
  const std::uint32_t i = first[k];
  fsum[i] -= f;
  tsum[i] += q.torque_first;
  const Image im = image[k];
  const bool hb = im[2] != 0;
  add_energy(b, defer, q.slip, q.rolling, q.dashpot, hb, hb ? f.dot(cell.image_velocity(im)) * dt : 0.0, friction,
             rolling, dashpot, boundary);
}

// The same for a crossing pair at the end of an earlier chunk of the batch (whose sums
// are already stored).
SHEARLAB_INLINE void add_crossing_to(Batch& b, int e, const PeriodicCell& cell, double dt,
                                     const std::uint32_t* __restrict first, const Image* __restrict image,
                                     const Vec3* __restrict pair_force, const CrossingLoad* __restrict load,
                                     Vec3* __restrict fsum, Vec3* __restrict tsum, EnergyIncrement* __restrict energy) {
  EnergyIncrement& en = energy[b.side_chunk[e]];
  add_crossing(b, e, b.side_chunk[e] == b.deferred_chunk, cell, dt, first, image, pair_force, load, fsum, tsum,
               en.friction, en.rolling, en.dashpot, en.boundary);
}

// Pass 3 for the lanes of one batch: history, state, the sums into the particles in
// ascending pair order, and the energies in the same order. With Crossing, the batch also
// holds crossing pairs computed before (side entries): their loads on the first body go
// in at their place in that order.
template <bool Rolling>
SHEARLAB_INLINE void write_back(Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell,
                                double dt, bool record, SHEARLAB_PAIR_ARRAYS, const CrossingLoad* __restrict load,
                                Vec3* __restrict fsum, Vec3* __restrict tsum, EnergyIncrement* __restrict energy) {
  (void)screen_at;  // touching pairs keep their mark
  evaluate_batch<Rolling>(b, mix, ratio_damping, dt);
  int s = 0;
  // The energies, chunk by chunk: a chunk's running sum is continued from where the last
  // batch left it, so each chunk sums its pairs in ascending order whatever the batches.
  for (int g = 0; g < b.nseg; ++g) {
    const std::uint32_t chunk = b.seg_chunk[g];
    const bool defer = chunk == b.deferred_chunk;
    const int c_end = g + 1 < b.nseg ? static_cast<int>(b.seg_start[g + 1]) : b.n;
    double friction = energy[chunk].friction, rolling = energy[chunk].rolling, dashpot = energy[chunk].dashpot,
           boundary = energy[chunk].boundary;
    for (int c = static_cast<int>(b.seg_start[g]); c < c_end; ++c) {
      for (; s < b.ns && b.side_lane[s] == static_cast<std::uint32_t>(c); ++s) {
        if (b.side_chunk[s] == chunk)
          add_crossing(b, s, defer, cell, dt, first, image, pair_force, load, fsum, tsum, friction, rolling, dashpot,
                       boundary);
        else
          add_crossing_to(b, s, cell, dt, first, image, pair_force, load, fsum, tsum, energy);
      }
      const std::uint32_t k = b.pair[c];
      if (b.large_turn[c] != 0.0) redo_exact<Rolling>(b, c, mix, ratio_damping, dt, history[k]);
      store_history(b, c, history, state);
      const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
      if (record) pair_force[k] = f;
      const std::uint32_t i = first[k], j = second[k];
      fsum[i] -= f;
      tsum[i] += Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
      fsum[j] += f;
      tsum[j] += Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
      // Work of the sheared boundary: the image moves with the shear velocity.
      const Image im = image[k];
      const bool hb = im[2] != 0;
      add_energy(b, defer, b.slip[c], b.roll[c], b.dash[c], hb, hb ? f.dot(cell.image_velocity(im)) * dt : 0.0,
                 friction, rolling, dashpot, boundary);
    }
    if (!defer) energy[chunk] = EnergyIncrement{friction, rolling, dashpot, boundary};
  }
  for (; s < b.ns; ++s) add_crossing_to(b, s, cell, dt, first, image, pair_force, load, fsum, tsum, energy);
  // The next batch starts in the chunk where this one ended.
  if (b.nseg > 0) {
    b.seg_chunk[0] = b.seg_chunk[b.nseg - 1];
    b.seg_start[0] = 0;
    b.nseg = 1;
  }
  b.n = 0;
  b.ns = 0;
}

// Pass 1 for one pair: a touching pair's data into the next lane.
SHEARLAB_INLINE void fill_lane(Batch& b, std::uint32_t k, std::uint32_t i, std::uint32_t j, const Vec3& d,
                               double dist2, bool imaged, const Image& im, const PeriodicCell& cell,
                               const contact::History& h, SHEARLAB_PARTICLE_ARRAYS) {
  const int l = b.n++;
  b.pair[l] = k;
  b.dx[l] = d.x(), b.dy[l] = d.y(), b.dz[l] = d.z();
  b.dist2[l] = dist2;
  b.ri[l] = r[i], b.rj[l] = r[j];
  b.mi[l] = mass[i], b.mj[l] = mass[j];
  b.mui[l] = mu_r[i], b.muj[l] = mu_r[j];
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

// Pass 1 for a pair found apart: the contact (and its memory) ends, as in PFC and LAMMPS.
// A pair that was apart already holds zeros and is not written again. (The screening
// itself is written out in each loop: through a helper returning the separation by
// reference, the loop ran 3.6 more instructions per pair, counted with callgrind.)
SHEARLAB_INLINE void end_contact(std::size_t k, contact::History* __restrict history, std::uint8_t* __restrict state,
                                 Vec3* __restrict pair_force) {
  if (state[k] == 0) return;
  state[k] = 0;
  history[k] = contact::History{};
  pair_force[k] = Vec3::Zero();  // also when not recording: apart means zero
}

// The same, and the pair is not screened again until the approach bound has grown by its
// gap (capped where the bound stops holding: contacts.h), less a margin far above the
// round-off of the gap and of the bound's sums (1e-16 relative).
SHEARLAB_INLINE void found_apart(const Batch& b, std::size_t k, double dist2, double rsum,
                                 contact::History* __restrict history, std::uint8_t* __restrict state,
                                 Vec3* __restrict pair_force, double* __restrict screen_at) {
  end_contact(k, history, state, pair_force);
  const double gap = std::min(std::sqrt(dist2), b.reach) - rsum;
  screen_at[k] = b.approach + std::max(0.0, gap * (1.0 - 1e-6) - 1e-10 * b.reach);
}

// The pairs of [k0, k1) to screen this step, into b.screened; with Crossing, also every
// pair whose second body is at or beyond range_end (pair_range counts those).
template <bool Crossing>
SHEARLAB_INLINE std::size_t pairs_to_screen(Batch& b, std::size_t k0, std::size_t k1, std::uint32_t range_end,
                                            const std::uint32_t* __restrict second,
                                            const double* __restrict screen_at) {
  // Branch-free: the outcome is close to a coin toss per pair (about half are apart), and
  // the loop that follows then sees nearly only touching pairs, a branch it predicts.
  std::size_t n = 0;
  const double a = b.approach;
  for (std::size_t k = k0; k < k1; ++k) {
    b.screened[n] = static_cast<std::uint32_t>(k);
    bool due = screen_at[k] <= a;
    if constexpr (Crossing) due = due | (second[k] >= range_end);
    n += due ? 1 : 0;
  }
  return n;
}

// Passes 1 to 3 over one thread's range of pairs [k_begin, k_end) (those of its
// particles), the energies into the sums of the fixed chunks of kPairChunk pairs (those of
// the one-thread loop). Batches run on across chunks. A pair whose second body is at or
// beyond range_end was computed before (crossing_chunk): it only adds its stored loads on
// the first body; `cursor` counts those pairs (their index into `load`).
template <bool Rolling, bool Prefetch>
void pair_range(std::size_t k_begin, std::size_t k_end, std::uint32_t range_end, std::uint32_t cursor, Batch& b,
                const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell, double dt, bool record,
                SHEARLAB_PAIR_ARRAYS, const CrossingLoad* __restrict load, SHEARLAB_PARTICLE_ARRAYS,
                Vec3* __restrict fsum, Vec3* __restrict tsum, EnergyIncrement* __restrict energy) {
  b.n = 0;
  b.ns = 0;
  b.nseg = 0;
  b.ndeferred = 0;
  b.deferred_chunk = k_begin % kPairChunk != 0 ? static_cast<std::uint32_t>(k_begin / kPairChunk) : 0xffffffffu;
  // Pairs may cross into later ranges only in threaded runs (load is null only where none do).
  const bool crossing = load != nullptr;
  for (std::size_t c = k_begin / kPairChunk; c * kPairChunk < k_end; ++c) {
    const std::uint32_t chunk = static_cast<std::uint32_t>(c);
    if (chunk != b.deferred_chunk) energy[c] = EnergyIncrement{};
    if (b.nseg == kLanes)  // many chunks without touching pairs in a row
      write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum, tsum, energy);
    b.seg_chunk[b.nseg] = chunk;
    b.seg_start[b.nseg] = static_cast<std::uint32_t>(b.n);
    ++b.nseg;
    const std::size_t k0 = std::max(k_begin, c * kPairChunk), k1 = std::min(k_end, (c + 1) * kPairChunk);
    const std::size_t ns = crossing ? pairs_to_screen<true>(b, k0, k1, range_end, second, screen_at)
                                    : pairs_to_screen<false>(b, k0, k1, range_end, second, screen_at);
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
        __builtin_prefetch(&r[jp]);
        __builtin_prefetch(&mass[jp]);
        __builtin_prefetch(&mu_r[jp]);
        __builtin_prefetch(&fsum[jp], 1);
        __builtin_prefetch(&tsum[jp], 1);
        __builtin_prefetch(&history[b.screened[std::min(a + 2 * kPrefetch, ns - 1)]], 1);
      }
      if (j >= range_end) {
        const std::uint32_t q = cursor++;
        if (state[k] & kTouching) {
          const int e = b.ns++;
          b.side_pair[e] = static_cast<std::uint32_t>(k);
          b.side_load[e] = q;
          b.side_lane[e] = static_cast<std::uint32_t>(b.n);
          b.side_chunk[e] = chunk;
          if (b.ns == kLanes)
            write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum, tsum, energy);
        }
        continue;
      }
      const Image im = image[k];
      const bool imaged = (im[0] | im[1] | im[2]) != 0;
      const Vec3 shift = imaged ? cell.image_shift(im) : Vec3(Vec3::Zero());
      const Vec3 d = x[j] + shift - x[i];
      const double rsum = r[i] + r[j];
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum) {
        found_apart(b, k, dist2, rsum, history, state, pair_force, screen_at);
        continue;
      }
      fill_lane(b, static_cast<std::uint32_t>(k), i, j, d, dist2, imaged, im, cell, history[k],
                SHEARLAB_PARTICLE_ARGS);
      if (b.n == kLanes)
        write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum, tsum, energy);
    }
  }
  write_back<Rolling>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum, tsum, energy);
}

// The pair loop for a run of n particles: with prefetching past the caches (kPrefetchFrom).
template <bool Rolling>
auto pair_range_for(std::size_t n) {
  return n >= kPrefetchFrom ? pair_range<Rolling, true> : pair_range<Rolling, false>;
}

template <bool Rolling>
SHEARLAB_INLINE void store_crossing(Batch& b, const PairMixing& mix, bool ratio_damping, double dt,
                                    contact::History* __restrict history, std::uint8_t* __restrict state,
                                    Vec3* __restrict pair_force, CrossingLoad* __restrict load) {
  evaluate_batch<Rolling>(b, mix, ratio_damping, dt);
  for (int c = 0; c < b.n; ++c) {
    if (b.large_turn[c] != 0.0) redo_exact<Rolling>(b, c, mix, ratio_damping, dt, history[b.pair[c]]);
    store_history(b, c, history, state);
    pair_force[b.pair[c]] = Vec3(b.fx[c], b.fy[c], b.fz[c]);
    CrossingLoad& out = load[b.lane_load[c]];
    out.torque_first = Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
    out.torque_second = Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
    out.slip = b.slip[c];
    out.rolling = b.roll[c];
    out.dashpot = b.dash[c];
  }
  b.n = 0;
}

// The crossing pairs [q0, q1) of a threaded run: passes 1 and 2, and their results kept
// (history, state, force, and the rest of their loads in `load`) for pair_range to add.
template <bool Rolling>
void crossing_chunk(std::size_t q0, std::size_t q1, const std::uint32_t* __restrict crossing, Batch& b,
                    const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell, double dt,
                    SHEARLAB_PAIR_ARRAYS, CrossingLoad* __restrict load, SHEARLAB_PARTICLE_ARRAYS) {
  b.n = 0;
  for (std::size_t q = q0; q < q1; ++q) {
    const std::uint32_t k = crossing[q];
    if (screen_at[k] > b.approach) continue;  // apart, and cannot have closed yet
    const std::uint32_t i = first[k];
    const std::uint32_t j = second[k];
    const Image im = image[k];
    const bool imaged = (im[0] | im[1] | im[2]) != 0;
    const Vec3 shift = imaged ? cell.image_shift(im) : Vec3(Vec3::Zero());
    const Vec3 d = x[j] + shift - x[i];
    const double rsum = r[i] + r[j];
    const double dist2 = d.squaredNorm();
    if (dist2 >= rsum * rsum) {
      found_apart(b, k, dist2, rsum, history, state, pair_force, screen_at);
      continue;
    }
    b.lane_load[b.n] = static_cast<std::uint32_t>(q);
    fill_lane(b, k, i, j, d, dist2, imaged, im, cell, history[k], SHEARLAB_PARTICLE_ARGS);
    if (b.n == kLanes) store_crossing<Rolling>(b, mix, ratio_damping, dt, history, state, pair_force, load);
  }
  store_crossing<Rolling>(b, mix, ratio_damping, dt, history, state, pair_force, load);
}

// One thread: the whole list as a single range (nothing crosses, nothing is deferred).
template <bool Rolling>
EnergyIncrement serial_pair_forces(Particles& p, const PeriodicCell& cell, const PairMixing& mix, double dt,
                                   PairList& pairs, EnergyIncrement* chunk_sums, bool record) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i].setZero();
    p.torque[i].setZero();
  }
  Batch b;  // on the stack: the step allocates nothing
  b.approach = pairs.approach;
  b.reach = pairs.reach;
  auto range = pair_range_for<Rolling>(n);
  range(0, pairs.size(), static_cast<std::uint32_t>(n), 0, b, mix, mix.ratio_damping(), cell, dt, record,
        pairs.first.data(), pairs.second.data(), pairs.image.data(), pairs.history.data(), pairs.state.data(),
        pairs.force.data(), pairs.screen_at.data(), nullptr, p.position.data(), p.velocity.data(), p.angular_velocity.data(),
        p.radius.data(), p.mass.data(), p.rolling_friction.data(), p.force.data(), p.torque.data(), chunk_sums);
  EnergyIncrement total;
  for (std::size_t c = 0; c < (pairs.size() + kPairChunk - 1) / kPairChunk; ++c) total += chunk_sums[c];
  return total;
}

// More threads (thread_ranges.h): the crossing pairs first, shared out dynamically; then
// each range sums into its own particles what crosses into it and its own pairs, block by
// block. Every particle's sum, and every block's energy sum, is in the one-thread order.
template <bool Rolling>
EnergyIncrement threaded_pair_forces(Particles& p, const PeriodicCell& cell, const PairMixing& mix, double dt,
                                     PairList& pairs, ThreadRanges& ranges, EnergyIncrement* chunk_sums,
                                     int threads, bool record) {
  constexpr std::size_t kSlice = 256;  // crossing pairs per task
  const bool ratio_damping = mix.ratio_damping();
  const std::size_t nranges = ranges.ranges();
  const std::size_t nchunks = (pairs.size() + kPairChunk - 1) / kPairChunk;
  const std::size_t ncross = ranges.crossing.size();
  const std::size_t nslices = (ncross + kSlice - 1) / kSlice;
  const std::uint32_t* first = pairs.first.data();
  const std::uint32_t* second = pairs.second.data();
  const Image* image = pairs.image.data();
  contact::History* history = pairs.history.data();
  std::uint8_t* state = pairs.state.data();
  Vec3* pair_force = pairs.force.data();
  double* screen_at = pairs.screen_at.data();
  const std::uint32_t* off = pairs.first_offset.data();
  const std::uint32_t* crossing = ranges.crossing.data();
  const std::uint32_t* begin = ranges.begin.data();
  const std::uint32_t* crossing_offset = ranges.crossing_offset.data();
  const std::uint32_t* incoming_offset = ranges.incoming_offset.data();
  const std::uint32_t* incoming = ranges.incoming.data();
  CrossingLoad* load = ranges.load.data();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angular_velocity.data();
  const double* r = p.radius.data();
  const double* mass = p.mass.data();
  const double* mu_r = p.rolling_friction.data();
  Vec3* fsum = p.force.data();
  Vec3* tsum = p.torque.data();

#pragma omp parallel num_threads(threads)
  {
    Batch b;  // per thread, on its stack: the step allocates nothing
    b.approach = pairs.approach;
    b.reach = pairs.reach;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t s = 0; s < nslices; ++s)
      crossing_chunk<Rolling>(s * kSlice, std::min(ncross, (s + 1) * kSlice), crossing, b, mix, ratio_damping, cell,
                              dt, first, second, image, history, state, pair_force, screen_at, load, x, v, w, r, mass, mu_r);
    // (the implied barrier: every crossing pair is done)
    const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
    for (std::size_t g = static_cast<std::size_t>(omp_get_thread_num()); g < nranges; g += team) {
      const std::uint32_t i0 = begin[g], i1 = begin[g + 1];
      for (std::uint32_t i = i0; i < i1; ++i) {
        fsum[i].setZero();
        tsum[i].setZero();
      }
      for (std::uint32_t e = incoming_offset[g]; e < incoming_offset[g + 1]; ++e) {
        const std::uint32_t q = incoming[e];
        const std::uint32_t k = crossing[q];
        if (!(state[k] & kTouching)) continue;
        const std::uint32_t j = second[k];
        fsum[j] += pair_force[k];
        tsum[j] += load[q].torque_second;
      }
      b.deferred = ranges.deferred.data() + g * kPairChunk;
      auto range = pair_range_for<Rolling>(p.size());
      range(off[i0], off[i1], i1, crossing_offset[g], b, mix, ratio_damping, cell, dt, record, first, second, image,
            history, state, pair_force, screen_at, load, x, v, w, r, mass, mu_r, fsum, tsum, chunk_sums);
      ranges.deferred_count[g] = b.ndeferred;
    }
  }
  // Each range that began inside a chunk continues that chunk's sum, in range order.
  for (std::size_t g = 1; g < nranges; ++g) {
    const std::size_t k = off[begin[g]];
    if (k % kPairChunk == 0 || ranges.deferred_count[g] == 0) continue;
    EnergyIncrement& e = chunk_sums[k / kPairChunk];
    const DeferredEnergy* d = ranges.deferred.data() + g * kPairChunk;
    for (std::uint32_t t = 0; t < ranges.deferred_count[g]; ++t) {
      e.friction += d[t].slip;
      e.rolling += d[t].rolling;
      e.dashpot += d[t].dashpot;
      if (d[t].has_boundary) e.boundary -= d[t].boundary_term;
    }
  }
  EnergyIncrement total;
  for (std::size_t c = 0; c < nchunks; ++c) total += chunk_sums[c];
  return total;
}

}  // namespace

EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell_in, const ContactModel& model, double dt,
                                    PairList& pairs, ThreadRanges& ranges, std::vector<EnergyIncrement>& chunks,
                                    int threads, bool record_pair_forces) {
  const PairMixing mix(model);
  const PeriodicCell cell = cell_in;
  const std::size_t nchunks = (pairs.size() + kPairChunk - 1) / kPairChunk;
  if (chunks.size() < nchunks) chunks.resize(nchunks);
  const bool rolling = model.rolling_resistance;
  if (threads <= 1 || ranges.ranges() < 2)
    return rolling ? serial_pair_forces<true>(p, cell, mix, dt, pairs, chunks.data(), record_pair_forces)
                   : serial_pair_forces<false>(p, cell, mix, dt, pairs, chunks.data(), record_pair_forces);
  return rolling
             ? threaded_pair_forces<true>(p, cell, mix, dt, pairs, ranges, chunks.data(), threads, record_pair_forces)
             : threaded_pair_forces<false>(p, cell, mix, dt, pairs, ranges, chunks.data(), threads,
                                           record_pair_forces);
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
