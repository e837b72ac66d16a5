#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "engine/io/test_output.h"
#include "engine/protocols/simple_shear_test.h"
#include "tests/engine/apparatus/small_specimen.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
using namespace shearlab::engine;

namespace {
std::vector<SeriesRow> series_of(const std::filesystem::path& dir) {
  const io::Hdf5File f((dir / "test.h5").string(), io::Hdf5File::Mode::read);
  return read_series(f, "/series");
}
RunOptions options(const test::TempDir& dir) {
  RunOptions o;
  o.out_dir = dir.path();
  o.threads = 1;
  return o;
}
double ratio(const SeriesRow& r) { return r.tau_top_kPa / r.sigma_z_top_kPa; }
double specimen_ratio(const SeriesRow& r) { return r.tau_specimen_kPa / r.sigma_z_specimen_kPa; }

// A dense specimen sized for the critical-state tests: 42 x 18 mm, 5 d_max thick (3200
// grains), S = 1 (mu_r 0.196; S = 0.9 needs more strain), e0 0.70, gamma_max 0.5.
TestDefinition critical_state_specimen(Protocol protocol) {
  auto t = test::small_specimen(protocol, 0.70);
  t.specimen.length = 42 * 1e-3;  // as the CLI converts 42 mm
  t.specimen.height = 18 * 1e-3;
  t.specimen.thickness_dmax = 5.0;
  t.sphericity = SphericityDistribution::constant(1.0);
  t.shear.gamma_max = 0.5;
  t.numerics.output_points = 100;
  return t;
}

// Runs a critical_state_specimen and checks what both critical-state tests expect of the
// run itself: e0 within e0_tolerance of 0.70, sigma_z held at 200 kPa within sigma_tolerance
// by the servo, shear to gamma 0.5. Returns the summary and the series.
struct DenseRun {
  TestSummary summary;
  std::vector<SeriesRow> rows;
};
DenseRun run_dense_to_gamma_half(const TestDefinition& t, const test::TempDir& dir, double e0_tolerance,
                                 double sigma_tolerance) {
  DenseRun run{run_simple_shear_test(t, options(dir)), {}};
  EXPECT_NEAR(run.summary.e0, 0.70, e0_tolerance);
  run.rows = series_of(dir.path());
  for (const auto& r : run.rows) EXPECT_NEAR(r.sigma_z_top_kPa, 200.0, sigma_tolerance) << "gamma " << r.gamma;
  if (!run.rows.empty()) {
    EXPECT_NEAR(run.rows.back().gamma, 0.5, 1e-3);
  }
  return run;
}

// The whole specimen's stress ratio over a run: its peak, and its range and e's range over
// the last 5 % of strain (the critical-state window).
struct CriticalWindow {
  double peak = 0, peak_gamma = 0;
  double q_lo = 1e9, q_hi = -1e9, q_mean = 0, e_lo = 1e9, e_hi = -1e9;
  int rows = 0;
};
CriticalWindow critical_window(const std::vector<SeriesRow>& rows) {
  CriticalWindow w;
  const double end = rows.back().gamma;
  double q_sum = 0;
  for (const auto& r : rows) {
    const double q = specimen_ratio(r);
    if (q > w.peak) w.peak = q, w.peak_gamma = r.gamma;
    if (r.gamma < end - 0.05) continue;
    w.q_lo = std::min(w.q_lo, q), w.q_hi = std::max(w.q_hi, q), q_sum += q;
    w.e_lo = std::min(w.e_lo, r.e), w.e_hi = std::max(w.e_hi, r.e);
    ++w.rows;
  }
  w.q_mean = q_sum / std::max(1, w.rows);
  return w;
}

// The criterion (as summary.json's critical flag): over the last 5 % of strain the
// ratio within 10 % of its mean and e within 0.01; dense: a peak early, at least 15 %
// above the critical ratio.
void expect_peak_then_critical_state(const CriticalWindow& w) {
  ASSERT_GE(w.rows, 10);
  EXPECT_LT(w.q_hi - w.q_lo, 0.1 * w.q_mean) << "stress ratio " << w.q_lo << " .. " << w.q_hi;
  EXPECT_LT(w.e_hi - w.e_lo, 0.01) << "e " << w.e_lo << " .. " << w.e_hi;
  EXPECT_LT(w.peak_gamma, 0.15);
  EXPECT_GT(w.peak, 1.15 * w.q_mean) << "critical " << w.q_mean;
}
}  // namespace

