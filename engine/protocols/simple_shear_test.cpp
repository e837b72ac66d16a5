#include "engine/protocols/simple_shear_test.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>

#include "core/errors.h"
#include "engine/apparatus/simple_shear_box.h"
#include "engine/apparatus/wall_servo.h"
#include "engine/io/test_output.h"
#include "engine/io/xdmf.h"
#include "engine/measure/void_ratio.h"
#include "engine/measure/wall_profile.h"
#include "engine/protocols/blow_up.h"
#include "engine/protocols/loading_rate.h"
#include "engine/protocols/progress.h"
#include "engine/protocols/test_checkpoint.h"

namespace shearlab::engine {

namespace {

constexpr double kPa = 1e-3;  // Pa -> kPa
constexpr int kProfileBins = 35;

bool is_cyclic(Protocol p) { return p == Protocol::undrained_cyclic; }
bool is_periodic(Protocol p) { return p == Protocol::periodic_simple_shear; }
bool is_drained(Protocol p) { return p == Protocol::drained_monotonic; }

// Everything the engine needs that follows from the definition alone (recomputed on resume).
struct Derived {
  std::vector<double> radii;     // final sampled radii
  std::vector<double> sphericity, mu_r;
  double d50 = 0, r50 = 0, d_max = 0;
  double rho = 0;                // scaled grain density, for the inertial number
  double solids = 0;             // solid volume
  ShearBoxGeometry geometry;
};

Derived derive(const TestDefinition& t) {
  Derived d;
  d.d_max = t.psd.d_max();
  d.d50 = t.psd.diameter_at_passing(0.5);
  d.r50 = 0.5 * d.d50;
  d.rho = t.material.particle_density * t.numerics.density_scaling;
  d.geometry = {t.specimen.length, t.specimen.height, t.specimen.thickness_dmax * d.d_max};
  const double box = d.geometry.length * d.geometry.height * d.geometry.thickness;
  d.radii = sample_radii(t.psd, box / (1.0 + t.specimen.e0), t.seed);
  if (d.radii.empty()) throw InputError(t.source, "specimen", "the specimen is too small for a single grain");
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

class TestRun {
 public:
  TestRun(const TestDefinition& t, const RunOptions& o)
      : t_(t),
        o_(o),
        d_(derive(t)),
        progress_(o.out_dir / "progress.json", o.progress_out, o.terminal),
        started_(std::chrono::steady_clock::now()),
        last_checkpoint_(started_) {}

  TestSummary run() {
    const auto checkpoint = o_.out_dir / "checkpoint.h5";
    if (std::filesystem::exists(checkpoint)) {
      RunCheckpoint c = read_run_checkpoint(checkpoint);
      if (c.spec_hash != t_.spec_hash)
        throw InputError(checkpoint.string(), "spec_hash",
                         "the checkpoint belongs to another spec; remove it to start afresh");
      if (c.state.size() != sizeof s_)
        throw RuntimeError(checkpoint.string() + ": written by another build of the apparatus; remove it to start afresh");
      sim_ = std::move(c.sim);
      std::memcpy(&s_, c.state.data(), sizeof s_);
      rows_ = std::move(c.rows);
      snapshots_ = std::move(c.snapshots);
      tracker_.restore(c.tracker);
      restore_box();
      wall_time_before_ = s_.wall_time_s;
    } else {
      build();
    }
    while (s_.stage != Stage::done) {
      switch (s_.stage) {
        case Stage::growth: grow(); break;
        case Stage::settle: settle(); break;
        case Stage::consolidation: consolidate(); break;
        case Stage::shear: shear(); break;
        case Stage::done: break;
      }
      maybe_checkpoint();
    }
    finish_outputs();
    std::error_code ec;
    std::filesystem::remove(checkpoint, ec);
    return summary();
  }

 private:
  enum class Stage : int { growth, settle, consolidation, shear, done };

  // The controller's state: plain numbers only, so a checkpoint stores it as bytes.
  struct State {
    Stage stage = Stage::growth;
    int growth_increment = 0;
    std::int64_t stage_steps = 0;
    int converged_checks = 0;
    double sigma_half = 0, height_half = 0;  // consolidation: where sigma passed half the target
    double constrained_modulus = 0;
    double e_consolidated = 0, sigma_consolidated = 0;
    double strain_rate = 0, period = 0;
    // Cyclic: the loading phase (2 pi per cycle) and, with an automatic period, the
    // largest strain rate seen in the current quarter cycle (half_cycle counts quarters).
    double phase = 0, half_cycle_max_rate = 0, last_gamma = 0, last_time = 0;
    int half_cycle = 0;
    double shear_t0 = 0, top_x0 = 0;
    double u0 = 0;  // top displacement at the start of shear (gamma counts from there)
    double next_output = 0;
    int next_snapshot = 0;
    double max_inertial = 0;
    double wall_time_s = 0;
    char stop_reason[96] = {};
  };

  // ---- set-up
  void build() {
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
      box_ = add_shear_box_walls(*sim_, g, t_.specimen.generation_friction, t_.specimen.generation_friction);
      s_.top_x0 = box_.top_x0;  // the side walls follow u = x_top - top_x0 from the start
    }
    std::vector<double> small(d_.radii);
    const double f0 = o_.growth.initial_radius_factor;
    for (double& r : small) r *= f0;
    const auto x = place_without_overlap(small, Vec3::Zero(), Vec3(g.length, g.thickness, g.height), periodic, true,
                                         periodic, t_.seed);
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

  void restore_box() {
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

  // ---- generation
  void grow() {
    const auto& g = o_.growth;
    ++s_.growth_increment;
    const double f = growth_factor(g, s_.growth_increment);
    for (std::size_t i = 0; i < d_.radii.size(); ++i) sim_->set_radius(i, d_.radii[i] * f);
    sim_->step(static_cast<std::uint64_t>(g.relax_steps));
    if (s_.growth_increment >= g.increments) enter(Stage::settle);
    report("generation", 0.05 * s_.growth_increment / g.increments);
  }

  void settle() {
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

  // ---- K0 consolidation to sigma_z0 (side walls fixed and vertical, or a periodic cell
  // shortened along z only)
  double consolidation_speed_cap() const {
    // Ten times the automatic drained shear rate: consolidation is not measured for I.
    return 10.0 * automatic_strain_rate(t_.shear.inertial_number_max, d_.d50, d_.rho, t_.sigma_z0, false) *
           t_.specimen.height;
  }

  void consolidate() {
    const double target = t_.sigma_z0;
    const int chunk = 200;
    for (int k = 0; k < chunk; ++k) control_vertical_stress(target, consolidation_speed_cap());
    s_.stage_steps += chunk;
    const double sigma = vertical_stress();
    const double h = current_height();
    // The constrained modulus over the last fifth of the loading (a gas-like start would
    // make an earlier secant far too soft); it sets the first cyclic period.
    if (s_.sigma_half == 0 && sigma >= 0.8 * target) {
      s_.sigma_half = sigma;
      s_.height_half = h;
    }
    const double ratio = unbalanced_force_ratio(*sim_);
    const bool shear_free =
        is_periodic(t_.protocol) || std::abs(plate_stresses(*sim_, box_).tau_top) < 0.02 * target;
    const bool close = std::abs(sigma / target - 1.0) < 0.01 && ratio < 5e-3 && shear_free;
    s_.converged_checks = close ? s_.converged_checks + 1 : 0;
    check_stability();
    report("consolidation", 0.06 + 0.04 * std::clamp(sigma / target, 0.0, 1.0));
    if (s_.converged_checks >= 3) {
      const double strain = (s_.height_half - h) / h;
      s_.constrained_modulus = strain > 0 ? (sigma - s_.sigma_half) / strain : 0.0;
      s_.e_consolidated = void_ratio(volume(), d_.solids);
      s_.sigma_consolidated = sigma;
      if (std::abs(s_.e_consolidated - t_.specimen.e0) > 0.05)
        throw InputError(t_.source, "specimen.e0",
                         "unreachable: the specimen consolidates to e = " + std::to_string(s_.e_consolidated) +
                             " instead of " + std::to_string(t_.specimen.e0) +
                             " (tune specimen.generation_friction: lower for denser, higher for looser)");
      start_shear();
    } else if (s_.stage_steps > 5'000'000) {
      throw RuntimeError("consolidation did not reach sigma_z0 within 5e6 steps (sigma_z = " +
                         std::to_string(sigma * kPa) + " kPa)");
    }
  }

  double current_height() const {
    return is_periodic(t_.protocol) ? sim_->cell().length().z() : box_.height(*sim_);
  }
  double volume() const { return is_periodic(t_.protocol) ? sim_->cell().volume() : box_.volume(*sim_); }

  // sigma_z at the top plate (box) or of the whole periodic cell [Pa].
  double vertical_stress() const {
    if (is_periodic(t_.protocol)) return love_weber_stress(*sim_, sim_->cell().volume())(2, 2);
    return plate_stresses(*sim_, box_).sigma_top;
  }

  // One step under a vertical stress target (servo), the top not moving in x.
  void control_vertical_stress(double target, double speed_cap) {
    if (is_periodic(t_.protocol)) {
      // Every 10 steps the cell's height is adjusted in proportion to the stress error.
      if (sim_->step_count() % 10 == 0) {
        const double error = std::clamp((target - vertical_stress()) / target, -1.0, 1.0);
        const double rate = speed_cap / t_.specimen.height;
        sim_->scale_box(2, 1.0 - error * rate * 10 * sim_->timestep());
      }
      sim_->step(1);
      return;
    }
    // The top plate is also free of shear: a horizontal servo to tau = 0 releases the
    // shear stress that consolidation between rough plates locks in (tens of kPa at
    // 200 kPa), which would otherwise load the specimen at the start of shear.
    const double applied = -sim_->wall_load(box_.top).force.x();
    const double ks = wall_contact_stiffness(*sim_, box_.top, d_.r50) / t_.material.kratio;
    const double vx = WallServo{0.5, speed_cap}.velocity(-applied, ks, sim_->timestep());
    drive_top_plate(*sim_, box_, vx, vertical_servo_velocity(target, speed_cap));
    sim_->step(1);
  }

  double vertical_servo_velocity(double target, double speed_cap) const {
    const WallServo servo{0.5, speed_cap};
    const double force = sim_->wall_load(box_.top).force.z();
    const double k = wall_contact_stiffness(*sim_, box_.top, d_.r50);
    // Too little force: move down (-z).
    return -servo.velocity(target * box_.area() - force, k, sim_->timestep());
  }

  // ---- shear
  void start_shear() {
    s_.shear_t0 = sim_->time();
    if (!is_periodic(t_.protocol)) s_.u0 = box_.top_displacement(*sim_);
    const bool undrained = !is_drained(t_.protocol);
    if (is_cyclic(t_.protocol)) {
      const double g0 = shear_modulus_from_constrained(s_.constrained_modulus);
      s_.period = t_.shear.period ? *t_.shear.period
                                  : automatic_cyclic_period(t_.shear.inertial_number_max, d_.d50, d_.rho, t_.sigma_z0,
                                                            t_.shear.csr, g0 > 0 ? g0 : 1e7);
      // The stiffness estimate from consolidation is far too soft for a loose specimen;
      // start within [1, 4] times the shortest period and let the adaptation settle it.
      if (!t_.shear.period) s_.period = std::clamp(s_.period, shortest_period(), 4.0 * shortest_period());
    } else {
      s_.strain_rate = t_.shear.strain_rate ? *t_.shear.strain_rate
                                            : automatic_strain_rate(t_.shear.inertial_number_max, d_.d50, d_.rho,
                                                                    t_.sigma_z0, undrained);
    }
    if (is_periodic(t_.protocol)) sim_->set_shear_rate(s_.strain_rate);
    if (!is_periodic(t_.protocol)) drive_top_plate(*sim_, box_, 0.0, 0.0);
    enter(Stage::shear);
    s_.next_output = 0;
    s_.next_snapshot = 0;
    output_if_due();
  }

  // Never load faster than 500 times the time a wave needs to cross the specimen at the
  // speed of a chain of contacts (d50 sqrt(kn / m), an upper bound): beyond that the
  // response turns dynamic, strains stop following the rate and the adaptation would run away.
  double shortest_period() const {
    const double kn = normal_stiffness_ball_ball(t_.material.e_star, d_.r50, d_.r50);
    const double m = d_.rho * 4.0 / 3.0 * std::numbers::pi * d_.r50 * d_.r50 * d_.r50;
    return 500.0 * t_.specimen.height / (d_.d50 * std::sqrt(kn / m));
  }

  double shear_time() const { return sim_->time() - s_.shear_t0; }
  double gamma() const {
    return is_periodic(t_.protocol) ? sim_->cell().shear_strain
                                    : (box_.top_displacement(*sim_) - s_.u0) / box_.height(*sim_);
  }
  double cycles() const { return is_cyclic(t_.protocol) ? s_.phase / (2 * std::numbers::pi) : 0.0; }

  // Peak rate the cyclic servo may drive: 20 times the limit's rate at sigma_z0 (lets the
  // strain diverge at liquefaction while keeping the plate's motion bounded).
  double cyclic_speed_cap() const {
    return 20.0 * strain_rate_at_inertial_number(t_.shear.inertial_number_max, d_.d50, d_.rho, t_.sigma_z0) *
           current_height();
  }

  void shear() {
    const int chunk = 500;
    for (int k = 0; k < chunk && s_.stage == Stage::shear; ++k) {
      shear_step();
      output_if_due();
    }
    const double fraction = is_cyclic(t_.protocol) ? cycles() / t_.shear.n_cycles_max : gamma() / t_.shear.gamma_max;
    report(is_cyclic(t_.protocol) ? "cyclic" : "shear", 0.1 + 0.9 * std::clamp(fraction, 0.0, 1.0));
  }

  void shear_step() {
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
      case Protocol::undrained_cyclic: {
        // tau = CSR sigma_z0 sin(2 pi t / T), followed by a servo on the plate's velocity.
        const double tau = t_.shear.csr * t_.sigma_z0 * std::sin(s_.phase);
        const double applied = -sim_->wall_load(box_.top).force.x();
        const double ks = wall_contact_stiffness(*sim_, box_.top, d_.r50) / t_.material.kratio;
        vx = WallServo{0.5, cyclic_speed_cap()}.velocity(tau * box_.area() - applied, ks, sim_->timestep());
        break;
      }
      case Protocol::periodic_simple_shear: break;
    }
    drive_top_plate(*sim_, box_, vx, vz);
    sim_->step(1);
    if (is_cyclic(t_.protocol)) advance_phase();
  }

  // tau = CSR sigma_z0 sin(phase), phase advancing 2 pi per period. With an automatic
  // period, T is re-chosen at every quarter cycle (tau at zero or at its peak; each
  // quarter holds a zero crossing, where the strain rate peaks) so that the largest
  // strain rate of the quarter just done gives half the inertial-number limit; it may
  // shrink by at most 16 times and grow by at most 2 times per quarter. Quasi-static
  // response does not depend on the rate, so this keeps I bounded at the least cost;
  // the first period (from the consolidation's stiffness) errs on the slow side.
  void advance_phase() {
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

  void output_if_due() {
    const bool cyclic = is_cyclic(t_.protocol);
    const double now = cyclic ? cycles() : gamma();
    // Cyclic: at least 20 rows per cycle (the liquefaction criteria need them).
    const double interval = cyclic ? std::min(1.0 / 20.0, static_cast<double>(t_.shear.n_cycles_max) / t_.numerics.output_points)
                                   : t_.shear.gamma_max / t_.numerics.output_points;
    bool end = cyclic ? now >= t_.shear.n_cycles_max : now >= t_.shear.gamma_max;
    if (now >= s_.next_output || end) {
      const SeriesRow row = measure();
      rows_.push_back(row);
      if (row.time_s > s_.last_time)
        s_.half_cycle_max_rate =
            std::max(s_.half_cycle_max_rate, std::abs(row.gamma - s_.last_gamma) / (row.time_s - s_.last_time));
      s_.last_gamma = row.gamma;
      s_.last_time = row.time_s;
      s_.next_output = (std::floor(now / interval + 1e-9) + 1) * interval;
      if (cyclic) {
        tracker_.add(row.cycle, row.gamma, row.tau_top_kPa, row.sigma_z_top_kPa, row.r_u);
        if (tracker_.reached(t_.stop)) {
          end = true;
          set_stop_reason(("liquefaction (" + std::string(liquefaction_criterion_names[static_cast<int>(t_.stop)]) +
                           ")").c_str());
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
      while (s_.next_snapshot < static_cast<int>(list.size()) && cycles() >= list[s_.next_snapshot]) take_snapshot();
    } else {
      const auto& list = t_.numerics.snapshot_gammas;
      while (s_.next_snapshot < static_cast<int>(list.size()) && gamma() >= list[s_.next_snapshot]) take_snapshot();
    }
    if (end) {
      take_snapshot(false);
      enter(Stage::done);
    }
  }

  void set_stop_reason(const char* text) {
    std::strncpy(s_.stop_reason, text, sizeof s_.stop_reason - 1);
  }

  // ---- measurements
  SeriesRow measure() const {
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
    r.r_u = 1.0 - r.sigma_z_top_kPa / (t_.sigma_z0 * kPa);
    std::size_t pairs = 0, walls = 0, sliding = 0, rolling = 0;
    sim_->for_each_contact([&](const ContactRecord& c) {
      (c.with_wall ? walls : pairs) += 1;
      sliding += c.sliding;
      rolling += c.rolling_slip;
    });
    const std::size_t all = pairs + walls;
    r.coordination = (2.0 * pairs + walls) / static_cast<double>(sim_->particle_count());
    r.sliding_fraction = all ? static_cast<double>(sliding) / all : 0.0;
    r.rolling_fraction = all ? static_cast<double>(rolling) / all : 0.0;
    // Cyclic: the mean rate since the previous row (the servo's plate velocity is noisy).
    const double rate = is_periodic(t_.protocol) ? s_.strain_rate
                        : is_cyclic(t_.protocol)
                            ? (r.time_s > s_.last_time ? std::abs(r.gamma - s_.last_gamma) / (r.time_s - s_.last_time) : 0.0)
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

  void take_snapshot(bool listed = true) {
    Snapshot s;
    s.gamma = gamma();
    s.cycle = cycles();
    s.time_s = shear_time();
    const Particles& p = sim_->particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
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

  void check_stability() const {
    StabilityProbe probe;
    const Particles& p = sim_->particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.position[i].allFinite() || !p.velocity[i].allFinite()) probe.all_finite = false;
      if (is_periodic(t_.protocol)) continue;
      const Vec3& x = p.position[i];
      for (std::size_t w : {box_.bottom, box_.top, box_.left, box_.right}) {
        const Wall& wall = sim_->wall(w);
        probe.worst_escape = std::max(probe.worst_escape, -(x - wall.point).dot(wall.normal));
      }
    }
    const EnergyReport e = sim_->energy();
    probe.kinetic_J = e.kinetic;
    probe.elastic_J = e.elastic;
    probe.boundary_work_J = e.ledger.boundary_work;
    BlowUpLimits limits;
    limits.escape_distance = d_.d_max;
    if (const auto reason = blow_up_reason(probe, limits))
      throw RuntimeError("the simulation blew up at step " + std::to_string(sim_->step_count()) + ": " + *reason);
  }

  // ---- bookkeeping
  void enter(Stage s) {
    s_.stage = s;
    s_.stage_steps = 0;
  }

  void report(const char* phase, double fraction) {
    ProgressState p;
    p.phase = phase;
    p.gamma = s_.stage == Stage::shear ? gamma() : 0.0;
    p.cycle = s_.stage == Stage::shear ? cycles() : 0.0;
    p.fraction = fraction;
    char detail[96];
    std::snprintf(detail, sizeof detail, "sigma_z %.1f kPa  step %llu", vertical_stress() * kPa,
                  static_cast<unsigned long long>(sim_->step_count()));
    p.detail = detail;
    progress_.update(p);
  }

  double wall_time() const {
    return wall_time_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  void maybe_checkpoint() {
    if (s_.stage == Stage::done) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_checkpoint_).count() < t_.numerics.checkpoint_interval_s) return;
    last_checkpoint_ = now;
    s_.wall_time_s = wall_time();
    RunCheckpointView view{t_.spec_hash, *sim_, std::span<const char>(reinterpret_cast<const char*>(&s_), sizeof s_),
                           rows_, snapshots_, tracker_.state()};
    write_run_checkpoint(o_.out_dir / "checkpoint.h5", view);
    if (o_.after_checkpoint) o_.after_checkpoint(sim_->step_count());
  }

  void finish_outputs() {
    TestIdentity id{t_.test_id, protocol_name(t_.protocol), t_.engine_version, t_.build, t_.spec_json};
    write_test_file(o_.out_dir / "test.h5", id, rows_, snapshots_);
    write_xdmf(o_.out_dir / "test.xmf", "test.h5", snapshots_);
    ProgressState p;
    p.phase = "done";
    p.gamma = gamma();
    p.cycle = cycles();
    p.fraction = 1.0;
    progress_.finish(p);
  }

  TestSummary summary() const {
    TestSummary s;
    s.test_id = t_.test_id;
    s.protocol = protocol_name(t_.protocol);
    s.spec_hash = t_.spec_hash;
    s.engine_version = t_.engine_version;
    s.n_particles = static_cast<std::int64_t>(sim_->particle_count());
    s.steps = static_cast<std::int64_t>(sim_->step_count());
    s.wall_time_s = wall_time();
    s.threads = o_.threads > 0 ? o_.threads : omp_get_max_threads();
    s.e0 = s_.e_consolidated;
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
      auto ratio = [](const SeriesRow& r) { return r.sigma_z_top_kPa > 0 ? r.tau_top_kPa / r.sigma_z_top_kPa : 0.0; };
      s.final_stress_ratio = ratio(rows_.back());
      for (const auto& r : rows_) {
        const double q = std::abs(ratio(r));
        if (q > s.peak_stress_ratio) {
          s.peak_stress_ratio = q;
          s.peak_gamma = r.gamma;
        }
      }
      if (!is_cyclic(t_.protocol)) {
        // Critical state: stress ratio and void ratio flat over the last 5 % of strain.
        const double from = rows_.back().gamma - 0.05;
        double q_lo = INFINITY, q_hi = -INFINITY, e_lo = INFINITY, e_hi = -INFINITY, q_sum = 0, e_sum = 0, s_sum = 0;
        int n = 0;
        for (const auto& r : rows_) {
          if (r.gamma < from) continue;
          const double q = ratio(r);
          q_lo = std::min(q_lo, q);
          q_hi = std::max(q_hi, q);
          e_lo = std::min(e_lo, r.e);
          e_hi = std::max(e_hi, r.e);
          q_sum += q;
          e_sum += r.e;
          s_sum += r.sigma_z_top_kPa;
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
    for (std::size_t c = 0; c < 4; ++c) s.n_liq[c] = tracker_.cycles_to_liquefaction(static_cast<LiquefactionCriterion>(c));
    return s;
  }

  const TestDefinition& t_;
  const RunOptions& o_;
  Derived d_;
  std::unique_ptr<Simulation> sim_;
  ShearBox box_;
  State s_;
  std::vector<SeriesRow> rows_;
  std::vector<Snapshot> snapshots_;
  LiquefactionTracker tracker_;
  ProgressReporter progress_;
  std::chrono::steady_clock::time_point started_, last_checkpoint_;
  double wall_time_before_ = 0;
};

}  // namespace

const char* protocol_name(Protocol p) {
  switch (p) {
    case Protocol::drained_monotonic: return "drained_monotonic";
    case Protocol::undrained_monotonic: return "undrained_monotonic";
    case Protocol::undrained_cyclic: return "undrained_cyclic";
    case Protocol::periodic_simple_shear: return "periodic_simple_shear";
  }
  return "?";
}

void validate_test_definition(const TestDefinition& t) {
  const std::string& src = t.source;
  validate_grading_curve(t.psd, src, "psd");
  validate_sphericity(t.sphericity, src, "sphericity");
  if (!(t.specimen.thickness_dmax >= 2.0))
    throw InputError(src, "specimen.thickness_dmax", "the periodic thickness must be at least 2 d_max");
  // No random packing of spheres of this kind of grading gets much denser than
  // random close packing (solid fraction about 0.64-0.66, e about 0.52-0.56).
  if (t.specimen.e0 < 0.5)
    throw InputError(src, "specimen.e0", "unreachable: spheres do not pack denser than e = 0.5 (random close packing)");
  if (!(t.sigma_z0 > 0)) throw InputError(src, "consolidation.sigma_z0_kPa", "must be > 0");
  if (t.protocol == Protocol::undrained_cyclic && !(t.shear.csr > 0))
    throw InputError(src, "shear.csr", "must be > 0 for a cyclic test");
  if (t.specimen.height < 4 * t.psd.d_max() || t.specimen.length < 4 * t.psd.d_max())
    throw InputError(src, "specimen", "length and height must be at least 4 d_max");
}

TestSummary run_simple_shear_test(const TestDefinition& test, const RunOptions& options) {
  validate_test_definition(test);
  std::filesystem::create_directories(options.out_dir);
  TestRun run(test, options);
  return run.run();
}

}  // namespace shearlab::engine
