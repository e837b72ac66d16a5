#pragma once
#include "engine/vec.h"
// The whole contact law in one call: (params, kinematics, history) -> (force, moment,
// new history). The force loop calls only this.
#include "engine/contact/linear.h"
#include "engine/contact/rolling.h"

namespace shearlab::engine::contact {

template <class V>
struct OutcomeT {
  V force = V::Zero();           // on body 2 (body 1 gets the opposite)
  V rolling_moment = V::Zero();  // on body 1 (body 2 gets the opposite)
  HistoryT<V> history;
  double normal_force = 0.0;
  bool sliding = false;
  bool rolling_slip = false;
  bool large_turn = false;  // computed with Exact = false and must be redone exactly
  double slip_dissipation = 0.0;     // J this step
  double rolling_dissipation = 0.0;  // J this step
  double dashpot_dissipation = 0.0;  // J this step
};
using Outcome = OutcomeT<Vec3>;

// Rolling = false leaves the rolling part out at compile time (the batched loop decides
// once per step); true with kr = 0 gives the same result. Exact: see rotate_into_plane.
template <bool Rolling, bool Exact = true, class V>
SHEARLAB_INLINE OutcomeT<V> evaluate_law(const Params& p, const KinematicsT<V>& k, const HistoryT<V>& h) {
  OutcomeT<V> o;
  const NormalResult n = normal_force(p, k);
  const ShearResultT<V> s = shear_force<Exact>(p, k, n.force, h.shear_force);
  o.force = n.force * k.normal + s.total;
  o.history.shear_force = s.elastic;
  o.normal_force = n.force;
  o.sliding = s.sliding;
  o.large_turn = s.large_turn;
  o.slip_dissipation = s.slip_dissipation;
  o.dashpot_dissipation = (n.dashpot_power + s.dashpot_power) * k.dt;
  if constexpr (Rolling) {
    const RollingResultT<V> r = rolling_moment<Exact>(p, k, n.force, h.rolling_moment);
    o.rolling_moment = r.moment;
    o.history.rolling_moment = r.moment;
    o.rolling_slip = r.slipping;
    o.large_turn = o.large_turn | r.large_turn;
    o.rolling_dissipation = r.dissipation;
  }
  return o;
}

SHEARLAB_INLINE Outcome evaluate(const Params& p, const Kinematics& k, const History& h) {
  return p.kr > 0.0 ? evaluate_law<true>(p, k, h) : evaluate_law<false>(p, k, h);
}

// Elastic energy held by one contact (for the energy balance).
SHEARLAB_INLINE double elastic_energy(const Params& p, double overlap, const History& h) {
  double e = 0.5 * p.kn * overlap * overlap;
  if (p.ks > 0.0) e += h.shear_force.squaredNorm() / (2.0 * p.ks);
  if (p.kr > 0.0) e += h.rolling_moment.squaredNorm() / (2.0 * p.kr);
  return e;
}

}  // namespace shearlab::engine::contact