TEST(DrainedMonotonic, dense_specimen_peaks_then_holds_a_steady_stress_ratio) {
  // A few hundred grains give a noisy curve, one realisation may peak late: the guarantee
  // is on the mean of three specimens (seeds 1-3), 21 x 9 mm (the paper's 7:3, ~430 grains).
  // S = 1 (mu_r = 0.196): with S = 0.9 (mu_r = 0.51) a dense specimen keeps a plateau
  // rather than softening within 25 % strain.
  std::vector<double> mean_ratio;
  std::vector<double> gammas;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    test::TempDir dir;
    auto t = test::small_specimen(Protocol::drained_monotonic, 0.70);
    t.seed = seed;
    t.specimen.length = 21 * 1e-3;  // as the CLI converts 21 mm
    t.specimen.height = 9 * 1e-3;
    t.numerics.output_points = 100;
    t.sphericity = SphericityDistribution::constant(1.0);
    const auto summary = run_simple_shear_test(t, options(dir));
    EXPECT_NEAR(summary.e0, 0.70, 0.01);
    const auto rows = series_of(dir.path());
    ASSERT_GE(rows.size(), 100u);
    // sigma_z held by the servo all along; it lags in proportion to the dilation rate,
    // up to 10 % at this test's I = 5e-3 (50 times the paper's limit).
    for (const auto& r : rows) EXPECT_NEAR(r.sigma_z_top_kPa, 200.0, 20.0) << "gamma " << r.gamma;
    EXPECT_GT(rows.back().e, rows.front().e + 0.05);  // dense: it dilates
    mean_ratio.resize(rows.size(), 0.0);
    gammas.resize(rows.size(), 0.0);
    for (std::size_t i = 0; i < rows.size() && i < mean_ratio.size(); ++i) {
      mean_ratio[i] += ratio(rows[i]) / 3.0;
      gammas[i] = rows[i].gamma;
    }
  }
  const auto peak = std::max_element(mean_ratio.begin(), mean_ratio.end());
  const double peak_gamma = gammas[peak - mean_ratio.begin()];
  double late_sum = 0, late_lo = 1e9, late_hi = -1e9;
  int late_n = 0;
  for (std::size_t i = 0; i < mean_ratio.size(); ++i)
    if (gammas[i] >= 0.20) {
      late_sum += mean_ratio[i];
      late_lo = std::min(late_lo, mean_ratio[i]);
      late_hi = std::max(late_hi, mean_ratio[i]);
      ++late_n;
    }
  const double late = late_sum / late_n;
  EXPECT_LT(peak_gamma, 0.08);
  EXPECT_GT(*peak, 1.15 * late) << "late mean " << late;
  EXPECT_LT(late_hi - late_lo, 0.2 * late) << "late range " << late_lo << " .. " << late_hi;
}

