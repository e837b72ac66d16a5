// Specimen generation: the grains placed at random, then radius expansion to e0.
#include "engine/protocols/test_run.h"

#include <cmath>
#include "core/errors.h"
#include "engine/measure/void_ratio.h"
#include "engine/protocols/specimen_generation.h"

namespace shearlab::engine::detail {

Derived derive(const TestDefinition& t) {
  Derived d;
  d.d_max = t.psd.d_max();
  d.d50 = t.psd.diameter_at_passing(0.5);
  d.r50 = 0.5 * d.d50;
  d.rho = t.material.particle_density * t.numerics.density_scaling;
  d.geometry = {t.specimen.length, t.specimen.height, t.specimen.thickness_dmax * d.d_max};
  const double box = d.geometry.length * d.geometry.height * d.geometry.thickness;
  d.radii = sample_radii(t.psd, box / (1.0 + t.specimen.e0), t.seed);
  if (d.radii.empty())
    throw InputError(t.source, "specimen", "the specimen is too small for a single grain");
  d.solids = solid_volume(d.radii);
  d.sphericity = sample_sphericity(t.sphericity, d.radii.size(), t.seed);
  d.mu_r.resize(d.radii.size());
  for (std::size_t i = 0; i < d.radii.size(); ++i)
    d.mu_r[i] = t.material.rolling_friction ? *t.material.rolling_friction
                                            : rolling_friction_from_sphericity(d.sphericity[i]);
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
  SimulationSettings s;
  s.contact = contact_model(t_.material, t_.specimen.generation_friction);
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
    box_ = add_shear_box_walls(*sim_, g, t_.specimen.generation_friction,
                               t_.specimen.generation_friction);
    s_.top_x0 = box_.top_x0;  // the side walls follow u = x_top - top_x0 from the start
  }
  std::vector<double> small(d_.radii);
  const double f0 = o_.growth.initial_radius_factor;
  for (double& r : small) r *= f0;
  const auto x = place_without_overlap(small, Vec3::Zero(), Vec3(g.length, g.thickness, g.height),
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

void TestRun::settle() {
  sim_->step(200);
  s_.stage_steps += 200;
  const double ratio = unbalanced_force_ratio(*sim_);
  if (ratio < o_.growth.settle_ratio || s_.stage_steps >= o_.growth.settle_max_steps) {
    // The specimen's own friction from here on (it was reduced while the radii grew).
    sim_->set_contact_model(contact_model(t_.material, t_.material.friction));
    if (!is_periodic(t_.protocol)) {
      sim_->set_wall_friction(box_.bottom, t_.material.top_bottom_wall_friction);
      sim_->set_wall_friction(box_.top, t_.material.top_bottom_wall_friction);
      sim_->set_wall_friction(box_.left, t_.material.side_wall_friction);
      sim_->set_wall_friction(box_.right, t_.material.side_wall_friction);
    }
    sim_->set_timestep(sim_->timestep());  // fixed from here: sizes no longer change
    enter(Stage::consolidation);
  }
  report("generation", 0.06);
}
}  // namespace shearlab::engine::detail
