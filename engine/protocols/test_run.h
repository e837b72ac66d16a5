#pragma once
// The controller of one simple shear test (private to engine/protocols): its state, and
// one member per step of the test. The stages live in their own files:
//   test_run.cpp            the stage loop, checkpoints, progress, blow-up checks
//   generation_stage.cpp    placement and radius expansion to e0
//   consolidation_stage.cpp K0 consolidation to sigma_z0 (top servo or periodic cell)
//   shear_stage.cpp         monotonic shear (drained / undrained / periodic), start of shear
//   cyclic_loading.cpp      stress-controlled cyclic loading and its period
//   measurement_step.cpp    the output rows, snapshots and the stop decision
//   test_summary.cpp        summary.json scalars (peak, critical state, N_liq)
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/apparatus/plate_grains.h"
#include "engine/apparatus/simple_shear_box.h"
#include "engine/io/test_record.h"
#include "engine/measure/liquefaction.h"
#include "engine/protocols/progress.h"
#include "engine/protocols/simple_shear_test.h"

namespace shearlab::engine::detail {

constexpr double kPa = 1e-3;  // Pa -> kPa
constexpr int kProfileBins = 35;

inline bool is_cyclic(Protocol p) { return p == Protocol::undrained_cyclic; }
inline bool is_periodic(Protocol p) {
  return p == Protocol::periodic_simple_shear || p == Protocol::periodic_drained_simple_shear;
}
inline bool is_drained(Protocol p) {
  return p == Protocol::drained_monotonic || p == Protocol::periodic_drained_simple_shear;
}

// Everything the engine needs that follows from the definition alone (recomputed on resume).
struct Derived {
  std::vector<double> radii;  // final sampled radii
  std::vector<double> sphericity, mu_r;
  double d50 = 0, r50 = 0, d_max = 0;
  double rho = 0;     // scaled grain density, for the inertial number
  double solids = 0;  // solid volume
  ShearBoxGeometry geometry;
  // Glued grains of the plates (none when they are flat): appended after the specimen's
  // grains, so particles [0, radii.size()) are the specimen. Their parts inside the box
  // (plate_volume) are the plates', not the specimen's: volume() leaves them out.
  PlateGrainLayout plates;
  double plate_volume = 0;  // m^3, both plates
  double plate_mu_r = 0;    // their rolling friction: the specimen's mean mu_r
};

// e0_generation: the void ratio the radii are sampled for (e0 in the first pass).
Derived derive(const TestDefinition& t, double e0_generation);

// The contact model of the material with a given sliding friction (reduced while radii grow).
ContactModel contact_model(const MaterialDefinition& m, double friction);

class TestRun {
 public:
  TestRun(const TestDefinition& t, const RunOptions& o)
      : t_(t),
        o_(o),
        d_(derive(t, t.specimen.e0)),
        tracker_(LiquefactionThresholds{.failure_stress_ratio = t.failure_line_tan_phi}),
        progress_(o.out_dir / "progress.json", o.progress_out, o.terminal),
        started_(std::chrono::steady_clock::now()),
        last_checkpoint_(started_) {}

  TestSummary run();

 private:
  enum class Stage : int { growth, pressure_growth, settle, consolidation, shear, done };

  // The controller's state: plain numbers only, so a checkpoint stores it as bytes.
  struct State {
    Stage stage = Stage::growth;
    int growth_increment = 0;
    // Automatic generation: the radius factor, the friction while growing, the friction
    // levels done, the radius factor at the last level, the log of the next friction
    // reduction; e at the material's friction (the loosest) and at zero friction (the
    // densest); range_only: e0 found out of reach, the run only measures the range.
    double radius_factor = 0, generation_friction = 0, friction_scale = 1;
    int friction_levels = 0;
    double level_radius_factor = 0, friction_log_step = 0;
    double e_loosest = 0, e_densest = 0;
    double e_generated = 0;  // e of the box when generation ended
    // Generation passes (the specimen is generated again while consolidation misses e0):
    // this pass's target, and the previous pass's target and consolidated e.
    int generation_pass = 1;
    double e0_generation = 0, e0_generation_before = 0, e_consolidated_before = 0;
    std::int64_t earlier_pass_steps = 0;  // steps of the passes before this one
    bool range_only = false, densest_is_bound = false;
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
    double gamma0 = 0;  // the periodic cell's shear strain then (consolidation shears it)
    double next_output = 0;
    int next_snapshot = 0;
    double max_inertial = 0;
    double wall_time_s = 0;
    char stop_reason[96] = {};
  };

  // ---- set-up and generation (generation_stage.cpp)
  void build();
  void restore_box();
  void grow();
  void grow_under_pressure();
  void set_radius_factor(double f);
  void set_generation_friction(double scale);
  void set_rolling_friction_scale(double scale);
  std::size_t specimen_count() const { return d_.radii.size(); }
  [[noreturn]] void throw_unreachable_e0() const;
  bool generate_again();
  bool redo_previous_pass();
  void start_pass(int pass, double target, double target_before, double reached_before);
  void settle();

  // ---- K0 consolidation (consolidation_stage.cpp)
  double consolidation_speed_cap() const;
  void consolidate();
  double current_height() const;
  double volume() const;
  double vertical_stress() const;
  void control_vertical_stress(double target, double speed_cap);
  void consolidate_cell_step(double target, double speed_cap);
  void consolidate_box_step(double target, double speed_cap);
  void adjust_cell_height(double sigma_zz, double target, double speed_cap);
  struct ConsolidationStresses {
    double sigma_z, shear_left;  // Pa
  };
  ConsolidationStresses consolidation_stresses() const;
  double vertical_servo_velocity(double target, double speed_cap) const;
  double horizontal_servo_velocity(std::size_t wall, double force_error, double speed_cap) const;

  // ---- shear (shear_stage.cpp, cyclic_loading.cpp)
  void start_shear();
  double shortest_period() const;
  double shear_time() const { return sim_->time() - s_.shear_t0; }
  // sigma'_z0 as the specimen reached it (the servo stops within 1 % of the target): the
  // reference of r_u and of the cyclic stress, as summary.json's sigma_z0_kPa.
  double sigma_z0_reached() const { return s_.sigma_consolidated > 0 ? s_.sigma_consolidated : t_.sigma_z0; }
  double gamma() const;
  double cycles() const;
  double cyclic_speed_cap() const;
  double cyclic_servo_velocity() const;
  void shear();
  void shear_step();
  void advance_phase();

  // ---- measurements (measurement_step.cpp)
  void output_if_due();
  void set_stop_reason(const char* text);
  SeriesRow measure() const;
  void take_snapshot(bool listed = true);

  // ---- bookkeeping (test_run.cpp, test_summary.cpp)
  void check_stability() const;
  void enter(Stage s);
  void report(const char* phase, double fraction);
  double wall_time() const;
  void maybe_checkpoint();
  void write_checkpoint();
  void finish_outputs();
  TestSummary summary() const;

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

}  // namespace shearlab::engine::detail