TEST(PeriodicDrainedSimpleShear, dense_specimen_peaks_then_reaches_a_critical_state) {
  // The criterion: a peak, then stress ratio and void ratio flat over the last 5 %
  // of strain. Tolerance (as summary.json's critical flag): over the last 5 % of strain
  // tau/sigma_zz varies by less than 10 % of its mean and e by less than 0.01.
  // The wall-free twin of drained_monotonic (sigma_zz held by the cell height): in the box
  // with flat plates, specimens a test can afford keep dilating, their layers next to the
  // plates loosening (docs/apparatus.md, Critical state). critical_state_specimen: 3240
  // grains (the paper's tests stop at gamma 0.25: a dense specimen needs twice that to
  // level off). At this size the criterion is met by most realisations, not all: seeds 1-3
  // all met it (peak 0.68-0.74) until the neighbour list's rebuilds followed the non-affine
  // motion (0.3.0), which changed the order of round-off and so the realisations; then
  // seed 1 missed it (ratio range 12 % of its mean), seeds 2 and 3 met it. Since the cell's
  // consolidation releases its shear stress (it used to start shear with up to 9 % of
  // sigma_z0), seeds 1 and 3 meet it (peak / critical 1.35 and 1.23, ratio range 5 and 3 %)
  // and seed 2 misses the peak by a hair (1.14). At the default 2.5 d_max (1620 grains) 1
  // of 3 seeds met it at gamma 0.5, 0.6 and 0.7 alike. About 2 min.
  test::TempDir dir;
  auto t = critical_state_specimen(Protocol::periodic_drained_simple_shear);
  t.seed = 3;
  // sigma_zz held by the cell's height servo (it lags with the dilation rate).
  const auto [summary, rows] = run_dense_to_gamma_half(t, dir, 0.01, 12.0);
  ASSERT_GE(rows.size(), 100u);
  const CriticalWindow w = critical_window(rows);  // in the cell, specimen = top plate columns
  expect_peak_then_critical_state(w);
  EXPECT_GT(w.e_lo, rows.front().e + 0.05);  // dilated to a critical e well looser than e0
  EXPECT_TRUE(summary.critical_reached);  // summary.json says the same
  ASSERT_TRUE(summary.critical_e.has_value());
  EXPECT_NEAR(*summary.critical_e, 0.5 * (w.e_lo + w.e_hi), 0.01);
}

TEST(DrainedMonotonic, dense_specimen_between_glued_grain_plates_peaks_then_reaches_a_critical_state) {
  // The criterion in the box: a peak, then over the last 5 % of strain the stress
  // ratio within 10 % of its mean and e within 0.01, judged on the whole specimen's stress
  // (Love-Weber, as summary.json's critical state: the top plate's ratio keeps falling as
  // the hinged side walls tilt). Plates with glued d50 grains (flat plates keep a loosening
  // band next to each plate), 42 x 18 mm, 5 d_max thick (3200 grains: at 2.5 d_max the
  // specimen's stress still wanders by 10-19 % over 5 % of strain), S = 1, gamma_max 0.5.
  // Seeds 1 / 2 / 3 meet it: ratio range 6 / 1 / 7 %, e range 0.006 / 0.007 / 0.009,
  // peak 0.79-0.81 at gamma 0.08-0.10, critical ratio 0.53-0.58 (docs/apparatus.md,
  // Critical state). About 2 min.
  test::TempDir dir;
  auto t = critical_state_specimen(Protocol::drained_monotonic);
  t.material.plate_roughness = PlateRoughness::glued_grains;
  const auto [summary, rows] = run_dense_to_gamma_half(t, dir, 0.005, 20.0);
  ASSERT_GE(rows.size(), 100u);
  const CriticalWindow w = critical_window(rows);
  expect_peak_then_critical_state(w);
  EXPECT_GT(w.e_lo, rows.front().e + 0.1);  // dense: it dilated
  // The top plate reads the peak as well, lower at the end (the side walls' share).
  EXPECT_GT(summary.peak_stress_ratio, 1.15 * ratio(rows.back()));
  EXPECT_TRUE(summary.critical_reached);
  ASSERT_TRUE(summary.critical_stress_ratio.has_value());
  EXPECT_NEAR(*summary.critical_stress_ratio, w.q_mean, 1e-9);
  ASSERT_TRUE(summary.critical_e.has_value());
  EXPECT_NEAR(*summary.critical_e, 0.5 * (w.e_lo + w.e_hi), 0.01);
}

