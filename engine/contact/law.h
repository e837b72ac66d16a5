#pragma once
#include "engine/vec.h"
// The whole contact law in one call: (params, kinematics, history) -> (force, moment,
// new history). The force loop calls only this.
#include "engine/contact/linear.h"
#include "engine/contact/rolling.h"

namespace shearlab::engine::contact {

struct Outcome {
  Vec3 force = Vec3::Zero();           // on body 2 (body 1 gets the opposite)
  Vec3 rolling_moment = Vec3::Zero();  // on body 1 (body 2 gets the opposite)
  History history;
  double normal_force = 0.0;
  bool sliding = false;
  bool rolling_slip = false;
  double slip_dissipation = 0.0;     // J this step
  double rolling_dissipation = 0.0;  // J this step
  double dashpot_dissipation = 0.0;  // J this step
};

SHEARLAB_INLINE Outcome evaluate(const Params& p, const Kinematics& k, const History& h) {
  Outcome o;
  const NormalResult n = normal_force(p, k);
  const ShearResult s = shear_force(p, k, n.force, h.shear_force);
  const RollingResult r = rolling_moment(p, k, n.force, h.rolling_moment);
  o.force = n.force * k.normal + s.total;
  o.rolling_moment = r.moment;
  o.history.shear_force = s.elastic;
  o.history.rolling_moment = r.moment;
  o.normal_force = n.force;
  o.sliding = s.sliding;
  o.rolling_slip = r.slipping;
  o.slip_dissipation = s.slip_dissipation;
  o.rolling_dissipation = r.dissipation;
  o.dashpot_dissipation = (n.dashpot_power + s.dashpot_power) * k.dt;
  return o;
}

// Elastic energy held by one contact (for the energy balance).
SHEARLAB_INLINE double elastic_energy(const Params& p, double overlap, const History& h) {
  double e = 0.5 * p.kn * overlap * overlap;
  if (p.ks > 0.0) e += h.shear_force.squaredNorm() / (2.0 * p.ks);
  if (p.kr > 0.0) e += h.rolling_moment.squaredNorm() / (2.0 * p.kr);
  return e;
}

}  // namespace shearlab::engine::contact
