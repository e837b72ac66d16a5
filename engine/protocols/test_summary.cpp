// The scalars of summary.json: reached e0 and sigma_z0, final and peak states, critical state,
// N_liq.
#include "engine/protocols/test_run.h"

#include <omp.h>

#include "engine/measure/path_states.h"

namespace shearlab::engine::detail {

TestSummary TestRun::summary() const {
  TestSummary s;
  s.test_id = t_.test_id;
  s.protocol = protocol_name(t_.protocol);
  s.spec_hash = t_.spec_hash;
  s.engine_version = t_.engine_version;
  s.n_particles = static_cast<std::int64_t>(specimen_count());  // the plates' glued grains not counted
  s.steps = s_.earlier_pass_steps + static_cast<std::int64_t>(sim_->step_count());
  s.wall_time_s = wall_time();
  s.threads = o_.threads > 0 ? o_.threads : omp_get_max_threads();
  s.e0 = s_.e_consolidated;
  s.generation_automatic = !t_.specimen.generation_friction;
  s.generation_friction = s_.generation_friction;
  s.generation_friction_scale = s.generation_automatic ? s_.friction_scale : 1.0;
  s.generation_e = s_.e_generated;
  s.generation_e0 = s_.e0_generation;
  s.generation_passes = s_.generation_pass;
  s.failure_line_tan_phi = tracker_.thresholds().failure_stress_ratio;
  s.sigma_z0_kPa = s_.sigma_consolidated * kPa;
  if (is_cyclic(t_.protocol)) {
    s.csr = t_.shear.csr;
    s.period_s = s_.period;
  }
  s.strain_rate_per_s = s_.strain_rate;
  s.density_scaling = t_.numerics.density_scaling;
  s.local_damping = t_.numerics.local_damping;
  s.timestep_s = sim_->timestep();
  s.max_inertial_number = s_.max_inertial;
  s.inertial_limit_exceeded = s_.max_inertial > t_.shear.inertial_number_max;
  s.stop_reason = s_.stop_reason;
  if (!rows_.empty()) {
    s.final_state = rows_.back();
    const SeriesRow& last = rows_.back();
    s.final_stress_ratio = last.sigma_z_top_kPa > 0 ? last.tau_top_kPa / last.sigma_z_top_kPa : 0.0;
    const PeakState peak = peak_state(rows_);
    s.peak_stress_ratio = peak.stress_ratio;
    s.peak_gamma = peak.gamma;
    if (!is_cyclic(t_.protocol)) {
      if (const auto c = critical_state(rows_)) {
        s.critical_reached = true;
        s.critical_stress_ratio = c->stress_ratio;
        s.critical_e = c->e;
        s.critical_sigma_z_kPa = c->sigma_z_kPa;
      }
    }
  }
  for (std::size_t c = 0; c < 4; ++c)
    s.n_liq[c] = tracker_.cycles_to_liquefaction(static_cast<LiquefactionCriterion>(c));
  return s;
}
}  // namespace shearlab::engine::detail