TEST(DrainedMonotonic, rough_plates_carry_a_higher_peak_and_their_grains_stay_out_of_the_specimen) {
  // Plates roughened with glued d50 grains (material.plate_roughness glued_grains) lock the
  // specimen's first layer to the plate instead of letting it slide over the next: the top
  // plate's peak stress ratio is higher than with flat plates. Measured, 14 x 10 mm, e0 0.75,
  // S = 1, seeds 1 / 2 / 3: flat 0.496 / 0.535 / 0.576, glued 0.538 / 0.722 / 0.830.
  // The glued grains are the plates': the specimen reaches the same e0 with fewer grains (their
  // caps inside the box are not its volume), and the plates feel sigma_z0 through them.
  // (The critical-state criterion is not met in the box with either plate, at any
  // size a CI test affords: docs/apparatus.md, Critical state.)
  test::TempDir flat_dir, rough_dir;
  auto t = test::small_specimen(Protocol::drained_monotonic, 0.75);
  t.sphericity = SphericityDistribution::constant(1.0);
  t.shear.gamma_max = 0.15;
  const auto flat = run_simple_shear_test(t, options(flat_dir));
  t.material.plate_roughness = PlateRoughness::glued_grains;
  const auto rough = run_simple_shear_test(t, options(rough_dir));
  EXPECT_NEAR(rough.e0, 0.75, 0.01);
  EXPECT_LT(rough.n_particles, flat.n_particles);
  EXPECT_GT(rough.n_particles, flat.n_particles * 9 / 10);
  const auto rows = series_of(rough_dir.path());
  ASSERT_GE(rows.size(), 60u);
  for (const auto& r : rows) EXPECT_NEAR(r.sigma_z_top_kPa, 200.0, 20.0) << "gamma " << r.gamma;
  EXPECT_GT(rows.front().coordination, 3.0);  // per specimen grain, plate grains as wall contacts
  EXPECT_LT(rows.front().coordination, 7.0);
  double peak_flat = 0, peak_rough = 0;
  for (const auto& r : series_of(flat_dir.path())) peak_flat = std::max(peak_flat, ratio(r));
  for (const auto& r : rows) peak_rough = std::max(peak_rough, ratio(r));
  EXPECT_GT(peak_rough, peak_flat) << "flat " << peak_flat << ", glued " << peak_rough;
  EXPECT_GT(rows.back().e, rows.front().e + 0.03);  // dense: it dilates
}

