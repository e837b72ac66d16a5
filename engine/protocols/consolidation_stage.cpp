// K0 consolidation to sigma_z0: side walls fixed and vertical with the top servo, or a periodic
// cell shortened along z only; either way the specimen ends it free of shear stress.
#include "engine/protocols/test_run.h"

#include <cmath>
#include "core/errors.h"
#include "engine/apparatus/wall_servo.h"
#include "engine/measure/love_weber.h"
#include "engine/measure/void_ratio.h"
#include "engine/protocols/loading_rate.h"
#include "engine/protocols/specimen_generation.h"

namespace shearlab::engine::detail {

double TestRun::consolidation_speed_cap() const {
  // Ten times the automatic drained shear rate: consolidation is not measured for I.
  return 10.0 *
         automatic_strain_rate(t_.shear.inertial_number_max, d_.d50, d_.rho, t_.sigma_z0, false) *
         t_.specimen.height;
}

void TestRun::consolidate() {
  const double target = t_.sigma_z0;
  const int chunk = 200;
  for (int k = 0; k < chunk; ++k) {
    if (is_periodic(t_.protocol))
      consolidate_cell_step(target, consolidation_speed_cap());
    else
      consolidate_box_step(target, consolidation_speed_cap());
  }
  s_.stage_steps += chunk;
  const ConsolidationStresses now = consolidation_stresses();
  const double sigma = now.sigma_z;
  const double h = current_height();
  // The constrained modulus over the last fifth of the loading (a gas-like start would
  // make an earlier secant far too soft); it sets the first cyclic period.
  if (s_.sigma_half == 0 && sigma >= 0.8 * target) {
    s_.sigma_half = sigma;
    s_.height_half = h;
  }
  const double ratio = unbalanced_force_ratio(*sim_);
  const bool shear_free = now.shear_left < 0.02 * target;
  const bool close = std::abs(sigma / target - 1.0) < 0.01 && ratio < 5e-3 && shear_free;
  s_.converged_checks = close ? s_.converged_checks + 1 : 0;
  check_stability();
  report("consolidation", 0.06 + 0.04 * std::clamp(sigma / target, 0.0, 1.0));
  if (s_.converged_checks >= 3) {
    const double strain = (s_.height_half - h) / h;
    s_.constrained_modulus = strain > 0 ? (sigma - s_.sigma_half) / strain : 0.0;
    s_.e_consolidated = void_ratio(volume(), d_.solids);
    s_.sigma_consolidated = sigma;
    if (generate_again()) return;
    if (std::abs(s_.e_consolidated - t_.specimen.e0) > o_.growth.e0_acceptance)
      throw InputError(
          t_.source, "specimen.e0",
          "unreachable: the specimen consolidates to e = " + std::to_string(s_.e_consolidated) +
              " instead of " + std::to_string(t_.specimen.e0) +
              (t_.specimen.generation_friction
                   ? " (tune specimen.generation_friction: lower for denser, higher for looser)"
                   : ""));
    start_shear();
  } else if (s_.stage_steps > 5'000'000) {
    throw RuntimeError("consolidation did not reach sigma_z0 within 5e6 steps (sigma_z = " +
                       std::to_string(sigma * kPa) + " kPa)");
  }
}

// sigma_z as vertical_stress() reads it, and the largest shear stress consolidation has
// still to release: the plates' (the specimen's own average follows them to within the
// side walls' share), or the cell's, from the same Love-Weber pass [Pa].
TestRun::ConsolidationStresses TestRun::consolidation_stresses() const {
  if (is_periodic(t_.protocol)) {
    const Eigen::Matrix3d sigma = love_weber_stress(*sim_, sim_->cell().volume());
    return {sigma(2, 2), std::abs(simple_shear_tau(sigma))};
  }
  const PlateStresses p = plate_stresses(*sim_, box_);
  return {p.sigma_top, std::max(std::abs(p.tau_top), std::abs(p.tau_bottom))};
}

// Shortens (or lengthens) the periodic cell along z in proportion to the sigma_zz error,
// for the next 10 steps, at most at speed_cap.
void TestRun::adjust_cell_height(double sigma_zz, double target, double speed_cap) {
  const double error = std::clamp((target - sigma_zz) / target, -1.0, 1.0);
  const double rate = speed_cap / t_.specimen.height;
  sim_->scale_box(2, 1.0 - error * rate * 10 * sim_->timestep());
}

// One step of the periodic cell's consolidation. Every 10 steps the cell's height is
// adjusted in proportion to the sigma_zz error and its shear rate set in proportion to the
// shear stress, with the same gain: a cell compressed along z alone keeps the shear stress
// its generation left (4 % of sigma_z0 in the demo's cell), which would bias the start of
// shear. One Love-Weber pass serves both.
void TestRun::consolidate_cell_step(double target, double speed_cap) {
  if (sim_->step_count() % 10 == 0) {
    const Eigen::Matrix3d sigma = love_weber_stress(*sim_, sim_->cell().volume());
    adjust_cell_height(sigma(2, 2), target, speed_cap);
    const double rate = speed_cap / t_.specimen.height;
    sim_->set_shear_rate(-std::clamp(simple_shear_tau(sigma) / target, -1.0, 1.0) * rate);
  }
  sim_->step(1);
}

double TestRun::current_height() const {
  return is_periodic(t_.protocol) ? sim_->cell().length().z() : box_.height(*sim_);
}

double TestRun::volume() const {
  return is_periodic(t_.protocol) ? sim_->cell().volume() : box_.volume(*sim_) - d_.plate_volume;
}

// sigma_z at the top plate (box) or of the whole periodic cell [Pa].
double TestRun::vertical_stress() const {
  if (is_periodic(t_.protocol)) return love_weber_stress(*sim_, sim_->cell().volume())(2, 2);
  return plate_stresses(*sim_, box_).sigma_top;
}

// One step of the periodic cell under a sigma_zz target (drained periodic shear): every
// 10 steps the cell's height is adjusted in proportion to the stress error.
void TestRun::control_vertical_stress(double target, double speed_cap) {
  if (sim_->step_count() % 10 == 0) adjust_cell_height(vertical_stress(), target, speed_cap);
  sim_->step(1);
}

// One step of the box's consolidation: the top plate's vertical servo to sigma_z0, and
// both plates free of shear. Horizontal servos to tau = 0 release the shear stress that
// consolidation between rough plates locks in (tens of kPa at 200 kPa), which would
// otherwise load the specimen at the start of shear. The top's alone left the bottom
// plate 14 kPa in the demo's loose specimen (the side walls carried the difference) and
// the specimen's average 4 kPa. The bottom plate, an unbounded plane, only slides under
// the grains: the geometry is unchanged, and it is fixed again when shear starts.
void TestRun::consolidate_box_step(double target, double speed_cap) {
  // Each plate moves the way the grains push it.
  const double vx_top = horizontal_servo_velocity(box_.top, sim_->wall_load(box_.top).force.x(), speed_cap);
  const double vx_bottom =
      horizontal_servo_velocity(box_.bottom, sim_->wall_load(box_.bottom).force.x(), speed_cap);
  sim_->set_wall_velocity(box_.bottom, {vx_bottom, 0.0, 0.0});
  drive_top_plate(*sim_, box_, vx_top, vertical_servo_velocity(target, speed_cap));
  sim_->step(1);
}

// A plate's velocity along x that closes `force_error` (target less the grains' push
// along +x, N) by the servo law, with the contacts' shear stiffness (K_c / kratio).
double TestRun::horizontal_servo_velocity(std::size_t wall, double force_error, double speed_cap) const {
  const double ks = wall_contact_stiffness(*sim_, wall, d_.r50) / t_.material.kratio;
  return WallServo{0.5, speed_cap}.velocity(force_error, ks, sim_->timestep());
}

double TestRun::vertical_servo_velocity(double target, double speed_cap) const {
  const WallServo servo{0.5, speed_cap};
  const double force = sim_->wall_load(box_.top).force.z();
  const double k = wall_contact_stiffness(*sim_, box_.top, d_.r50);
  // Too little force: move down (-z).
  return -servo.velocity(target * box_.area() - force, k, sim_->timestep());
}
}  // namespace shearlab::engine::detail
