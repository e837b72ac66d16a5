// Specimen generation: the grains placed at random, then radius expansion to e0.
#include "engine/protocols/test_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include "core/errors.h"
#include "engine/measure/void_ratio.h"
#include "engine/protocols/specimen_generation.h"

namespace shearlab::engine::detail {

Derived derive(const TestDefinition& t, double e0_generation) {
  Derived d;
  d.d_max = t.psd.d_max();
  d.d50 = t.psd.diameter_at_passing(0.5);
  d.r50 = 0.5 * d.d50;
  d.rho = t.material.particle_density * t.numerics.density_scaling;
  d.geometry = {t.specimen.length, t.specimen.height, t.specimen.thickness_dmax * d.d_max};
  if (t.material.plate_roughness == PlateRoughness::glued_grains) {
    d.plates = plate_grain_layout(d.geometry, d.r50, t.source);
    d.plate_volume = 2.0 * static_cast<double>(d.plates.count()) * d.plates.protruding_volume();
  }
  const double area = d.geometry.length * d.geometry.thickness;
  const double box = area * d.geometry.height - d.plate_volume;
  // The grains are the same in every pass (sampled to fill the nominal box at e0); a later
  // pass grows them in a box as much taller as its target is looser, so that consolidation
  // brings the specimen back near its nominal height.
  d.radii = sample_radii(t.psd, box / (1.0 + t.specimen.e0), t.seed);
  if (e0_generation != t.specimen.e0)
    d.geometry.height = (box * (1.0 + e0_generation) / (1.0 + t.specimen.e0) + d.plate_volume) / area;
  if (d.radii.empty())
    throw InputError(t.source, "specimen", "the specimen is too small for a single grain");
  d.solids = solid_volume(d.radii);
  d.sphericity = sample_sphericity(t.sphericity, d.radii.size(), t.seed);
  d.mu_r.resize(d.radii.size());
  for (std::size_t i = 0; i < d.radii.size(); ++i)
    d.mu_r[i] = t.material.rolling_friction ? *t.material.rolling_friction
                                            : rolling_friction_from_sphericity(d.sphericity[i]);
  for (double mu : d.mu_r) d.plate_mu_r += mu / static_cast<double>(d.mu_r.size());
  return d;
}

ContactModel contact_model(const MaterialDefinition& m, double friction) {
  ContactModel c;
  c.e_star = m.e_star;
  c.kratio = m.kratio;
  c.friction = friction;
  c.normal_damping_ratio = m.normal_damping_ratio;
  c.shear_damping_ratio = m.shear_damping_ratio;
  c.rolling_resistance = true;
  c.rolling_mixing = m.rolling_mixing;
  return c;
}

void TestRun::build() {
  // Automatic generation starts at the material's own friction (the loosest packing that
  // friction holds) and lowers it; a given generation friction is used throughout.
  const bool automatic = !t_.specimen.generation_friction;
  if (s_.e0_generation == 0) s_.e0_generation = t_.specimen.e0;
  s_.generation_friction = automatic ? t_.material.friction : *t_.specimen.generation_friction;
  s_.friction_scale = 1.0;
  s_.radius_factor = o_.growth.initial_radius_factor;
  s_.friction_log_step = std::log(o_.growth.friction_step);
  if (automatic) s_.stage = Stage::pressure_growth;
  SimulationSettings s;
  s.contact = contact_model(t_.material, s_.generation_friction);
  s.timestep_safety = t_.numerics.timestep_safety;
  s.local_damping = t_.numerics.local_damping;
  s.density_scaling = t_.numerics.density_scaling;
  s.threads = o_.threads;
  s.seed = t_.seed;
  const auto& g = d_.geometry;
  const bool periodic = is_periodic(t_.protocol);
  PeriodicCell cell;
  if (periodic) {
    cell.lo = Vec3::Zero();
    cell.hi = {g.length, g.thickness, g.height};
    cell.periodic = {true, true, true};
  } else {
    cell = shear_box_cell(g, 0.5 * g.height);
  }
  sim_ = std::make_unique<Simulation>(s, cell);
  if (!periodic) {
    box_ = add_shear_box_walls(*sim_, g, s_.generation_friction, s_.generation_friction);
    s_.top_x0 = box_.top_x0;  // the side walls follow u = x_top - top_x0 from the start
  }
  std::vector<double> small(d_.radii);
  const double f0 = o_.growth.initial_radius_factor;
  for (double& r : small) r *= f0;
  // Glued grains reach into the box: the specimen's grains start clear of them.
  const double reach = d_.plates.count() > 0 ? d_.plates.protrusion() : 0.0;
  const auto x = place_without_overlap(small, Vec3(0.0, 0.0, reach), Vec3(g.length, g.thickness, g.height - reach),
                                       periodic, true, periodic, t_.seed);
  for (std::size_t i = 0; i < small.size(); ++i) {
    ParticleSpec p;
    p.position = x[i];
    p.radius = small[i];
    p.density = t_.material.particle_density;
    p.rolling_friction = d_.mu_r[i];
    p.sphericity = d_.sphericity[i];
    sim_->add_particle(p);
  }
  if (d_.plates.count() > 0) {
    // They keep their size while the specimen's radii grow (grow() and the servo touch
    // only [0, specimen_count())).
    ParticleSpec p;
    p.density = t_.material.particle_density;
    p.rolling_friction = d_.plate_mu_r;
    add_plate_grains(*sim_, box_, d_.plates, p);
  }
}

void TestRun::restore_box() {
  if (is_periodic(t_.protocol)) return;
  // Walls are added in a fixed order by add_shear_box_walls.
  box_.bottom = 0;
  box_.top = 1;
  box_.left = 2;
  box_.right = 3;
  box_.length = d_.geometry.length;
  box_.thickness = d_.geometry.thickness;
  box_.top_x0 = s_.top_x0;
}

void TestRun::grow() {
  const auto& g = o_.growth;
  ++s_.growth_increment;
  const double f = growth_factor(g, s_.growth_increment);
  for (std::size_t i = 0; i < d_.radii.size(); ++i) sim_->set_radius(i, d_.radii[i] * f);
  sim_->step(static_cast<std::uint64_t>(g.relax_steps));
  if (s_.growth_increment >= g.increments) enter(Stage::settle);
  report("generation", 0.05 * s_.growth_increment / g.increments);
}

void TestRun::set_radius_factor(double f) {
  s_.radius_factor = f;
  for (std::size_t i = 0; i < d_.radii.size(); ++i) sim_->set_radius(i, d_.radii[i] * f);
}

void TestRun::set_generation_friction(double scale) {
  // Sliding and rolling friction scaled together: rolling resistance alone (mu_r 0.5 for
  // S = 0.9) keeps a frictionless packing far from dense.
  s_.friction_scale = scale;
  s_.generation_friction = scale * t_.material.friction;
  sim_->set_contact_model(contact_model(t_.material, s_.generation_friction));
  set_rolling_friction_scale(scale);
  if (!is_periodic(t_.protocol))
    for (std::size_t w : {box_.bottom, box_.top, box_.left, box_.right})
      sim_->set_wall_friction(w, s_.generation_friction);
}

void TestRun::set_rolling_friction_scale(double scale) {
  for (std::size_t i = 0; i < d_.mu_r.size(); ++i) sim_->set_rolling_friction(i, scale * d_.mu_r[i]);
  for (std::size_t i = specimen_count(); i < sim_->particle_count(); ++i)
    sim_->set_rolling_friction(i, scale * d_.plate_mu_r);  // the plates' grains
}

// Automatic generation (docs/apparatus.md): in the fixed box, the radii follow a servo on
// the mean stress toward p_gen; at each friction level, once the packing is at p_gen and
// quiet, the friction is lowered (the skeleton slides into a denser state, the servo grows
// the radii to keep p_gen), until the radii reach their sampled sizes: e = e0 exactly.
// Lowering is geometric, with steps shrunk as the radii near their sizes (a secant on the
// last level's growth) so the last level does not overshoot much.
void TestRun::grow_under_pressure() {
  const GrowthSettings& g = o_.growth;
  const double target = g.pressure_fraction * t_.sigma_z0;
  // Radii stop at their sampled sizes, unless e0 was found out of reach: then the range is
  // measured, the radii growing beyond while the periodic thickness still holds the
  // neighbour build's 2 (2 R_max + skin), the automatic skin 0.4 R_min growing with them
  // (a narrow grading reaches that bound before 0.45 thickness_dmax).
  double cap = 1.0;
  if (s_.range_only) {
    const auto [r_min, r_max] = std::minmax_element(d_.radii.begin(), d_.radii.end());
    const double fits = 0.999 * d_.geometry.thickness / (2.0 * (2.0 * *r_max + 0.4 * *r_min));
    cap = std::max(1.0, std::min(0.45 * t_.specimen.thickness_dmax, fits));
  }
  constexpr int kUpdates = 10;
  for (int k = 0; k < kUpdates; ++k) {
    const GrowthResponse r = growth_response(*sim_, volume());
    const double f = std::min(cap, s_.radius_factor * (1.0 + growth_step(r, target, g.servo_gain,
                                                                         g.max_growth_per_update)));
    if (f != s_.radius_factor) set_radius_factor(f);
    sim_->step(static_cast<std::uint64_t>(g.servo_interval));
  }
  s_.stage_steps += kUpdates * g.servo_interval;
  const double p = growth_response(*sim_, volume()).pressure;
  const bool quiet = unbalanced_force_ratio(*sim_) < g.settle_ratio;
  const bool at_pressure = std::abs(p / target - 1.0) < g.pressure_tolerance;
  const bool at_cap = s_.radius_factor >= cap && p < target * (1.0 + g.pressure_tolerance);
  // A level ends when the packing is at p_gen (or the radii at their cap) and quiet, or
  // after level_max_steps once it carries at least half of p_gen.
  const bool timed_out =
      s_.stage_steps >= g.level_max_steps && (p > 0.5 * target || s_.radius_factor >= cap);
  const double e = void_ratio_at_radius_factor(s_.e0_generation, s_.radius_factor);
  report("generation", 0.06 * std::clamp((s_.radius_factor - g.initial_radius_factor) /
                                             (1.0 - g.initial_radius_factor),
                                         0.0, 1.0));
  if (!((quiet && (at_pressure || at_cap)) || timed_out)) return;
  if (s_.friction_levels == 0 && !s_.range_only) {
    if (at_cap && !at_pressure) {
      // Even the material's friction does not hold p_gen at e0: looser than reachable.
      s_.range_only = true;
      s_.stage_steps = 0;
      return;
    }
    s_.e_loosest = e;
  }
  if (s_.range_only && s_.friction_levels == 0) s_.e_loosest = e;
  if (!s_.range_only && at_cap) {
    // The radii have their sampled sizes: the box holds e0 (the pressure may be a little
    // below p_gen after the last friction step; consolidation takes it to sigma_z0).
    set_radius_factor(1.0);
    enter(Stage::settle);
    return;
  }
  if (s_.friction_scale == 0.0) {
    s_.e_densest = e;
    s_.densest_is_bound = s_.radius_factor >= cap;  // the radii could not grow further
    if (redo_previous_pass()) return;
    throw_unreachable_e0();
  }
  // Lower the friction. Near the end, aim the next level's growth at half the remaining
  // gap, judged by how far the last level grew the radii.
  if (!s_.range_only && s_.friction_levels > 0) {
    const double grew = s_.radius_factor - s_.level_radius_factor;
    if (grew > 0)
      s_.friction_log_step *= std::clamp(0.5 * (1.0 - s_.radius_factor) / grew, 0.25, 2.0);
    s_.friction_log_step = std::clamp(s_.friction_log_step, std::log(0.5), std::log(0.98));
  }
  double scale = s_.friction_scale * std::exp(s_.friction_log_step);
  if (scale < 0.01) scale = 0.0;  // the last level: frictionless
  s_.level_radius_factor = s_.radius_factor;
  ++s_.friction_levels;
  set_generation_friction(scale);
  s_.stage_steps = 0;
}

void TestRun::throw_unreachable_e0() const {
  char pass_note[160] = "";
  if (s_.generation_pass > 1)
    std::snprintf(pass_note, sizeof pass_note,
                  " (generation pass %d: aimed there so that K0 consolidation ends at e0 = %.3f; "
                  "the previous pass consolidated to %.3f)",
                  s_.generation_pass, t_.specimen.e0, s_.e_consolidated_before);
  char range[480];
  std::snprintf(range, sizeof range,
                "unreachable: these grains, grown to carry %.0f kPa, pack between e %s %.3f "
                "(frictionless%s) and e = %.3f (the material's sliding and rolling friction); "
                "asked for e0 = %.3f%s",
                o_.growth.pressure_fraction * t_.sigma_z0 * kPa, s_.densest_is_bound ? "<" : "=",
                s_.e_densest, s_.densest_is_bound ? ", as far as the radii may grow here" : "",
                s_.e_loosest, s_.e0_generation, pass_note);
  throw InputError(t_.source, "specimen.e0", range);
}

void TestRun::settle() {
  sim_->step(200);
  s_.stage_steps += 200;
  const double ratio = unbalanced_force_ratio(*sim_);
  if (ratio < o_.growth.settle_ratio || s_.stage_steps >= o_.growth.settle_max_steps) {
    // The specimen's own friction from here on (it was reduced while the radii grew).
    sim_->set_contact_model(contact_model(t_.material, t_.material.friction));
    set_rolling_friction_scale(1.0);
    if (!is_periodic(t_.protocol)) {
      sim_->set_wall_friction(box_.bottom, t_.material.top_bottom_wall_friction);
      sim_->set_wall_friction(box_.top, t_.material.top_bottom_wall_friction);
      sim_->set_wall_friction(box_.left, t_.material.side_wall_friction);
      sim_->set_wall_friction(box_.right, t_.material.side_wall_friction);
    }
    sim_->set_timestep(sim_->timestep());  // fixed from here: sizes no longer change
    s_.e_generated = void_ratio(volume(), d_.solids);
    enter(Stage::consolidation);
  }
  report("generation", 0.06);
}

// Starts generation pass `pass` from scratch, aimed at `target` (the same grains, a box
// sized for it), remembering the pass before it for the next correction.
void TestRun::start_pass(int pass, double target, double target_before, double reached_before) {
  State fresh;
  fresh.generation_pass = pass;
  fresh.e0_generation = target;
  fresh.e0_generation_before = target_before;
  fresh.e_consolidated_before = reached_before;
  fresh.earlier_pass_steps = s_.earlier_pass_steps + static_cast<std::int64_t>(sim_->step_count());
  s_ = fresh;
  d_ = derive(t_, s_.e0_generation);
  build();
}

// A later pass aimed out of the grains' reach (the correction overshot: a loose target
// whose specimens consolidate by more than the reachable margin) while the pass before it
// consolidated to within e0_acceptance of e0: that specimen is the answer. It is generated
// again (the same target gives the same bits) as the last pass, instead of failing a test
// the previous pass had met. CSL-PDSS-50-e1 (e0 1.00 at 50 kPa) failed so, its second pass
// at 0.970.
bool TestRun::redo_previous_pass() {
  const GrowthSettings& g = o_.growth;
  if (s_.generation_pass < 2 || std::abs(s_.e_consolidated_before - t_.specimen.e0) > g.e0_acceptance)
    return false;
  start_pass(g.max_generation_passes, s_.e0_generation_before, s_.e0_generation_before,
             s_.e_consolidated_before);  // no pass after this one
  return true;
}

// After consolidation: if e missed e0 by more than the tolerance, start generation again
// with radii sampled for a corrected target (K0 consolidation compresses a loose packing
// by a few hundredths, a dense one by less). Returns false when this pass is kept.
bool TestRun::generate_again() {
  const GrowthSettings& g = o_.growth;
  const double miss = s_.e_consolidated - t_.specimen.e0;
  if (std::abs(miss) <= g.e0_tolerance || s_.generation_pass >= g.max_generation_passes)
    return false;
  const double next =
      next_generation_target(t_.specimen.e0, s_.e0_generation, s_.e_consolidated,
                             s_.e0_generation_before, s_.e_consolidated_before, s_.generation_pass);
  start_pass(s_.generation_pass + 1, next, s_.e0_generation, s_.e_consolidated);
  return true;
}
}  // namespace shearlab::engine::detail
