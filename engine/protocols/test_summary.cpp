// The scalars of summary.json: reached e0 and sigma_z0, final and peak states, critical state,
// N_liq.
#include "engine/protocols/test_run.h"

#include <omp.h>
#include <algorithm>
#include <cmath>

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
    auto ratio = [](const SeriesRow& r) {
      return r.sigma_z_top_kPa > 0 ? r.tau_top_kPa / r.sigma_z_top_kPa : 0.0;
    };
    s.final_stress_ratio = ratio(rows_.back());
    for (const auto& r : rows_) {
      const double q = std::abs(ratio(r));
      if (q > s.peak_stress_ratio) {
        s.peak_stress_ratio = q;
        s.peak_gamma = r.gamma;
      }
    }
    if (!is_cyclic(t_.protocol)) {
      // Critical state: stress ratio and void ratio flat over the last 5 % of strain. It is
      // a state of the material, judged on the whole specimen's stress (Love-Weber, as in
      // the periodic cell): in the box the top plate's ratio keeps falling as the hinged
      // side walls tilt and carry a growing share of the load (docs/apparatus.md).
      auto specimen_ratio = [](const SeriesRow& r) {
        return r.sigma_z_specimen_kPa > 0 ? r.tau_specimen_kPa / r.sigma_z_specimen_kPa : 0.0;
      };
      const double from = rows_.back().gamma - 0.05;
      double q_lo = INFINITY, q_hi = -INFINITY, e_lo = INFINITY, e_hi = -INFINITY, q_sum = 0,
             e_sum = 0, s_sum = 0;
      int n = 0;
      for (const auto& r : rows_) {
        if (r.gamma < from) continue;
        const double q = specimen_ratio(r);
        q_lo = std::min(q_lo, q);
        q_hi = std::max(q_hi, q);
        e_lo = std::min(e_lo, r.e);
        e_hi = std::max(e_hi, r.e);
        q_sum += q;
        e_sum += r.e;
        s_sum += r.sigma_z_specimen_kPa;
        ++n;
      }
      if (n >= 3 && from > 0) {
        const double q_mean = q_sum / n;
        s.critical_reached = (q_hi - q_lo) < 0.1 * std::abs(q_mean) && (e_hi - e_lo) < 0.01;
        if (s.critical_reached) {
          s.critical_stress_ratio = q_mean;
          s.critical_e = e_sum / n;
          s.critical_sigma_z_kPa = s_sum / n;
        }
      }
    }
  }
  for (std::size_t c = 0; c < 4; ++c)
    s.n_liq[c] = tracker_.cycles_to_liquefaction(static_cast<LiquefactionCriterion>(c));
  return s;
}
}  // namespace shearlab::engine::detail
