// Stress-controlled cyclic loading: tau = CSR sigma_z0 sin(2 pi t / T) followed by a servo, and the
// period chosen from the inertial-number limit.
#include "engine/protocols/test_run.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include "engine/protocols/loading_rate.h"

namespace shearlab::engine::detail {

// Never load faster than 500 times the time a wave needs to cross the specimen at the
// speed of a chain of contacts (d50 sqrt(kn / m), an upper bound): beyond that the
// response turns dynamic, strains stop following the rate and the adaptation would run away.
double TestRun::shortest_period() const {
  const double kn = normal_stiffness_ball_ball(t_.material.e_star, d_.r50, d_.r50);
  const double m = d_.rho * 4.0 / 3.0 * std::numbers::pi * d_.r50 * d_.r50 * d_.r50;
  return 500.0 * t_.specimen.height / (d_.d50 * std::sqrt(kn / m));
}

// Peak rate the cyclic servo may drive: 20 times the limit's rate at sigma_z0 (lets the
// strain diverge at liquefaction while keeping the plate's motion bounded).
double TestRun::cyclic_speed_cap() const {
  return 20.0 *
         strain_rate_at_inertial_number(t_.shear.inertial_number_max, d_.d50, d_.rho, t_.sigma_z0) *
         current_height();
}

// tau = CSR sigma_z0 sin(phase), phase advancing 2 pi per period. With an automatic
// period, T is re-chosen at every quarter cycle (tau at zero or at its peak; each
// quarter holds a zero crossing, where the strain rate peaks) so that the largest
// strain rate of the quarter just done gives half the inertial-number limit; it may
// shrink by at most 16 times and grow by at most 2 times per quarter. Quasi-static
// response does not depend on the rate, so this keeps I bounded at the least cost;
// the first period (from the consolidation's stiffness) errs on the slow side.
void TestRun::advance_phase() {
  s_.phase += 2 * std::numbers::pi * sim_->timestep() / s_.period;
  const int quarter = static_cast<int>(std::floor(s_.phase / (0.5 * std::numbers::pi)));
  if (quarter == s_.half_cycle) return;
  s_.half_cycle = quarter;
  if (!t_.shear.period && s_.half_cycle_max_rate > 0) {
    const double sigma = std::max(plate_stresses(*sim_, box_).sigma_top, 1e-3 * t_.sigma_z0);
    const double measured = inertial_number(s_.half_cycle_max_rate, d_.d50, d_.rho, sigma);
    s_.period *= std::clamp(measured / (0.5 * t_.shear.inertial_number_max), 1.0 / 16.0, 2.0);
    s_.period = std::max(s_.period, shortest_period());
  }
  s_.half_cycle_max_rate = 0;
}

// tau = CSR sigma'_z0 sin(2 pi t / T), followed by a servo on the plate's velocity.
double TestRun::cyclic_servo_velocity() const {
  const double tau = t_.shear.csr * sigma_z0_reached() * std::sin(s_.phase);
  const double applied = -sim_->wall_load(box_.top).force.x();
  return horizontal_servo_velocity(box_.top, tau * box_.area() - applied, cyclic_speed_cap());
}

}  // namespace shearlab::engine::detail