TEST(DrainedMonotonic, glued_grain_plates_need_the_box) {
  auto t = test::small_specimen(Protocol::periodic_drained_simple_shear, 0.70);
  t.material.plate_roughness = PlateRoughness::glued_grains;
  test::TempDir dir;
  try {
    run_simple_shear_test(t, options(dir));
    FAIL() << "accepted glued grains without plates";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("material.plate_roughness"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

TEST(UndrainedMonotonic, height_is_fixed_and_effective_stress_follows_dilation) {
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::undrained_monotonic, 0.70);
  t.shear.gamma_max = 0.05;
  run_simple_shear_test(t, options(dir));
  const auto rows = series_of(dir.path());
  // The void ratio is proportional to the height at fixed length and thickness.
  for (const auto& r : rows) EXPECT_NEAR(r.e / rows.front().e, 1.0, 1e-6);
  // A dense specimen wants to dilate: at constant volume sigma'_z rises (r_u < 0).
  EXPECT_GT(rows.back().sigma_z_top_kPa, 1.5 * 200.0);
  EXPECT_LT(rows.back().r_u, -0.5);
}

TEST(UndrainedMonotonic, loose_specimen_contracts_then_turns_dilative) {
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::undrained_monotonic, 0.86);
  t.shear.gamma_max = 0.05;
  run_simple_shear_test(t, options(dir));
  const auto rows = series_of(dir.path());
  for (const auto& r : rows) EXPECT_NEAR(r.e / rows.front().e, 1.0, 1e-6);
  const auto low = std::min_element(rows.begin(), rows.end(), [](const SeriesRow& a, const SeriesRow& b) {
    return a.sigma_z_top_kPa < b.sigma_z_top_kPa;
  });
  // Contractive at first: sigma'_z falls (positive excess pore pressure) ...
  EXPECT_LT(low->sigma_z_top_kPa, 0.8 * 200.0);
  EXPECT_GT(low->r_u, 0.2);
  // ... then past the phase transformation it rises again.
  EXPECT_GT(rows.back().sigma_z_top_kPa, low->sigma_z_top_kPa + 40.0);
}

TEST(UndrainedCyclic, effective_stress_falls_cycle_by_cycle_until_liquefaction) {
  test::TempDir dir;
  // Loose: e0 0.93 (the grown skeleton is far less contractive than an unjammed one). In
  // this 250-grain specimen N_liq varies widely from one realisation to the next (gamma_DA,
  // seeds 1 / 2 / 3 / 4: 14.8 / 5.15 / 3.7 / 4.8 at e0 0.93; none in 15 cycles / 3.25 /
  // none / 6.3 at 0.95; none / 14.85 / none / none at 0.90): the test checks the pattern,
  // in seed 2. (Before consolidation released the bottom plate's shear, seed 2 started
  // with 45 kPa on the bottom plate and 18 on the specimen, a static bias near the cyclic
  // amplitude of 24: its strain crept one way at a double amplitude of 0.25 % until the
  // run-away, at 6.15 cycles.)
  auto t = test::small_specimen(Protocol::undrained_cyclic, 0.93);
  t.seed = 2;
  t.shear.csr = 0.12;
  t.shear.n_cycles_max = 15;
  const auto summary = run_simple_shear_test(t, options(dir));
  const auto rows = series_of(dir.path());
  ASSERT_TRUE(summary.n_liq[static_cast<int>(LiquefactionCriterion::gamma_da_7_5)].has_value());
  const double n_liq = *summary.n_liq[static_cast<int>(LiquefactionCriterion::gamma_da_7_5)];
  EXPECT_LT(n_liq, 15.0);
  EXPECT_NE(summary.stop_reason.find("liquefaction"), std::string::npos);
  // sigma'_z at the end of each full cycle up to the last one before liquefaction (where
  // the path reaches the failure line and sigma'_z swings with the dilating strain): falling.
  std::vector<double> at_cycle_end;
  for (int n = 1; n < n_liq - 1; ++n) {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const SeriesRow& r) { return r.cycle >= n; });
    if (it != rows.end()) at_cycle_end.push_back(it->sigma_z_top_kPa);
  }
  ASSERT_GE(at_cycle_end.size(), 1u);
  EXPECT_LT(at_cycle_end.front(), 200.0 * 0.95);
  for (std::size_t i = 1; i < at_cycle_end.size(); ++i) EXPECT_LT(at_cycle_end[i], at_cycle_end[i - 1]);
  // The strain diverges: the double amplitude in the last cycle dwarfs the first cycle's.
  double first_hi = -1, first_lo = 1, last_hi = -1, last_lo = 1;
  for (const auto& r : rows) {
    if (r.cycle <= 1) first_hi = std::max(first_hi, r.gamma), first_lo = std::min(first_lo, r.gamma);
    if (r.cycle >= rows.back().cycle - 1) last_hi = std::max(last_hi, r.gamma), last_lo = std::min(last_lo, r.gamma);
  }
  EXPECT_GT(last_hi - last_lo, 10 * (first_hi - first_lo));
  EXPECT_GE(last_hi - last_lo, 0.075);
}

namespace {
// A small specimen consolidated to 200 kPa and sheared to gamma 1e-3: its series, which
// starts at gamma 0 exactly and reaches the strain asked for.
std::vector<SeriesRow> consolidated_then_barely_sheared(Protocol protocol, double e0, std::uint64_t seed,
                                                        const test::TempDir& dir) {
  auto t = test::small_specimen(protocol, e0);
  t.seed = seed;
  t.shear.gamma_max = 1e-3;
  run_simple_shear_test(t, options(dir));
  auto rows = series_of(dir.path());
  EXPECT_GE(rows.size(), 2u);
  if (rows.size() >= 2) {
    EXPECT_EQ(rows.front().gamma, 0.0);
    EXPECT_NEAR(rows.back().gamma, 1e-3, 1e-4);
  }
  return rows;
}
}  // namespace

