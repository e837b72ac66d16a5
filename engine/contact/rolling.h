#pragma once
#include "engine/vec.h"
// Rolling resistance, elastic-perfectly-plastic, bending only (Iwashita & Oda 1998;
// Ai et al. 2011 type C without dashpot; PFC rrlinear): kr = ks R_bar^2 and
// |M| <= mu_r Fn R_bar (paper eq. 2).
#include <algorithm>
#include <cmath>

#include "engine/contact/linear.h"

namespace shearlab::engine::contact {

struct RollingResult {
  Vec3 moment = Vec3::Zero();  // on body 1 (its opposite acts on body 2); also the history
  bool slipping = false;       // |M| reached the limit mu_r Fn R_bar
  double dissipation = 0.0;    // J this step, >= 0
};

SHEARLAB_INLINE RollingResult rolling_moment(const Params& p, const Kinematics& k, double fn, const Vec3& stored) {
  RollingResult r;
  if (p.kr <= 0.0) return r;
  // Bending only: the twisting component (along the normal) is removed.
  const Vec3 spin = k.relative_spin - k.relative_spin.dot(k.normal) * k.normal;
  const Vec3 old = rotate_into_plane(stored, k.normal);
  const Vec3 trial = old - (p.kr * k.dt) * spin;
  const double limit = p.rolling_limit_per_fn * std::abs(fn);  // as for sliding
  const double t2 = trial.squaredNorm();
  if (t2 > limit * limit) {
    const double t = std::sqrt(t2);
    r.moment = t > 0.0 ? Vec3(trial * (limit / t)) : Vec3(Vec3::Zero());
    r.slipping = true;
    // As for sliding: the mean moment of the step times the plastic rotation.
    r.dissipation = 0.5 * (old + r.moment).dot(trial - r.moment) / p.kr;
  } else {
    r.moment = trial;
  }
  return r;
}

}  // namespace shearlab::engine::contact
