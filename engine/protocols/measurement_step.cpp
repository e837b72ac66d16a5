// One output step: the series row, the snapshots and the decision to stop.
#include "engine/protocols/test_run.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include "engine/measure/love_weber.h"
#include "engine/measure/void_ratio.h"
#include "engine/measure/wall_profile.h"
#include "engine/protocols/loading_rate.h"

namespace shearlab::engine::detail {

void TestRun::output_if_due() {
  const bool cyclic = is_cyclic(t_.protocol);
  const double now = cyclic ? cycles() : gamma();
  // Cyclic: at least 20 rows per cycle (the liquefaction criteria need them).
  const double interval = cyclic ? std::min(1.0 / 20.0, static_cast<double>(t_.shear.n_cycles_max) /
                                                            t_.numerics.output_points)
                                 : t_.shear.gamma_max / t_.numerics.output_points;
  bool end = cyclic ? now >= t_.shear.n_cycles_max : now >= t_.shear.gamma_max;
  if (now >= s_.next_output || end) {
    const SeriesRow row = measure();
    rows_.push_back(row);
    if (row.time_s > s_.last_time)
      s_.half_cycle_max_rate =
          std::max(s_.half_cycle_max_rate,
                   std::abs(row.gamma - s_.last_gamma) / (row.time_s - s_.last_time));
    s_.last_gamma = row.gamma;
    s_.last_time = row.time_s;
    s_.next_output = (std::floor(now / interval + 1e-9) + 1) * interval;
    if (cyclic) {
      tracker_.add(row.cycle, row.gamma, row.tau_top_kPa, row.sigma_z_top_kPa, row.r_u);
      if (tracker_.reached(t_.stop)) {
        end = true;
        set_stop_reason(("liquefaction (" +
                         std::string(liquefaction_criterion_names[static_cast<int>(t_.stop)]) + ")")
                            .c_str());
      } else if (end) {
        set_stop_reason("n_cycles_max reached without liquefaction");
      }
    } else if (end) {
      set_stop_reason("gamma_max reached");
    }
    if (!tracker_.any_reached()) s_.max_inertial = std::max(s_.max_inertial, row.inertial_number);
    check_stability();
  }
  // Snapshots at the listed strains (monotonic) or at the start of the listed cycles.
  if (cyclic) {
    const auto& list = t_.numerics.snapshot_cycles;
    while (s_.next_snapshot < static_cast<int>(list.size()) && cycles() >= list[s_.next_snapshot])
      take_snapshot();
  } else {
    const auto& list = t_.numerics.snapshot_gammas;
    while (s_.next_snapshot < static_cast<int>(list.size()) && gamma() >= list[s_.next_snapshot])
      take_snapshot();
  }
  // The final state, unless a listed snapshot was just taken of it (a listed strain or cycle
  // equal to the end one): two snapshots of one step would share their time.
  if (end) {
    if (snapshots_.empty() || snapshots_.back().time_s != shear_time()) take_snapshot(false);
    enter(Stage::done);
  }
}

void TestRun::set_stop_reason(const char* text) {
  std::strncpy(s_.stop_reason, text, sizeof s_.stop_reason - 1);
}

SeriesRow TestRun::measure() const {
  SeriesRow r;
  r.time_s = shear_time();
  r.gamma = gamma();
  r.cycle = cycles();
  const double v = volume();
  const Eigen::Matrix3d sigma = love_weber_stress(*sim_, v, true);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r.stress_tensor_kPa[3 * a + b] = sigma(a, b) * kPa;
  r.tau_specimen_kPa = -0.5 * (sigma(0, 2) + sigma(2, 0)) * kPa;
  r.sigma_z_specimen_kPa = sigma(2, 2) * kPa;
  if (is_periodic(t_.protocol)) {
    r.tau_top_kPa = r.tau_bottom_kPa = r.tau_specimen_kPa;
    r.sigma_z_top_kPa = r.sigma_z_bottom_kPa = r.sigma_z_specimen_kPa;
  } else {
    const PlateStresses p = plate_stresses(*sim_, box_);
    r.tau_top_kPa = p.tau_top * kPa;
    r.tau_bottom_kPa = p.tau_bottom * kPa;
    r.sigma_z_top_kPa = p.sigma_top * kPa;
    r.sigma_z_bottom_kPa = p.sigma_bottom * kPa;
  }
  r.e = void_ratio(v, d_.solids);
  r.r_u = 1.0 - r.sigma_z_top_kPa / (sigma_z0_reached() * kPa);
  std::size_t pairs = 0, walls = 0, sliding = 0, rolling = 0;
  sim_->for_each_contact([&](const ContactRecord& c) {
    (c.with_wall ? walls : pairs) += 1;
    sliding += c.sliding;
    rolling += c.rolling_slip;
  });
  const std::size_t all = pairs + walls;
  // Per specimen grain: a contact with a plate's glued grain is a wall contact.
  r.coordination = (2.0 * pairs + walls) / static_cast<double>(specimen_count());
  r.sliding_fraction = all ? static_cast<double>(sliding) / all : 0.0;
  r.rolling_fraction = all ? static_cast<double>(rolling) / all : 0.0;
  // Cyclic: the mean rate since the previous row (the servo's plate velocity is noisy).
  const double rate =
      is_periodic(t_.protocol) ? s_.strain_rate
      : is_cyclic(t_.protocol)
          ? (r.time_s > s_.last_time ? std::abs(r.gamma - s_.last_gamma) / (r.time_s - s_.last_time)
                                     : 0.0)
          : std::abs(sim_->wall(box_.top).velocity.x()) / box_.height(*sim_);
  r.inertial_number = inertial_number(rate, d_.d50, d_.rho, r.sigma_z_top_kPa / kPa);
  const EnergyReport e = sim_->energy();
  r.kinetic_J = e.kinetic;
  r.elastic_J = e.elastic;
  r.friction_dissipated_J = e.ledger.friction_dissipated;
  r.rolling_dissipated_J = e.ledger.rolling_dissipated;
  r.damping_J = e.ledger.damping_dissipated + e.ledger.dashpot_dissipated;
  r.boundary_work_J = e.ledger.boundary_work;
  return r;
}

void TestRun::take_snapshot(bool listed) {
  Snapshot s;
  s.gamma = gamma();
  s.cycle = cycles();
  s.time_s = shear_time();
  const Particles& p = sim_->particles();
  // The specimen's grains only (the plates' glued grains are part of the plates).
  for (std::size_t i = 0; i < specimen_count(); ++i) {
    for (int a = 0; a < 3; ++a) {
      s.position.push_back(p.position[i][a]);
      s.velocity.push_back(p.velocity[i][a]);
      s.rotation.push_back(p.rotation[i][a]);
    }
    s.radius.push_back(p.radius[i]);
    s.mu_r.push_back(p.rolling_friction[i]);
  }
  sim_->for_each_contact([&](const ContactRecord& c) {
    if (c.with_wall) return;  // particle-particle network; walls appear in top_wall
    s.pair.push_back(c.first);
    s.pair.push_back(c.second);
    for (int a = 0; a < 3; ++a) {
      s.force.push_back(c.force[a]);
      s.branch.push_back(c.branch[a]);
    }
    s.sliding.push_back(c.sliding ? 1 : 0);
  });
  if (!is_periodic(t_.protocol)) {
    std::vector<WallContactForce> wall;
    const double left_end = sim_->wall(box_.top).point.x() - 0.5 * box_.length;
    for (const auto& c : sim_->wall_contact_points(box_.top))
      wall.push_back({c.point.x() - left_end, -c.force.x(), c.force.z()});
    const WallProfile prof = bin_wall_profile(wall, box_.length, box_.thickness, kProfileBins);
    s.wall_x_mm = prof.x_mm;
    s.wall_tau_kPa = prof.tau_kPa;
    s.wall_sigma_z_kPa = prof.sigma_z_kPa;
  }
  snapshots_.push_back(std::move(s));
  if (listed) ++s_.next_snapshot;
}
}  // namespace shearlab::engine::detail