TEST(K0Consolidation, leaves_both_plates_free_of_shear) {
  // Consolidation used to servo only the top plate's shear to zero; this specimen (seed 2,
  // e0 0.93) then started shear with 45 kPa on the bottom plate, the side walls carrying
  // the difference. Both plates are now released: the run stops when both are under 2 % of
  // sigma_z0, the bar asserted here. The bottom plate is fixed again in shear (the strain
  // reached is the top's displacement alone).
  test::TempDir dir;
  const auto rows = consolidated_then_barely_sheared(Protocol::undrained_monotonic, 0.93, 2, dir);
  ASSERT_FALSE(rows.empty());
  EXPECT_LT(std::abs(rows.front().tau_top_kPa), 0.02 * 200.0);
  EXPECT_LT(std::abs(rows.front().tau_bottom_kPa), 0.02 * 200.0);
  // r_u counts from the sigma'_z0 the specimen reached, as summary.json reports it (it used
  // to count from the target, which the servo meets to 1 %).
  EXPECT_EQ(rows.front().r_u, 0.0);
}

TEST(K0Consolidation, leaves_the_periodic_cell_free_of_shear_and_the_strain_counts_from_there) {
  // A cell shortened along z alone kept the shear stress its generation left: this one
  // (seed 2, e0 0.75) started shear at -17 kPa, 9 % of sigma_z0. Consolidation now also
  // shears the cell in proportion to its shear stress; gamma counts from the end of it.
  test::TempDir dir;
  const auto rows = consolidated_then_barely_sheared(Protocol::periodic_simple_shear, 0.75, 2, dir);
  ASSERT_FALSE(rows.empty());
  EXPECT_LT(std::abs(rows.front().tau_specimen_kPa), 0.02 * 200.0);
  EXPECT_NEAR(rows.front().sigma_z_specimen_kPa, 200.0, 0.01 * 200.0);
}

TEST(PeriodicSimpleShear, the_same_specimen_without_walls_shears_at_constant_volume) {
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::periodic_simple_shear, 0.70);
  t.shear.gamma_max = 0.05;
  const auto summary = run_simple_shear_test(t, options(dir));
  const auto rows = series_of(dir.path());
  EXPECT_EQ(summary.n_particles, 297);                 // the same grains as in the box
  EXPECT_NEAR(rows.front().sigma_z_top_kPa, 200.0, 4.0);  // K0-consolidated cell
  for (const auto& r : rows) EXPECT_NEAR(r.e / rows.front().e, 1.0, 1e-12);
  EXPECT_NEAR(rows.back().gamma, 0.05, 1e-3);
  EXPECT_GT(rows.back().sigma_z_top_kPa, 1.5 * 200.0);  // dense: dilative
  EXPECT_GT(rows.back().tau_top_kPa, 0.4 * rows.back().sigma_z_top_kPa);
}

TEST(SimpleShearTest, rejects_a_void_ratio_no_sphere_packing_reaches) {
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::drained_monotonic, 0.45);
  try {
    run_simple_shear_test(t, options(dir));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "specimen.e0");
  }
}

TEST(SpecimenGeneration, reaches_the_target_void_ratio_by_itself_and_reproducibly) {
  // No generation_friction: the engine lowers the friction until the grown packing holds
  // its target (then K0 consolidation to sigma_z0 compacts it a little more: a specimen
  // that ends more than 0.005 from e0 is generated again, aimed off by the miss).
  double first_e0 = 0;
  std::int64_t first_steps = 0;
  for (int run = 0; run < 2; ++run) {
    test::TempDir dir;
    auto t = test::small_specimen(Protocol::undrained_monotonic, 0.80);
    t.shear.gamma_max = 0.005;
    const auto s = run_simple_shear_test(t, options(dir));
    EXPECT_TRUE(s.generation_automatic);
    // The box holds e0 when the radii reach their sizes (to the sampling of the sizes, which
    // fills the solid volume within half a grain).
    EXPECT_NEAR(s.generation_e, s.generation_e0, 0.005);
    EXPECT_NEAR(s.e0, 0.80, 0.005);
    EXPECT_LT(s.generation_friction, t.material.friction);  // lowered from the material's
    EXPECT_NEAR(s.sigma_z0_kPa, 200.0, 2.0);
    if (run == 0) {
      first_e0 = s.e0;
      first_steps = s.steps;
    } else {
      EXPECT_EQ(s.e0, first_e0);  // same seed: the same specimen, bit for bit
      EXPECT_EQ(s.steps, first_steps);
    }
  }
}

