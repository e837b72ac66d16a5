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

struct Batch {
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
  // Threaded runs: a lane's index into the crossing loads (crossing_chunk), and crossing
  // pairs computed before whose loads go in before lane side_lane[e] (pair_chunk).
  alignas(64) std::uint32_t lane_load[kLanes];
  int ns = 0;
  alignas(64) std::uint32_t side_pair[kLanes], side_load[kLanes], side_lane[kLanes];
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

// Compiled twice: for CPUs with AVX2 (4 lanes) and for any x86-64 (SSE2, 2 lanes); the
// loader picks one at start-up. Lane arithmetic is IEEE either way and nothing is
// contracted into FMAs (CMakeLists.txt), so both give the same bits.
#define SHEARLAB_LANES_CLONES [[gnu::target_clones("avx2", "default")]]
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
      Vec3 *__restrict pair_force
#define SHEARLAB_PAIR_ARGS first, second, image, history, state, pair_force
#define SHEARLAB_PARTICLE_ARRAYS                                                                   \
  const Vec3 *__restrict x, const Vec3 *__restrict v, const Vec3 *__restrict w,                    \
      const double *__restrict r, const double *__restrict mass, const double *__restrict mu_r
#define SHEARLAB_PARTICLE_ARGS x, v, w, r, mass, mu_r

// Pass 2 and the rare redo: the law over the batch's lanes, a large turn of the contact
// plane redone with the exact rescale.
template <bool Rolling>
SHEARLAB_INLINE void evaluate_all(Batch& b, const PairMixing& mix, bool ratio_damping, double dt,
                                  const contact::History* __restrict history) {
  evaluate_batch<Rolling>(b, mix, ratio_damping, dt);
  for (int c = 0; c < b.n; ++c) {
    if (b.large_turn[c] == 0.0) continue;
    const contact::History& h = history[b.pair[c]];
    b.sx[c] = h.shear_force.x(), b.sy[c] = h.shear_force.y(), b.sz[c] = h.shear_force.z();
    b.mx[c] = h.rolling_moment.x(), b.my[c] = h.rolling_moment.y(), b.mz[c] = h.rolling_moment.z();
    if (ratio_damping)
      evaluate_lane<Rolling, true, true>(b, c, mix, dt);
    else
      evaluate_lane<Rolling, false, true>(b, c, mix, dt);
  }
}

SHEARLAB_INLINE void store_history(const Batch& b, int c, contact::History* __restrict history,
                                   std::uint8_t* __restrict state) {
  const std::uint32_t k = b.pair[c];
  history[k].shear_force = Vec3(b.sx[c], b.sy[c], b.sz[c]);
  history[k].rolling_moment = Vec3(b.mx[c], b.my[c], b.mz[c]);
  state[k] = static_cast<std::uint8_t>(kTouching | (b.sliding[c] != 0.0 ? kSliding : 0) |
                                       (b.rolling_slip[c] != 0.0 ? kRollingSlip : 0));
}

// A crossing pair's loads on its first body, as the one-thread loop adds them.
SHEARLAB_INLINE void add_crossing(const Batch& b, int e, const PeriodicCell& cell, double dt,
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
  friction += q.slip;
  rolling += q.rolling;
  dashpot += q.dashpot;
  const Image im = image[k];
  if (im[2] != 0) boundary -= f.dot(cell.image_velocity(im)) * dt;
}

// Pass 3 for the lanes of one batch: history, state, the sums into the particles in
// ascending pair order, and the energies in the same order. With Crossing, the batch also
// holds crossing pairs computed before (side entries): their loads on the first body go
// in at their place in that order.
template <bool Rolling, bool Crossing>
SHEARLAB_INLINE void write_back(Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell,
                                double dt, bool record, SHEARLAB_PAIR_ARRAYS, const CrossingLoad* __restrict load,
                                Vec3* __restrict fsum, Vec3* __restrict tsum, EnergyIncrement& energy) {
  evaluate_all<Rolling>(b, mix, ratio_damping, dt, history);
  double friction = energy.friction, rolling = energy.rolling, dashpot = energy.dashpot, boundary = energy.boundary;
  int s = 0;
  for (int c = 0; c < b.n; ++c) {
    if constexpr (Crossing)
      for (; s < b.ns && b.side_lane[s] == static_cast<std::uint32_t>(c); ++s)
        add_crossing(b, s, cell, dt, first, image, pair_force, load, fsum, tsum, friction, rolling, dashpot, boundary);
    const std::uint32_t k = b.pair[c];
    store_history(b, c, history, state);
    const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
    if (record) pair_force[k] = f;
    const std::uint32_t i = first[k], j = second[k];
    fsum[i] -= f;
    tsum[i] += Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
    fsum[j] += f;
    tsum[j] += Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
    friction += b.slip[c];
    rolling += b.roll[c];
    dashpot += b.dash[c];
    // Work of the sheared boundary: the image moves with the shear velocity.
    const Image im = image[k];
    if (im[2] != 0) boundary -= f.dot(cell.image_velocity(im)) * dt;
  }
  if constexpr (Crossing)
    for (; s < b.ns; ++s)
      add_crossing(b, s, cell, dt, first, image, pair_force, load, fsum, tsum, friction, rolling, dashpot, boundary);
  energy.friction = friction, energy.rolling = rolling, energy.dashpot = dashpot, energy.boundary = boundary;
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

// Pass 1 for one pair: true if it touches (then the caller fills a lane with d, dist2).
// A pair that has come apart ends its contact (and its memory), as in PFC and LAMMPS; a
// pair that was apart already holds zeros and is not written again.
SHEARLAB_INLINE bool screen(std::uint32_t k, std::uint32_t i, std::uint32_t j, const Image& im, bool& imaged,
                            const PeriodicCell& cell, const Vec3* __restrict x, const double* __restrict r,
                            contact::History* __restrict history, std::uint8_t* __restrict state,
                            Vec3* __restrict pair_force, Vec3& d, double& dist2) {
  imaged = (im[0] | im[1] | im[2]) != 0;
  const Vec3 shift = imaged ? cell.image_shift(im) : Vec3(Vec3::Zero());
  d = x[j] + shift - x[i];
  const double rsum = r[i] + r[j];
  dist2 = d.squaredNorm();
  if (dist2 < rsum * rsum) return true;
  if (state[k] != 0) {
    state[k] = 0;
    history[k] = contact::History{};
    pair_force[k] = Vec3::Zero();  // also when not recording: apart means zero
  }
  return false;
}

// Passes 1 to 3 over the pairs [k0, k1) (the pairs of one block of particles), with the
// energy sums of the block. With Crossing, a pair whose second body is at or beyond
// range_end was computed before (crossing_pairs): it only adds its stored loads on the
// first body; `cursor` counts those pairs (their index into `load`).
template <bool Rolling, bool Crossing>
EnergyIncrement pair_chunk(std::size_t k0, std::size_t k1, std::uint32_t range_end, std::uint32_t& cursor,
                           Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell, double dt,
                           bool record, SHEARLAB_PAIR_ARRAYS, const CrossingLoad* __restrict load,
                           SHEARLAB_PARTICLE_ARRAYS, Vec3* __restrict fsum, Vec3* __restrict tsum) {
  EnergyIncrement sum;
  b.n = 0;
  b.ns = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = first[k];
    const std::uint32_t j = second[k];
    if constexpr (Crossing) {
      if (j >= range_end) {
        const std::uint32_t q = cursor++;
        if (state[k] & kTouching) {
          const int e = b.ns++;
          b.side_pair[e] = static_cast<std::uint32_t>(k);
          b.side_load[e] = q;
          b.side_lane[e] = static_cast<std::uint32_t>(b.n);
          if (b.ns == kLanes)
            write_back<Rolling, Crossing>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum,
                                          tsum, sum);
        }
        continue;
      }
    }
    const Image im = image[k];
    bool imaged = false;
    Vec3 d;
    double dist2 = 0.0;
    if (!screen(static_cast<std::uint32_t>(k), i, j, im, imaged, cell, x, r, history, state, pair_force, d, dist2))
      continue;
    fill_lane(b, static_cast<std::uint32_t>(k), i, j, d, dist2, imaged, im, cell, history[k], SHEARLAB_PARTICLE_ARGS);
    if (b.n == kLanes)
      write_back<Rolling, Crossing>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum, tsum,
                                    sum);
  }
  write_back<Rolling, Crossing>(b, mix, ratio_damping, cell, dt, record, SHEARLAB_PAIR_ARGS, load, fsum, tsum, sum);
  return sum;
}

