#pragma once
// Leapfrog (centred-difference) Newton-Euler integration of spheres with Cundall's local
// non-viscous damping and a body force (physics.md section 2). Velocities live at half
// steps: v(t + dt/2) = v(t - dt/2) + dt (F(t) + F_damp) / m; x(t + dt) = x(t) + dt v(t + dt/2).
#include <vector>

#include "engine/contact/model.h"
#include "engine/contacts.h"
#include "engine/particles.h"

namespace shearlab::engine {

struct MotionSettings {
  double dt = 0.0;             // s
  double local_damping = 0.0;  // alpha in [0, 1): F_d = -alpha |F| sign(v), per component
  // m/s^2, acting on the true mass: with density scaling S the scaled mass m carries the
  // weight m g / S (the scaling slows the motion down; it must not add load).
  Vec3 gravity = Vec3::Zero();
  // The affine part of the displacement since the last neighbour build, in a sheared
  // cell: x gains affine_shear (z_ref - affine_z0) (affine_shear is the cell's shear
  // strain since that build, as it will stand after this step).
  double affine_shear = 0.0;
  double affine_z0 = 0.0;
  double step_shear = 0.0;  // the cell's shear strain over this step alone (0 unsheared)
  // The sheared cell's velocity gradient d(v_x)/dz (0 unsheared): local damping acts on
  // the velocity less the affine flow v_x = shear_rate (z - affine_z0), so that the flow the
  // boundary imposes is not damped, only the particles' motion about it (as in YADE's
  // periodic cells). Damped against the lab velocity, a dense packing sheared with
  // alpha = 0.7 lost 13 % of the boundary work to damping of the flow itself.
  double shear_rate = 0.0;
  // Threaded steps that prefetch in the pair loop: fetch each particle's lines for writing
  // a few particles ahead (engine/write_prefetch.h; only where the CPU has it). One
  // thread: 0.992 at 5,000 particles, 1.004 at 135,000 (paired), so off there.
  bool prefetch_for_write = false;
};

struct MotionIncrement {
  double damping_dissipated = 0.0;  // J
  double body_work = 0.0;           // J
  double max_displacement = 0.0;    // m, largest |x - x_ref|
  double max_nonaffine = 0.0;       // m, largest |x - x_ref - affine part| (= the above unsheared)
  double max_step_nonaffine = 0.0;  // m, largest |dx - step_shear (z - affine_z0) e_x| of this step
};

struct MotionScratch {
  struct Chunk {
    double damping = 0.0, body = 0.0, max_d2 = 0.0, max_w2 = 0.0, max_e2 = 0.0;
  };
  std::vector<Chunk> chunks;
};

// One step of motion, run by run: prepare_motion once; advance_particle_range for each run
// of particles [begin, end) as soon as its pair sums are complete (the step's pair loop
// calls it: compute_pair_forces' RangeDone), which adds each particle's wall contacts to
// its pair sums (already in particles.force/torque), stores the totals there and advances
// velocities and positions; then motion_increment. The sums are kept per chunk of
// kMotionChunk particles and added in chunk order, so the result does not depend on how
// the particles were cut, as long as every cut is at a multiple of kMotionChunk.
constexpr std::size_t kMotionChunk = 64;
void prepare_motion(MotionScratch& scratch, std::size_t n);
void advance_particle_range(Particles& p, const WallContactList& walls, const MotionSettings& s,
                            const HugePageVector<Vec3>& reference, MotionScratch& scratch, std::size_t begin,
                            std::size_t end);
MotionIncrement motion_increment(const MotionScratch& scratch, std::size_t n);

// dt = safety * min over particles sqrt(m / (kn + ks)), with the stiffest contact a
// particle of that size could have (a wall if there are walls). Density scaling enters
// through the masses.
double stable_timestep(const Particles& p, const ContactModel& model, bool walls, double safety);

}  // namespace shearlab::engine