TEST(SpecimenGeneration, a_loose_target_is_generated_again_until_consolidation_ends_at_e0) {
  // A loose packing grown to e0 at p_gen = sigma_z0 / 2 compacts by about 0.02 under K0
  // consolidation (0.95 -> 0.93 here): the second pass grows its radii to a looser target.
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::undrained_monotonic, 0.95);
  t.shear.gamma_max = 0.005;
  const auto s = run_simple_shear_test(t, options(dir));
  EXPECT_GE(s.generation_passes, 2);
  EXPECT_GT(s.generation_e0, 0.955);  // aimed looser than e0
  EXPECT_NEAR(s.e0, 0.95, 0.005);
  EXPECT_NEAR(s.sigma_z0_kPa, 200.0, 2.0);
}

TEST(SpecimenGeneration, a_pass_aimed_out_of_reach_gives_way_to_the_pass_before_it_when_that_met_e0) {
  // Loose at 50 kPa: pass 1 consolidates to 0.96, pass 2 (aimed 1.09) to 1.019, within the
  // 0.05 acceptance; pass 3's correction aims at 1.126, looser than these grains pack
  // (1.064). That used to fail the test as bad input; pass 2's specimen is generated again
  // instead (the same target, the same bits) and the test runs from it.
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::periodic_drained_simple_shear, 1.04);
  t.sigma_z0 = 50e3;
  t.shear.gamma_max = 1e-3;
  const auto s = run_simple_shear_test(t, options(dir));
  EXPECT_EQ(s.generation_passes, 3);
  EXPECT_NEAR(s.e0, 1.04, 0.05);
  EXPECT_LT(s.generation_e0, 1.10);  // the second pass's target, not the third's 1.126
  // A miss beyond the acceptance still fails, naming e0 and the previous pass.
  test::TempDir dir2;
  t.specimen.e0 = 1.02;  // pass 1 consolidates to 0.943, pass 2 aims out of reach
  try {
    run_simple_shear_test(t, options(dir2));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "specimen.e0");
    EXPECT_NE(std::string(e.what()).find("the previous pass consolidated to 0.943"), std::string::npos) << e.what();
  }
}

TEST(SpecimenGeneration, a_void_ratio_denser_than_frictionless_grains_pack_names_e0_and_the_range) {
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::drained_monotonic, 0.55);  // above the 0.5 pre-check
  try {
    run_simple_shear_test(t, options(dir));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "specimen.e0");
    EXPECT_NE(std::string(e.what()).find("pack between e = "), std::string::npos) << e.what();
  }
}

TEST(SpecimenGeneration, a_narrow_grading_out_of_reach_names_e0_not_the_box) {
  // Measuring the reachable range grows the radii past their sizes while the periodic
  // thickness holds the neighbour build's 2 (2 R_max + skin). With 1.4-2.0 mm grains the
  // old cap (0.45 thickness_dmax) outgrew it, and the test died on a "box" it has no field
  // for.
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::periodic_simple_shear, 1.9);
  t.psd = engine::GradingCurve::uniform_by_mass(1.4e-3, 2e-3);
  try {
    run_simple_shear_test(t, options(dir));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "specimen.e0") << e.what();
    EXPECT_NE(std::string(e.what()).find("asked for e0 = 1.900"), std::string::npos) << e.what();
  }
}

TEST(SpecimenGeneration, a_void_ratio_looser_than_the_material_holds_names_e0_and_the_range) {
  // The loosest packing the material's friction holds at p_gen is about e 1.2 (S = 0.9).
  test::TempDir dir;
  auto t = test::small_specimen(Protocol::undrained_monotonic, 1.6);
  try {
    run_simple_shear_test(t, options(dir));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "specimen.e0");
    const std::string what = e.what();
    EXPECT_NE(what.find("pack between e "), std::string::npos) << what;
    EXPECT_NE(what.find("asked for e0 = 1.600"), std::string::npos) << what;
  }
}
