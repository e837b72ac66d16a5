#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shearlab::engine {

// One output step of a test, in the units of the HDF5 layout (docs/test-spec.md).
struct SeriesRow {
  double time_s = 0, gamma = 0, cycle = 0;
  double tau_top_kPa = 0, tau_bottom_kPa = 0, tau_specimen_kPa = 0;
  double sigma_z_top_kPa = 0, sigma_z_bottom_kPa = 0, sigma_z_specimen_kPa = 0;
  double e = 0, r_u = 0, coordination = 0, sliding_fraction = 0, rolling_fraction = 0;
  double inertial_number = 0;
  double kinetic_J = 0, elastic_J = 0, friction_dissipated_J = 0, rolling_dissipated_J = 0,
         damping_J = 0, boundary_work_J = 0;
  std::array<double, 9> stress_tensor_kPa{};  // row-major, compression positive
};

// The scalar columns of /series, in the documented order; the tensor is apart.
inline constexpr std::array<const char*, 21> series_column_names = {
    "time_s", "gamma", "cycle", "tau_top_kPa", "tau_bottom_kPa", "tau_specimen_kPa",
    "sigma_z_top_kPa", "sigma_z_bottom_kPa", "sigma_z_specimen_kPa", "e", "r_u",
    "coordination", "sliding_fraction", "rolling_fraction", "inertial_number", "kinetic_J",
    "elastic_J", "friction_dissipated_J", "rolling_dissipated_J", "damping_J", "boundary_work_J"};

// Pointer-to-member table matching series_column_names (one list, used by writer and reader).
inline constexpr std::array<double SeriesRow::*, 21> series_columns = {
    &SeriesRow::time_s, &SeriesRow::gamma, &SeriesRow::cycle, &SeriesRow::tau_top_kPa,
    &SeriesRow::tau_bottom_kPa, &SeriesRow::tau_specimen_kPa, &SeriesRow::sigma_z_top_kPa,
    &SeriesRow::sigma_z_bottom_kPa, &SeriesRow::sigma_z_specimen_kPa, &SeriesRow::e,
    &SeriesRow::r_u, &SeriesRow::coordination, &SeriesRow::sliding_fraction,
    &SeriesRow::rolling_fraction, &SeriesRow::inertial_number, &SeriesRow::kinetic_J,
    &SeriesRow::elastic_J, &SeriesRow::friction_dissipated_J, &SeriesRow::rolling_dissipated_J,
    &SeriesRow::damping_J, &SeriesRow::boundary_work_J};

// A snapshot of particles, contacts and the top-wall distribution (SI except the wall
// profile, which is in mm and kPa as the layout says). Flat row-major arrays.
struct Snapshot {
  double gamma = 0, cycle = 0, time_s = 0;
  std::vector<double> position, radius, velocity, rotation, mu_r;     // n x 3 / n
  std::vector<std::int64_t> pair;                                     // m x 2
  std::vector<double> force, branch;                                  // m x 3
  std::vector<std::int8_t> sliding;                                   // m
  std::vector<double> wall_x_mm, wall_tau_kPa, wall_sigma_z_kPa;      // bins
  std::size_t particle_count() const { return radius.size(); }
  std::size_t contact_count() const { return sliding.size(); }
};

// The run's attributes stored at the root of test.h5.
struct TestIdentity {
  std::string test_id, protocol, engine_version, build, spec_json;
};

// The scalars of summary.json (serialised at the edge, which knows JSON).
struct TestSummary {
  std::string test_id, protocol, spec_hash, engine_version;
  std::int64_t n_particles = 0, steps = 0;
  double wall_time_s = 0;
  int threads = 1;
  double e0 = 0, sigma_z0_kPa = 0;
  std::optional<double> csr;
  double density_scaling = 1, local_damping = 0, timestep_s = 0;
  double strain_rate_per_s = 0;           // the rate used (monotonic), 0 for cyclic
  std::optional<double> period_s;         // cyclic
  double max_inertial_number = 0;
  bool inertial_limit_exceeded = false;
  SeriesRow final_state;
  double final_stress_ratio = 0;
  double peak_stress_ratio = 0, peak_gamma = 0;
  bool critical_reached = false;
  std::optional<double> critical_stress_ratio, critical_e, critical_sigma_z_kPa;
  std::array<std::optional<double>, 4> n_liq{};  // in liquefaction_criterion_names order
  std::string stop_reason;                        // why the shear stage ended
  // Generation: automatic (friction lowered until the grown packing held e0) or the
  // spec's generation_friction; the sliding friction and the scale of both sliding and
  // rolling friction when the radii reached their sizes; e of the box then (= e0 target).
  bool generation_automatic = false;
  double generation_friction = 0, generation_friction_scale = 1, generation_e = 0;
  double generation_e0 = 0;  // the last pass's generation target
  int generation_passes = 1;
  // The failure line's tan(phi) the failure_line criterion used (an ASSUMPTION, 0.6).
  double failure_line_tan_phi = 0;
};

}  // namespace shearlab::engine
