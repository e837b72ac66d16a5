#include "engine/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/contact/mixing.h"
#include "engine/write_prefetch.h"

namespace shearlab::engine {

namespace {

inline double sign(double x) { return (x > 0.0) - (x < 0.0); }

// The larger of a and b, NaN once either is: std::max drops a NaN in b, and a step that
// went non-finite must reach the blow-up check (Simulation::step). 0 b is 0 for a finite b
// and NaN for a non-finite one, and adding it keeps the max branch-free (a compare-and-
// select here cost the step 2.7 %, paired at 5,000 particles).
inline double max_or_nan(double a, double b) { return std::max(a, b) + 0.0 * b; }

// Local damping of one vector quantity (force or moment) against its rate.
inline Vec3 local_damping(const Vec3& f, const Vec3& rate, double alpha) {
  return {-alpha * std::abs(f.x()) * sign(rate.x()), -alpha * std::abs(f.y()) * sign(rate.y()),
          -alpha * std::abs(f.z()) * sign(rate.z())};
}

// Chunks [c0, c1) of kMotionChunk particles (the last may be short).
// Attached: some particles move with their walls (engine/attached_particles.h): their sums
// are stored, they are not integrated. A template, so that runs without them compile to
// the loop as it was (a test per particle in it measured 5-8 % slower on one thread); so
// is ForWrite (MotionSettings::prefetch_for_write), for the same reason.
constexpr std::size_t kWriteAhead = 8;  // particles
template <bool Attached, bool ForWrite>
void advance_chunks(Particles& p, const WallContactList& walls, const MotionSettings& s,
                    const HugePageVector<Vec3>& reference, MotionScratch::Chunk* chunks, std::size_t c0,
                    std::size_t c1) {
  const std::size_t n = p.size();
  const double dt = s.dt;
  const double alpha = s.local_damping;
  const bool has_gravity = s.gravity.squaredNorm() > 0.0;
  const std::int32_t* driver_wall = p.driver_wall.data();
  const double affine_shear = s.affine_shear, affine_z0 = s.affine_z0, step_shear = s.step_shear;
  const double shear_rate = s.shear_rate;
  for (std::size_t c = c0; c < c1; ++c) {
    MotionScratch::Chunk sum;
    const std::size_t end = std::min(n, (c + 1) * kMotionChunk);
    for (std::size_t i = c * kMotionChunk; i < end; ++i) {
      if constexpr (ForWrite) {
        // (Within the chunk: the next chunk may be another thread's.)
        if (i + kWriteAhead < end) {
          prefetch_for_write(&p.position[i + kWriteAhead]);
          prefetch_for_write(&p.velocity[i + kWriteAhead]);
          prefetch_for_write(&p.angular_velocity[i + kWriteAhead]);
          prefetch_for_write(&p.force[i + kWriteAhead]);
          prefetch_for_write(&p.torque[i + kWriteAhead]);
        }
      }
      Vec3 f = p.force[i];  // the pair sums (compute_pair_forces), then the walls
      Vec3 t = p.torque[i];
      for (std::uint32_t k = walls.particle_offset[i]; k < walls.particle_offset[i + 1]; ++k) {
        f += walls.force[k];
        t += walls.torque[k];
      }
      p.force[i] = f;
      p.torque[i] = t;
      if constexpr (Attached)
        if (driver_wall[i] >= 0) continue;
      const double m = p.mass[i];
      if (has_gravity) f += m * s.gravity;
      const Vec3 v0 = p.velocity[i];
      const Vec3 w0 = p.angular_velocity[i];
      Vec3 fd = Vec3::Zero();
      Vec3 td = Vec3::Zero();
      if (alpha > 0.0) {
        const Vec3 u(v0.x() - shear_rate * (p.position[i].z() - affine_z0), v0.y(), v0.z());
        fd = local_damping(f, u, alpha);
        td = local_damping(t, w0, alpha);
      }
      const Vec3 v1 = v0 + (dt * p.inv_mass[i]) * (f + fd);
      const Vec3 w1 = w0 + (dt * p.inv_inertia[i]) * (t + td);
      p.velocity[i] = v1;
      p.angular_velocity[i] = w1;
      const Vec3 x0 = p.position[i];
      const Vec3 x1 = x0 + dt * v1;
      p.position[i] = x1;
      p.rotation[i] += dt * w1;
      // Work over the step at the mean velocity matches the leapfrog kinetic energy change.
      if (alpha > 0.0) sum.damping -= 0.5 * dt * (fd.dot(v0 + v1) + td.dot(w0 + w1));
      if (has_gravity) sum.body += 0.5 * dt * m * s.gravity.dot(v0 + v1);
      // The norms below less their affine x parts, in scalars: written as u.x() -= ... on a
      // Vec3, the compiler stored one lane and reloaded the pair (a failed store forward,
      // 18 % of this loop in perf).
      const Vec3 u = x1 - reference[i];
      const double uyz = u.y() * u.y() + u.z() * u.z();
      sum.max_d2 = max_or_nan(sum.max_d2, u.x() * u.x() + uyz);
      const double wx = u.x() - affine_shear * (reference[i].z() - affine_z0);
      sum.max_w2 = std::max(sum.max_w2, wx * wx + uyz);
      // The step as stored (x1 - x0, not dt v1: the pairs' approach bound must hold for
      // the positions the force loop reads), less the affine shear of the step.
      const Vec3 e = x1 - x0;
      const double ex = e.x() - step_shear * (x0.z() - affine_z0);
      sum.max_e2 = std::max(sum.max_e2, ex * ex + (e.y() * e.y() + e.z() * e.z()));
    }
    chunks[c] = sum;
  }
}

void advance_chunks(Particles& p, const WallContactList& walls, const MotionSettings& s,
                    const HugePageVector<Vec3>& reference, MotionScratch& scratch, std::size_t c0, std::size_t c1) {
  MotionScratch::Chunk* chunks = scratch.chunks.data();
  if (p.driver_wall.empty())
    s.prefetch_for_write ? advance_chunks<false, true>(p, walls, s, reference, chunks, c0, c1)
                         : advance_chunks<false, false>(p, walls, s, reference, chunks, c0, c1);
  else
    s.prefetch_for_write ? advance_chunks<true, true>(p, walls, s, reference, chunks, c0, c1)
                         : advance_chunks<true, false>(p, walls, s, reference, chunks, c0, c1);
}

std::size_t motion_chunks(std::size_t n) { return (n + kMotionChunk - 1) / kMotionChunk; }

}  // namespace

void prepare_motion(MotionScratch& scratch, std::size_t n) {
  if (scratch.chunks.size() < motion_chunks(n)) scratch.chunks.resize(motion_chunks(n));
}

void advance_particle_range(Particles& p, const WallContactList& walls, const MotionSettings& s,
                            const HugePageVector<Vec3>& reference, MotionScratch& scratch, std::size_t begin,
                            std::size_t end) {
  advance_chunks(p, walls, s, reference, scratch, begin / kMotionChunk, motion_chunks(end));
}

MotionIncrement motion_increment(const MotionScratch& scratch, std::size_t n) {
  MotionIncrement out;
  double max_d2 = 0.0, max_w2 = 0.0, max_e2 = 0.0;
  for (std::size_t c = 0; c < motion_chunks(n); ++c) {
    out.damping_dissipated += scratch.chunks[c].damping;
    out.body_work += scratch.chunks[c].body;
    max_d2 = max_or_nan(max_d2, scratch.chunks[c].max_d2);
    max_w2 = std::max(max_w2, scratch.chunks[c].max_w2);
    max_e2 = std::max(max_e2, scratch.chunks[c].max_e2);
  }
  out.max_displacement = std::sqrt(max_d2);
  out.max_nonaffine = std::sqrt(max_w2);
  out.max_step_nonaffine = std::sqrt(max_e2);
  return out;
}

double stable_timestep(const Particles& p, const ContactModel& model, bool walls, double safety) {
  double dt2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    double kn = 0.0, ks = 0.0;
    if (model.stiffness_rule == StiffnessRule::deformability) {
      // Ball-ball stiffness never exceeds pi R E* / 2; a wall gives pi R E*.
      kn = walls ? normal_stiffness_ball_wall(model.e_star, r) : normal_stiffness_ball_ball(model.e_star, r, r);
      ks = kn / model.kratio;
    } else {
      kn = model.kn;
      ks = model.ks;
    }
    // Rotation: a shear spring at lever R on I = 2/5 m R^2 is 2.5 times stiffer.
    const double k = std::max(kn, 2.5 * ks) + ks;
    dt2 = std::min(dt2, p.mass[i] / k);
  }
  return safety * std::sqrt(dt2);
}

}  // namespace shearlab::engine
