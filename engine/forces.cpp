#include "engine/forces.h"

#include <algorithm>
#include <cmath>

#include "engine/contact/lane_vec.h"
#include "engine/contact/law.h"

namespace shearlab::engine {

namespace {
constexpr std::size_t kChunk = 512;  // fixed, so sums do not depend on the thread count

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

// Pass 3 for the lanes of one batch. Every array is a restrict parameter: captured by a
// lambda or shared into an OpenMP region, the same pointers lose that promise and the
// compiler reloads them after every store (seen in the profile).
template <bool Scatter, bool Rolling>
SHEARLAB_INLINE void write_back(Batch& b, const PairMixing& mix, bool ratio_damping, const PeriodicCell& cell,
                                double dt, bool record, const std::uint32_t* __restrict first,
                                const std::uint32_t* __restrict second, const Image* __restrict image,
                                contact::History* __restrict history, std::uint8_t* __restrict state,
                                Vec3* __restrict pair_force, PairTorques* __restrict pair_torque,
                                Vec3* __restrict fsum, Vec3* __restrict tsum, EnergyIncrement& energy) {
  evaluate_batch<Rolling>(b, mix, ratio_damping, dt);
  double friction = energy.friction, rolling = energy.rolling, dashpot = energy.dashpot, boundary = energy.boundary;
  for (int c = 0; c < b.n; ++c) {
    const std::uint32_t k = b.pair[c];
    if (b.large_turn[c] != 0.0) {  // rare: redo this lane with the exact rescale
      const contact::History& h = history[k];
      b.sx[c] = h.shear_force.x(), b.sy[c] = h.shear_force.y(), b.sz[c] = h.shear_force.z();
      b.mx[c] = h.rolling_moment.x(), b.my[c] = h.rolling_moment.y(), b.mz[c] = h.rolling_moment.z();
      if (ratio_damping)
        evaluate_lane<Rolling, true, true>(b, c, mix, dt);
      else
        evaluate_lane<Rolling, false, true>(b, c, mix, dt);
    }
    const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
    history[k].shear_force = Vec3(b.sx[c], b.sy[c], b.sz[c]);
    history[k].rolling_moment = Vec3(b.mx[c], b.my[c], b.mz[c]);
    state[k] = static_cast<std::uint8_t>(kTouching | (b.sliding[c] != 0.0 ? kSliding : 0) |
                                         (b.rolling_slip[c] != 0.0 ? kRollingSlip : 0));
    if (!Scatter || record) pair_force[k] = f;
    const Vec3 ti(b.tix[c], b.tiy[c], b.tiz[c]);
    const Vec3 tj(b.tjx[c], b.tjy[c], b.tjz[c]);
    if constexpr (Scatter) {
      const std::uint32_t i = first[k], j = second[k];
      fsum[i] -= f;
      tsum[i] += ti;
      fsum[j] += f;
      tsum[j] += tj;
    } else {
      (void)first, (void)second, (void)fsum, (void)tsum;
      pair_torque[k].on[0] = ti;
      pair_torque[k].on[1] = tj;
    }
    friction += b.slip[c];
    rolling += b.roll[c];
    dashpot += b.dash[c];
    // Work of the sheared boundary: the image moves with the shear velocity.
    const Image im = image[k];
    if (im[2] != 0) boundary -= f.dot(cell.image_velocity(im)) * dt;
  }
  energy.friction = friction, energy.rolling = rolling, energy.dashpot = dashpot, energy.boundary = boundary;
  b.n = 0;
}

// Passes 1 to 3 over the pairs [k0, k1) (one chunk), with the energy sums of the chunk.
template <bool Scatter, bool Rolling>
EnergyIncrement pair_chunk(std::size_t k0, std::size_t k1, Batch& b, const PairMixing& mix, bool ratio_damping,
                           const PeriodicCell& cell, double dt, bool record, const std::uint32_t* __restrict first,
                           const std::uint32_t* __restrict second, const Image* __restrict image,
                           contact::History* __restrict history, std::uint8_t* __restrict state,
                           Vec3* __restrict pair_force, PairTorques* __restrict pair_torque,
                           const Vec3* __restrict x, const Vec3* __restrict v, const Vec3* __restrict w,
                           const double* __restrict r, const double* __restrict mass,
                           const double* __restrict mu_r, Vec3* __restrict fsum, Vec3* __restrict tsum) {
  EnergyIncrement sum;
  b.n = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = first[k];
    const std::uint32_t j = second[k];
    const Image im = image[k];
    const bool imaged = (im[0] | im[1] | im[2]) != 0;
    const Vec3 shift = imaged ? cell.image_shift(im) : Vec3(Vec3::Zero());
    const Vec3 d = x[j] + shift - x[i];
    const double rsum = r[i] + r[j];
    const double dist2 = d.squaredNorm();
    if (dist2 >= rsum * rsum) {
      // Apart: the contact (and its memory) ends, as in PFC and LAMMPS. A pair that
      // was apart already holds zeros: no need to write them again.
      if (state[k] == 0) continue;
      state[k] = 0;
      history[k] = contact::History{};
      pair_force[k] = Vec3::Zero();  // also when not recording: apart means zero
      if constexpr (!Scatter) pair_torque[k] = PairTorques{};
      continue;
    }
    const int l = b.n++;
    b.pair[l] = static_cast<std::uint32_t>(k);
    b.dx[l] = d.x(), b.dy[l] = d.y(), b.dz[l] = d.z();
    b.dist2[l] = dist2;
    b.ri[l] = r[i], b.rj[l] = r[j];
    b.mi[l] = mass[i], b.mj[l] = mass[j];
    b.mui[l] = mu_r[i], b.muj[l] = mu_r[j];
    const Vec3 dv = v[j] - v[i];
    const Vec3 u = imaged ? cell.image_velocity(im) : Vec3(Vec3::Zero());
    b.vx[l] = dv.x(), b.vy[l] = dv.y(), b.vz[l] = dv.z();
    b.ux[l] = u.x(), b.uy[l] = u.y(), b.uz[l] = u.z();
    b.wix[l] = w[i].x(), b.wiy[l] = w[i].y(), b.wiz[l] = w[i].z();
    b.wjx[l] = w[j].x(), b.wjy[l] = w[j].y(), b.wjz[l] = w[j].z();
    const contact::History& h = history[k];
    b.sx[l] = h.shear_force.x(), b.sy[l] = h.shear_force.y(), b.sz[l] = h.shear_force.z();
    b.mx[l] = h.rolling_moment.x(), b.my[l] = h.rolling_moment.y(), b.mz[l] = h.rolling_moment.z();
    if (b.n == kLanes)
      write_back<Scatter, Rolling>(b, mix, ratio_damping, cell, dt, record, first, second, image, history, state,
                                   pair_force, pair_torque, fsum, tsum, sum);
  }
  write_back<Scatter, Rolling>(b, mix, ratio_damping, cell, dt, record, first, second, image, history, state,
                               pair_force, pair_torque, fsum, tsum, sum);
  return sum;
}

// Scatter = true (one thread): each pair adds its force and torques to its two particles
// straight away, in ascending pair order. That is exactly the order in which the
// per-particle gather of the threaded path sums them (ascending pair index, from
// zero), so both paths give the same bits; the serial one skips storing the torques
// and reading everything back.
template <bool Scatter, bool Rolling>
EnergyIncrement pair_forces(Particles& p, const PeriodicCell& cell_in, const ContactModel& model_in, double dt,
                            PairList& pairs, std::vector<EnergyIncrement>& chunks, int threads, bool record) {
  const PairMixing mix(model_in);
  const bool ratio_damping = mix.ratio_damping();
  const PeriodicCell cell = cell_in;
  const std::size_t m = pairs.size();
  const std::size_t nchunks = (m + kChunk - 1) / kChunk;
  if (chunks.size() < nchunks) chunks.resize(nchunks);
  EnergyIncrement* chunk_sums = chunks.data();
  if constexpr (Scatter) {
    (void)threads;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.force[i].setZero();
      p.torque[i].setZero();
    }
  }
  const std::uint32_t* first = pairs.first.data();
  const std::uint32_t* second = pairs.second.data();
  const Image* image = pairs.image.data();
  contact::History* history = pairs.history.data();
  std::uint8_t* state = pairs.state.data();
  Vec3* pair_force = pairs.force.data();
  PairTorques* pair_torque = pairs.torque.data();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angular_velocity.data();
  const double* r = p.radius.data();
  const double* mass = p.mass.data();
  const double* mu_r = p.rolling_friction.data();
  Vec3* fsum = p.force.data();
  Vec3* tsum = p.torque.data();

#pragma omp parallel num_threads(threads) if (!Scatter && nchunks > 1)
  {
    Batch b;  // per thread, on its stack: the step allocates nothing
    // Dynamic: the chunks' costs differ with their touching pairs; each chunk's results go
    // to its own slots, so which thread computes it does not change a bit.
#pragma omp for schedule(dynamic, 2)
    for (std::size_t c = 0; c < nchunks; ++c) {
      chunk_sums[c] = pair_chunk<Scatter, Rolling>(c * kChunk, std::min(m, (c + 1) * kChunk), b, mix, ratio_damping,
                                                   cell, dt, record, first, second, image, history, state,
                                                   pair_force, pair_torque, x, v, w, r, mass, mu_r, fsum, tsum);
    }
  }
  EnergyIncrement total;
  for (std::size_t c = 0; c < nchunks; ++c) total += chunk_sums[c];
  return total;
}

}  // namespace

EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell, const ContactModel& model, double dt,
                                    PairList& pairs, std::vector<EnergyIncrement>& chunks, int threads,
                                    bool record_pair_forces) {
  const bool rolling = model.rolling_resistance;
  const bool rec = record_pair_forces;
  if (threads <= 1)
    return rolling ? pair_forces<true, true>(p, cell, model, dt, pairs, chunks, 1, rec)
                   : pair_forces<true, false>(p, cell, model, dt, pairs, chunks, 1, rec);
  return rolling ? pair_forces<false, true>(p, cell, model, dt, pairs, chunks, threads, true)
                 : pair_forces<false, false>(p, cell, model, dt, pairs, chunks, threads, true);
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
