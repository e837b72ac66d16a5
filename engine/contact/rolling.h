#pragma once
#include "engine/vec.h"
// Rolling resistance, elastic-perfectly-plastic, bending only (Iwashita & Oda 1998;
// Ai et al. 2011 type C without dashpot; PFC rrlinear): kr = ks R_bar^2 and
// |M| <= mu_r Fn R_bar (paper eq. 2).
#include <algorithm>
#include <cmath>

#include "engine/contact/linear.h"

namespace shearlab::engine::contact {

template <class V>
struct RollingResultT {
  V moment = V::Zero();      // on body 1 (its opposite acts on body 2); also the history
  bool slipping = false;     // |M| reached the limit mu_r Fn R_bar
  bool large_turn = false;   // see rotate_into_plane
  double dissipation = 0.0;  // J this step, >= 0
};

// Branch-free like the rest of the law (linear.h). With kr = 0 the moment stays zero.
template <bool Exact = true, class V>
SHEARLAB_INLINE RollingResultT<V> rolling_moment(const Params& p, const KinematicsT<V>& k, double fn,
                                                 const V& stored) {
  RollingResultT<V> r;
  // Bending only: the twisting component (along the normal) is removed.
  const V spin = k.relative_spin - k.relative_spin.dot(k.normal) * k.normal;
  const V old = rotate_into_plane<Exact>(stored, k.normal, r.large_turn);
  const V trial = old - (p.kr * k.dt) * spin;
  const double limit = p.rolling_limit_per_fn * std::abs(fn);  // as for sliding
  const double t2 = trial.squaredNorm();
  const bool slip = t2 > limit * limit;  // implies t2 > 0
  const V capped = trial * (limit / std::sqrt(slip ? t2 : 1.0));
  // As for sliding: the mean moment of the step times the plastic rotation.
  const double lost = 0.5 * (old + capped).dot(trial - capped) / (p.kr > 0.0 ? p.kr : 1.0);
  r.moment = select(slip, capped, trial);
  r.slipping = slip;
  r.dissipation = slip ? lost : 0.0;
  return r;
}

}  // namespace shearlab::engine::contact