template <bool Rolling>
SHEARLAB_INLINE void store_crossing(Batch& b, const PairMixing& mix, bool ratio_damping, double dt,
                                    contact::History* __restrict history, std::uint8_t* __restrict state,
                                    Vec3* __restrict pair_force, CrossingLoad* __restrict load) {
  evaluate_all<Rolling>(b, mix, ratio_damping, dt, history);
  for (int c = 0; c < b.n; ++c) {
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
// (history, state, force, and the rest of their loads in `load`) for pair_chunk to add.
template <bool Rolling>
void crossing_chunk(std::size_t q0, std::size_t q1, const std::uint32_t* __restrict crossing, Batch& b,
                    const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell, double dt,
                    SHEARLAB_PAIR_ARRAYS, CrossingLoad* __restrict load, SHEARLAB_PARTICLE_ARRAYS) {
  b.n = 0;
  for (std::size_t q = q0; q < q1; ++q) {
    const std::uint32_t k = crossing[q];
    const std::uint32_t i = first[k];
    const std::uint32_t j = second[k];
    const Image im = image[k];
    bool imaged = false;
    Vec3 d;
    double dist2 = 0.0;
    if (!screen(k, i, j, im, imaged, cell, x, r, history, state, pair_force, d, dist2)) continue;
    b.lane_load[b.n] = static_cast<std::uint32_t>(q);
    fill_lane(b, k, i, j, d, dist2, imaged, im, cell, history[k], SHEARLAB_PARTICLE_ARGS);
    if (b.n == kLanes) store_crossing<Rolling>(b, mix, ratio_damping, dt, history, state, pair_force, load);
  }
  store_crossing<Rolling>(b, mix, ratio_damping, dt, history, state, pair_force, load);
}

std::size_t block_count(std::size_t n) { return (n + kParticleBlock - 1) / kParticleBlock; }

// One thread: every block in turn, each pair added into its two particles at once.
template <bool Rolling>
EnergyIncrement serial_pair_forces(Particles& p, const PeriodicCell& cell, const PairMixing& mix, double dt,
                                   PairList& pairs, EnergyIncrement* chunk_sums, bool record) {
  const bool ratio_damping = mix.ratio_damping();
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i].setZero();
    p.torque[i].setZero();
  }
  Batch b;
  std::uint32_t cursor = 0;
  const std::uint32_t* off = pairs.first_offset.data();
  for (std::size_t c = 0; c < block_count(n); ++c) {
    const std::size_t i0 = c * kParticleBlock, i1 = std::min(n, i0 + kParticleBlock);
    chunk_sums[c] = pair_chunk<Rolling, false>(
        off[i0], off[i1], static_cast<std::uint32_t>(n), cursor, b, mix, ratio_damping, cell, dt, record,
        pairs.first.data(), pairs.second.data(), pairs.image.data(), pairs.history.data(), pairs.state.data(),
        pairs.force.data(), nullptr, p.position.data(), p.velocity.data(), p.angular_velocity.data(),
        p.radius.data(), p.mass.data(), p.rolling_friction.data(), p.force.data(), p.torque.data());
  }
  EnergyIncrement total;
  for (std::size_t c = 0; c < block_count(n); ++c) total += chunk_sums[c];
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
  const std::size_t n = p.size();
  const std::size_t nranges = ranges.ranges();
  const std::size_t ncross = ranges.crossing.size();
  const std::size_t nslices = (ncross + kSlice - 1) / kSlice;
  const std::uint32_t* first = pairs.first.data();
  const std::uint32_t* second = pairs.second.data();
  const Image* image = pairs.image.data();
  contact::History* history = pairs.history.data();
  std::uint8_t* state = pairs.state.data();
  Vec3* pair_force = pairs.force.data();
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
#pragma omp for schedule(dynamic, 1)
    for (std::size_t s = 0; s < nslices; ++s)
      crossing_chunk<Rolling>(s * kSlice, std::min(ncross, (s + 1) * kSlice), crossing, b, mix, ratio_damping, cell,
                              dt, first, second, image, history, state, pair_force, load, x, v, w, r, mass, mu_r);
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
      std::uint32_t cursor = crossing_offset[g];
      for (std::size_t c = i0 / kParticleBlock; c < block_count(i1); ++c) {
        const std::size_t a = c * kParticleBlock, z = std::min<std::size_t>(i1, a + kParticleBlock);
        chunk_sums[c] = pair_chunk<Rolling, true>(off[a], off[z], i1, cursor, b, mix, ratio_damping, cell, dt,
                                                  record, first, second, image, history, state, pair_force, load,
                                                  x, v, w, r, mass, mu_r, fsum, tsum);
      }
    }
  }
  EnergyIncrement total;
  for (std::size_t c = 0; c < block_count(n); ++c) total += chunk_sums[c];
  return total;
}

}  // namespace

EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell_in, const ContactModel& model, double dt,
                                    PairList& pairs, ThreadRanges& ranges, std::vector<EnergyIncrement>& chunks,
                                    int threads, bool record_pair_forces) {
  const PairMixing mix(model);
  const PeriodicCell cell = cell_in;
  const std::size_t blocks = block_count(p.size());
  if (chunks.size() < blocks) chunks.resize(blocks);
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
