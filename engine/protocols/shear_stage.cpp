// Shear: its start (rate or period from the inertial-number limit) and the monotonic steps
// (drained, undrained, periodic).
#include "engine/protocols/test_run.h"

#include <algorithm>
#include <cmath>
#include "engine/protocols/loading_rate.h"

namespace shearlab::engine::detail {

void TestRun::start_shear() {
  s_.shear_t0 = sim_->time();
  if (is_periodic(t_.protocol))
    s_.gamma0 = sim_->cell().shear_strain;
  else
    s_.u0 = box_.top_displacement(*sim_);
  const bool undrained = !is_drained(t_.protocol);
  if (is_cyclic(t_.protocol)) {
    const double g0 = shear_modulus_from_constrained(s_.constrained_modulus);
    s_.period = t_.shear.period
                    ? *t_.shear.period
                    : automatic_cyclic_period(t_.shear.inertial_number_max, d_.d50, d_.rho,
                                              t_.sigma_z0, t_.shear.csr, g0 > 0 ? g0 : 1e7);
    // The stiffness estimate from consolidation is far too soft for a loose specimen;
    // start within [1, 4] times the shortest period and let the adaptation settle it.
    if (!t_.shear.period)
      s_.period = std::clamp(s_.period, shortest_period(), 4.0 * shortest_period());
  } else {
    s_.strain_rate = t_.shear.strain_rate
                         ? *t_.shear.strain_rate
                         : automatic_strain_rate(t_.shear.inertial_number_max, d_.d50, d_.rho,
                                                 t_.sigma_z0, undrained);
  }
  if (is_periodic(t_.protocol)) sim_->set_shear_rate(s_.strain_rate);
  if (!is_periodic(t_.protocol)) {
    sim_->set_wall_velocity(box_.bottom, Vec3::Zero());  // fixed again after consolidation
    drive_top_plate(*sim_, box_, 0.0, 0.0);
  }
  enter(Stage::shear);
  s_.next_output = 0;
  s_.next_snapshot = 0;
  output_if_due();
}

double TestRun::gamma() const {
  return is_periodic(t_.protocol) ? sim_->cell().shear_strain - s_.gamma0
                                  : (box_.top_displacement(*sim_) - s_.u0) / box_.height(*sim_);
}

double TestRun::cycles() const {
  return is_cyclic(t_.protocol) ? s_.phase / (2 * std::numbers::pi) : 0.0;
}

void TestRun::shear() {
  const int chunk = 500;
  for (int k = 0; k < chunk && s_.stage == Stage::shear; ++k) {
    shear_step();
    output_if_due();
  }
  const double fraction =
      is_cyclic(t_.protocol) ? cycles() / t_.shear.n_cycles_max : gamma() / t_.shear.gamma_max;
  report(is_cyclic(t_.protocol) ? "cyclic" : "shear", 0.1 + 0.9 * std::clamp(fraction, 0.0, 1.0));
}

void TestRun::shear_step() {
  if (t_.protocol == Protocol::periodic_drained_simple_shear) {
    // sigma_zz held by the cell height (as in consolidation), with a strain-rate cap of
    // 10 times the shear rate: dilation rates stay far below it.
    control_vertical_stress(t_.sigma_z0, 10.0 * s_.strain_rate * current_height());
    return;
  }
  if (is_periodic(t_.protocol)) {
    sim_->step(1);  // constant volume; the cell shears at s_.strain_rate
    return;
  }
  const double h = box_.height(*sim_);
  double vx = 0, vz = 0;
  switch (t_.protocol) {
    case Protocol::drained_monotonic:
      vx = s_.strain_rate * h;
      vz = vertical_servo_velocity(t_.sigma_z0, 2.0 * s_.strain_rate * h);
      break;
    case Protocol::undrained_monotonic:
      vx = s_.strain_rate * h;
      break;
    case Protocol::undrained_cyclic:
      vx = cyclic_servo_velocity();
      break;
    case Protocol::periodic_simple_shear:
    case Protocol::periodic_drained_simple_shear:
      break;
  }
  drive_top_plate(*sim_, box_, vx, vz);
  sim_->step(1);
  if (is_cyclic(t_.protocol)) advance_phase();
}
}  // namespace shearlab::engine::detail
