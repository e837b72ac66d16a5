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

// Geometry and relative motion of one contact; body 1 -> body 2. V is Vec3 for the
// scalar callers and LaneVec in the batched force loop (lane_vec.h).
template <class V>
struct KinematicsT {
  V normal = V::Zero();          // unit, from body 1 to body 2
  double overlap = 0.0;          // m, > 0 in contact
  V relative_velocity = V::Zero();  // of body 2 relative to body 1 at the contact point
  V relative_spin = V::Zero();      // omega1 - omega2
  double dt = 0.0;
};
using Kinematics = KinematicsT<Vec3>;

// Per-contact memory carried from step to step.
template <class V>
struct HistoryT {
  V shear_force = V::Zero();     // elastic shear force on body 2
  V rolling_moment = V::Zero();  // rolling moment on body 1
};
using History = HistoryT<Vec3>;

// Component-wise choice: a select of three doubles, which vectorises, where the choice
// of a whole vector would be a branch around a copy.
template <class V>
SHEARLAB_INLINE V select(bool c, const V& a, const V& b) {
  return V{c ? a.x() : b.x(), c ? a.y() : b.y(), c ? a.z() : b.z()};
}

struct NormalResult {
  double force = 0.0;        // magnitude along +normal on body 2 (repulsive positive)
  double dashpot_power = 0.0;  // W dissipated by the dashpot, >= 0
};

// The law is written without branches: both outcomes of each test are computed and one
// is selected, so that a loop over many contacts vectorises (the batched force loop).
// Fn = kn d - c_n v_n (v_n > 0 separating); with no_tension the result is clamped at 0.
template <class V>
SHEARLAB_INLINE NormalResult normal_force(const Params& p, const KinematicsT<V>& k) {
  const double vn = k.relative_velocity.dot(k.normal);
  const double fd = -p.normal_damping * vn;
  const double fn = p.kn * k.overlap + fd;
  const bool clamp = p.no_tension && fn < 0.0;  // the dashpot only cancels the spring
  return {clamp ? 0.0 : fn, -(clamp ? fd - fn : fd) * vn};
}

// Keeps the stored shear vector in the contact plane as the normal turns, with its
// magnitude preserved (the projection-and-rescale used by LAMMPS and PFC).
// The normal turns by ~1e-5 rad per step, so the rescale sqrt(|s|^2 / |t|^2) is taken to
// second order, 1 + (s.n)^2 / (2 |s|^2): exact to 1e-20 and without a square root.
// (sn = 0, an untouched or zero vector, gives back the stored vector exactly.)
// A turn with tilt > 0.25 (never seen in a stable run) is rescaled exactly: with
// Exact = false (the batched force loop) that costs nothing in the common case, and
// `large` tells the caller to redo the contact with Exact = true.
template <bool Exact, class V>
SHEARLAB_INLINE V rotate_into_plane(const V& stored, const V& normal, bool& large) {
  const double sn = stored.dot(normal);
  const double m2 = stored.squaredNorm();
  const double tilt = sn * sn / (m2 > 0.0 ? m2 : 1.0);
  const V t = stored - sn * normal;
  large = tilt > 0.25;
  if constexpr (Exact) {
    const double t2 = t.squaredNorm();
    const double exact = std::sqrt(m2 / (t2 > 0.0 ? t2 : 1.0));
    return t * (large ? (t2 > 0.0 ? exact : 0.0) : 1.0 + 0.5 * tilt);
  } else {
    return t * (1.0 + 0.5 * tilt);
  }
}

template <class V>
SHEARLAB_INLINE V rotate_into_plane(const V& stored, const V& normal) {
  bool large = false;
  return rotate_into_plane<true>(stored, normal, large);
}

template <class V>
struct ShearResultT {
  V elastic = V::Zero();  // new stored shear force (history)
  V total = V::Zero();    // elastic + dashpot, acting on body 2
  bool sliding = false;
  bool large_turn = false;        // the contact plane turned by more than 30 degrees
  double slip_dissipation = 0.0;  // J this step, >= 0
  double dashpot_power = 0.0;     // W, >= 0
};

// Incremental shear: rotate, add -ks * tangential displacement increment, cap at mu Fn.
template <bool Exact = true, class V>
SHEARLAB_INLINE ShearResultT<V> shear_force(const Params& p, const KinematicsT<V>& k, double fn, const V& stored) {
  ShearResultT<V> r;
  const V vt = k.relative_velocity - k.relative_velocity.dot(k.normal) * k.normal;
  const V old = rotate_into_plane<Exact>(stored, k.normal, r.large_turn);
  const V trial = old - (p.ks * k.dt) * vt;
  // |Fn|: fn < 0 only when the dashpot pulls (no_tension off), and then the limit is
  // taken on its magnitude, as LAMMPS gran/hooke/history does (the peer comparison).
  const double limit = p.friction * std::abs(fn);
  const double t2 = trial.squaredNorm();
  const bool slide = t2 > limit * limit;  // implies t2 > 0
  // Coulomb slip: the spring is cut back to the limit. The work on the slip
  // displacement (trial - new) / ks at the mean force of the step is lost (PFC's slip
  // energy; the trapezoid keeps the energy balance second order in dt).
  const V capped = trial * (limit / std::sqrt(slide ? t2 : 1.0));
  const double slip = 0.5 * (old + capped).dot(trial - capped) / (p.ks > 0.0 ? p.ks : 1.0);
  r.elastic = select(slide, capped, trial);
  r.total = select(slide, capped, V(trial - p.shear_damping * vt));
  r.sliding = slide;
  const double slip_loss = p.ks > 0.0 ? slip : 0.0;
  r.slip_dissipation = slide ? slip_loss : 0.0;
  r.dashpot_power = slide ? 0.0 : p.shear_damping * vt.squaredNorm();
  return r;
}

}  // namespace shearlab::engine::contact
