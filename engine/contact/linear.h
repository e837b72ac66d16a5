#pragma once
// Linear normal spring with optional dashpot, and the incremental Coulomb shear spring
// (physics.md section 1). Pure functions over small structs: the force loop calls them
// with parameters already mixed and checked.
#include <algorithm>
#include <cmath>

#include "engine/vec.h"

namespace shearlab::engine::contact {

// Everything the law needs about one contact, already mixed for the pair.
struct Params {
  double kn = 0.0;                  // N/m
  double ks = 0.0;                  // N/m
  double normal_damping = 0.0;      // N s/m (dashpot coefficient c_n)
  double shear_damping = 0.0;       // N s/m (c_s)
  double friction = 0.0;            // mu
  double kr = 0.0;                  // N m/rad, rolling stiffness ks R_bar^2; 0 = no rolling resistance
  double rolling_limit_per_fn = 0.0;  // mu_r R_bar (m): |M| <= this * Fn
  bool no_tension = true;           // clamp Fn >= 0 when the dashpot would pull
};

// Geometry and relative motion of one contact; body 1 -> body 2.
struct Kinematics {
  Vec3 normal = Vec3::Zero();          // unit, from body 1 to body 2
  double overlap = 0.0;                // m, > 0 in contact
  Vec3 relative_velocity = Vec3::Zero();  // of body 2 relative to body 1 at the contact point
  Vec3 relative_spin = Vec3::Zero();      // omega1 - omega2
  double dt = 0.0;
};

// Per-contact memory carried from step to step.
struct History {
  Vec3 shear_force = Vec3::Zero();     // elastic shear force on body 2
  Vec3 rolling_moment = Vec3::Zero();  // rolling moment on body 1
};

struct NormalResult {
  double force = 0.0;        // magnitude along +normal on body 2 (repulsive positive)
  double dashpot_power = 0.0;  // W dissipated by the dashpot, >= 0
};

// Fn = kn d - c_n v_n (v_n > 0 separating); with no_tension the result is clamped at 0.
SHEARLAB_INLINE NormalResult normal_force(const Params& p, const Kinematics& k) {
  const double vn = k.relative_velocity.dot(k.normal);
  double fd = -p.normal_damping * vn;
  double fn = p.kn * k.overlap + fd;
  if (p.no_tension && fn < 0.0) {
    fd -= fn;  // the dashpot only cancels the spring
    fn = 0.0;
  }
  return {fn, -fd * vn};
}

// Keeps the stored shear vector in the contact plane as the normal turns, with its
// magnitude preserved (the projection-and-rescale used by LAMMPS and PFC).
// The normal turns by ~1e-5 rad per step, so the rescale sqrt(|s|^2 / |t|^2) is taken to
// second order, 1 + (s.n)^2 / (2 |s|^2): exact to 1e-20 and without a square root.
SHEARLAB_INLINE Vec3 rotate_into_plane(const Vec3& stored, const Vec3& normal) {
  const double sn = stored.dot(normal);
  if (sn == 0.0) return stored;
  const double m2 = stored.squaredNorm();
  const double tilt = sn * sn / m2;
  if (tilt > 0.25) {  // a large turn (not seen in practice): rescale exactly
    const Vec3 t = stored - sn * normal;
    const double t2 = t.squaredNorm();
    return t2 > 0.0 ? Vec3(t * std::sqrt(m2 / t2)) : Vec3(Vec3::Zero());
  }
  return (stored - sn * normal) * (1.0 + 0.5 * tilt);
}

struct ShearResult {
  Vec3 elastic = Vec3::Zero();  // new stored shear force (history)
  Vec3 total = Vec3::Zero();    // elastic + dashpot, acting on body 2
  bool sliding = false;
  double slip_dissipation = 0.0;  // J this step, >= 0
  double dashpot_power = 0.0;     // W, >= 0
};

// Incremental shear: rotate, add -ks * tangential displacement increment, cap at mu Fn.
SHEARLAB_INLINE ShearResult shear_force(const Params& p, const Kinematics& k, double fn, const Vec3& stored) {
  ShearResult r;
  const Vec3 vt = k.relative_velocity - k.relative_velocity.dot(k.normal) * k.normal;
  const Vec3 old = rotate_into_plane(stored, k.normal);
  const Vec3 trial = old - (p.ks * k.dt) * vt;
  // |Fn|: fn < 0 only when the dashpot pulls (no_tension off), and then the limit is
  // taken on its magnitude, as LAMMPS gran/hooke/history does (the peer comparison).
  const double limit = p.friction * std::abs(fn);
  const double t2 = trial.squaredNorm();
  if (t2 > limit * limit) {
    // Coulomb slip: the spring is cut back to the limit. The work on the slip
    // displacement (trial - new) / ks at the mean force of the step is lost (PFC's slip
    // energy; the trapezoid keeps the energy balance second order in dt).
    const double t = std::sqrt(t2);
    r.elastic = trial * (limit / t);
    r.total = r.elastic;
    r.sliding = true;
    if (p.ks > 0.0) r.slip_dissipation = 0.5 * (old + r.elastic).dot(trial - r.elastic) / p.ks;
  } else {
    r.elastic = trial;
    r.total = trial - p.shear_damping * vt;
    r.dashpot_power = p.shear_damping * vt.squaredNorm();
  }
  return r;
}

}  // namespace shearlab::engine::contact
