#include "engine/forces.h"

#include <cmath>

#include "engine/contact/law.h"

namespace shearlab::engine {

namespace {
constexpr std::size_t kChunk = 512;  // fixed, so sums do not depend on the thread count
}

namespace {

// Scatter = true (one thread): each pair adds its force and torques to its two particles
// straight away, in ascending pair order. That is exactly the order in which the
// per-particle gather of the threaded path sums them (ascending pair index, from
// zero), so both paths give the same bits; the serial one skips storing the torques
// and reading everything back.
template <bool Scatter>
EnergyIncrement pair_forces(Particles& p, const PeriodicCell& cell_in, const ContactModel& model_in, double dt,
                            PairList& pairs, std::vector<EnergyIncrement>& chunks, int threads) {
  // Local copies and raw pointers: the byte-sized state stores may alias anything, which
  // would otherwise make the compiler reload every parameter and array after each one.
  const ContactModel model = model_in;
  const PeriodicCell cell = cell_in;
  const std::size_t m = pairs.size();
  const std::uint32_t* __restrict first = pairs.first.data();
  const std::uint32_t* __restrict second = pairs.second.data();
  const Image* __restrict image = pairs.image.data();
  contact::History* __restrict history = pairs.history.data();
  std::uint8_t* __restrict state = pairs.state.data();
  PairLoad* __restrict load = pairs.load.data();
  const std::size_t nchunks = (m + kChunk - 1) / kChunk;
  if (chunks.size() < nchunks) chunks.resize(nchunks);
  const Vec3* __restrict x = p.position.data();
  const Vec3* __restrict v = p.velocity.data();
  const Vec3* __restrict w = p.angular_velocity.data();
  const double* __restrict r = p.radius.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict mu_r = p.rolling_friction.data();
  Vec3* __restrict fsum = p.force.data();
  Vec3* __restrict tsum = p.torque.data();
  if constexpr (Scatter) {
    (void)threads;
    for (std::size_t i = 0; i < p.size(); ++i) {
      fsum[i].setZero();
      tsum[i].setZero();
    }
  }

#pragma omp parallel for schedule(static) num_threads(threads) if (!Scatter && nchunks > 1)
  for (std::size_t c = 0; c < nchunks; ++c) {
    EnergyIncrement sum;
    const std::size_t end = std::min(m, (c + 1) * kChunk);
    for (std::size_t k = c * kChunk; k < end; ++k) {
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
        load[k] = PairLoad{};
        continue;
      }
      const double dist = std::sqrt(dist2);
      contact::Kinematics kin;
      kin.normal = d * (1.0 / dist);
      kin.overlap = rsum - dist;
      kin.dt = dt;
      // Lever arms a_i = l_i n and a_j = -l_j n to the contact point at the middle of the
      // overlap: keeps angular momentum exact (the torques balance the pair's couple).
      const double li = r[i] - 0.5 * kin.overlap;
      const double lj = r[j] - 0.5 * kin.overlap;
      // v_rel = v_j + w_j x a_j - v_i - w_i x a_i = v_j - v_i - (l_i w_i + l_j w_j) x n
      kin.relative_velocity = v[j] - v[i] - (li * w[i] + lj * w[j]).cross(kin.normal);
      if (imaged) kin.relative_velocity += cell.image_velocity(im);
      kin.relative_spin = w[i] - w[j];
      const contact::Params prm = ball_ball_params(model, r[i], r[j], mass[i], mass[j], mu_r[i], mu_r[j]);
      const contact::Outcome o = contact::evaluate(prm, kin, history[k]);
      history[k] = o.history;
      // T_i = a_i x (-F) + M = -l_i (n x F) + M;  T_j = a_j x F - M = -l_j (n x F) - M.
      const Vec3 nxf = kin.normal.cross(o.force);
      PairLoad& out = load[k];
      out.force = o.force;
      if constexpr (Scatter) {
        fsum[i] -= o.force;
        tsum[i] += o.rolling_moment - li * nxf;
        fsum[j] += o.force;
        tsum[j] += -o.rolling_moment - lj * nxf;
      } else {
        out.torque[0] = o.rolling_moment - li * nxf;
        out.torque[1] = -o.rolling_moment - lj * nxf;
      }
      state[k] = static_cast<std::uint8_t>(kTouching | (o.sliding ? kSliding : 0) |
                                                 (o.rolling_slip ? kRollingSlip : 0));
      sum.friction += o.slip_dissipation;
      sum.rolling += o.rolling_dissipation;
      sum.dashpot += o.dashpot_dissipation;
      // Work of the sheared boundary: the image moves with the shear velocity.
      if (im[2] != 0) sum.boundary -= o.force.dot(cell.image_velocity(im)) * dt;
    }
    chunks[c] = sum;
  }
  EnergyIncrement total;
  for (std::size_t c = 0; c < nchunks; ++c) total += chunks[c];
  return total;
}

}  // namespace

EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell, const ContactModel& model, double dt,
                                    PairList& pairs, std::vector<EnergyIncrement>& chunks, int threads) {
  return threads <= 1 ? pair_forces<true>(p, cell, model, dt, pairs, chunks, 1)
                      : pair_forces<false>(p, cell, model, dt, pairs, chunks, threads);
}

EnergyIncrement compute_wall_forces(const Particles& p, const std::vector<Wall>& walls, const ContactModel& model,
                                    double dt, WallContactList& contacts, std::vector<WallLoad>& loads) {
  EnergyIncrement sum;
  for (auto& l : loads) l = WallLoad{};
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::uint32_t i = contacts.particle[k];
    const Wall& wall = walls[contacts.wall[k]];
    const Vec3 rel = p.position[i] - wall.point;
    const double h = rel.dot(wall.normal);
    const double ri = p.radius[i];
    const bool inside = std::abs(rel.dot(wall.axis_u)) <= wall.half_u &&
                        std::abs(rel.dot(wall.axis_v())) <= wall.half_v;
    if (h >= ri || h <= 0.0 || !inside) {
      contacts.state[k] = 0;
      contacts.history[k] = contact::History{};
      contacts.force[k].setZero();
      contacts.torque[k].setZero();
      contacts.point[k] = p.position[i] - h * wall.normal;
      continue;
    }
    // Body 1 = the particle, body 2 = the wall; the normal points from ball to wall.
    contact::Kinematics kin;
    kin.normal = -wall.normal;
    kin.overlap = ri - h;
    kin.dt = dt;
    const Vec3 point = p.position[i] - h * wall.normal;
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
