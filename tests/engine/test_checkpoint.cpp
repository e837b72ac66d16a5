// A run split at a checkpoint and restarted equals the uninterrupted run bit for bit.
#include <gtest/gtest.h>

#include <cmath>


#include "core/errors.h"
#include "engine/io/checkpoint.h"
#include "engine/io/hdf5_file.h"
#include "tests/engine/dense_packing.h"
#include "tests/engine/identical_states.h"
#include "tests/support/temp_dir.h"

using namespace shearlab::engine;

TEST(Checkpoint, restart_of_a_sheared_periodic_run_is_bit_identical) {
  shearlab::test::TempDir dir;
  Simulation a = test::dense_periodic_packing(300, 0.6, 1);
  test::start_simple_shear(a, 10.0);
  a.step(4000);
  save_checkpoint(a, (dir / "cp.h5").string());
  const std::uint64_t builds_before = a.neighbor_builds();
  a.step(4000);
  ASSERT_GT(a.neighbor_builds(), builds_before);  // the restart must also cross rebuilds
  Simulation b = load_checkpoint((dir / "cp.h5").string());
  b.step(4000);
  test::expect_identical_states(a, b);
  EXPECT_EQ(a.rng()(), b.rng()());
}

// The pair loop reads radius, mass and mu_r from a copy side by side (Particles::pair_body):
// a mu_r set mid-run must reach it as it does a run restarted from the arrays. And the
// change must matter, or the comparison shows nothing.
TEST(Checkpoint, a_rolling_friction_set_mid_run_acts_as_in_a_run_restarted_with_it) {
  shearlab::test::TempDir dir;
  Simulation a = test::dense_periodic_packing(300, 0.6, 1);
  test::start_simple_shear(a, 10.0);
  a.step(1000);
  save_checkpoint(a, (dir / "before.h5").string());
  const double at_change = a.energy().ledger.rolling_dissipated;
  Simulation unchanged = load_checkpoint((dir / "before.h5").string());
  for (std::size_t i = 0; i < a.particle_count(); ++i) a.set_rolling_friction(i, 0.5 + 1e-3 * (i % 7));
  for (std::size_t i = 0; i < a.particle_count(); ++i) {
    EXPECT_EQ(a.particles().pair_body[i].rolling_friction, a.particles().rolling_friction[i]);
    EXPECT_EQ(a.particles().pair_body[i].radius, a.particles().radius[i]);
    EXPECT_EQ(a.particles().pair_body[i].mass, a.particles().mass[i]);
  }
  save_checkpoint(a, (dir / "cp.h5").string());
  Simulation b = load_checkpoint((dir / "cp.h5").string());
  a.step(1000);
  b.step(1000);
  unchanged.step(1000);
  test::expect_identical_states(a, b);
  // (A higher limit slips less: less is dissipated in rolling.)
  const double rolled = a.energy().ledger.rolling_dissipated - at_change;
  const double before = unchanged.energy().ledger.rolling_dissipated - at_change;
  EXPECT_LT(rolled, 0.8 * before) << rolled << " against " << before;
}

TEST(Checkpoint, restart_with_walls_gravity_and_damping_is_bit_identical) {
  shearlab::test::TempDir dir;
  SimulationSettings s = test::bench_like_settings(1);
  s.gravity = Vec3(0, 0, -9.81);
  s.local_damping = 0.7;
  s.timestep = 2.5e-7;
  PeriodicCell cell;
  cell.hi = Vec3(0.01, 0.01, 0.05);
  cell.periodic = {false, true, false};
  Simulation a(s, cell);
  for (int iz = 0; iz < 3; ++iz)
    for (int iy = 0; iy < 4; ++iy)
      for (int ix = 0; ix < 4; ++ix)
        a.add_particle({.position = Vec3(1.1e-3 + 2.2e-3 * ix + 1e-5 * iz, 1.25e-3 + 2.5e-3 * iy, 1e-3 + 2e-3 * iz),
                        .radius = 0.9e-3, .rolling_friction = 0.2});
  Wall floor;
  floor.name = "bottom";
  floor.normal = Vec3::UnitZ();
  a.add_wall(floor);
  Wall side;
  side.name = "hinged side";
  side.point = Vec3(0, 0.005, 0.01);
  side.normal = Vec3::UnitX();
  side.axis_u = Vec3::UnitY();
  side.half_u = 0.005;
  side.half_v = 0.01;
  a.add_wall(side);
  a.set_wall_angular_velocity(1, Vec3(0, 0.5, 0), Vec3(0, 0, 0));
  a.step(4000);
  save_checkpoint(a, (dir / "cp.h5").string());
  a.step(4000);
  Simulation b = load_checkpoint((dir / "cp.h5").string());
  EXPECT_EQ(b.wall(1).name, "hinged side");
  b.step(4000);
  test::expect_identical_states(a, b);
}

TEST(Checkpoint, missing_file_is_an_input_error) {
  EXPECT_THROW(load_checkpoint("/nonexistent/cp.h5"), shearlab::InputError);
}

// A change between steps (here a position set again) asks for a rebuild, which carries
// the contacts' history over from the lists: a checkpoint taken before that rebuild must
// keep them too, or the restarted run starts its contacts afresh.
TEST(Checkpoint, a_checkpoint_taken_while_a_rebuild_is_pending_keeps_the_contact_history) {
  shearlab::test::TempDir dir;
  Simulation a = test::dense_periodic_packing(300, 0.6, 1);
  test::start_simple_shear(a, 10.0);
  a.step(1000);
  a.set_position(0, a.particles().position[0]);
  save_checkpoint(a, (dir / "cp.h5").string());
  ASSERT_EQ(io::Hdf5File((dir / "cp.h5").string(), io::Hdf5File::Mode::read).attribute_int("/neighbors", "built"), 0);
  Simulation b = load_checkpoint((dir / "cp.h5").string());
  a.step(1000);
  b.step(1000);
  test::expect_identical_states(a, b);
}

namespace {
// A checkpoint of a short sheared run (300 particles).
std::string sheared_checkpoint(const shearlab::test::TempDir& dir) {
  Simulation a = test::dense_periodic_packing(300, 0.6, 1);
  test::start_simple_shear(a, 10.0);
  a.step(20);
  const std::string path = (dir / "cp.h5").string();
  save_checkpoint(a, path);
  return path;
}
// That checkpoint with one dataset replaced by `values`.
template <class T>
std::string checkpoint_with(const shearlab::test::TempDir& dir, const std::string& dataset, std::vector<T> values) {
  const std::string path = sheared_checkpoint(dir);
  io::Hdf5File f(path, io::Hdf5File::Mode::append);
  f.write(dataset, values.data(), values.size());
  return path;
}
std::string load_error(const std::string& path) {
  try {
    load_checkpoint(path);
  } catch (const shearlab::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// The step indexes the arrays by particle and by pair: arrays that disagree are refused
// with the file and the dataset named, not read out of bounds.
TEST(Checkpoint, arrays_that_disagree_in_length_are_an_input_error_naming_the_dataset) {
  shearlab::test::TempDir dir;
  const std::string short_state = checkpoint_with(dir, "/neighbors/pairs/state", std::vector<std::uint8_t>(3, 0));
  const std::string e = load_error(short_state);
  EXPECT_NE(e.find(short_state), std::string::npos) << e;
  EXPECT_NE(e.find("/neighbors/pairs/state"), std::string::npos) << e;
  EXPECT_NE(e.find("one per pair"), std::string::npos) << e;
  const std::string short_mass = checkpoint_with(dir, "/particles/mass", std::vector<double>(5, 1.0));
  EXPECT_NE(load_error(short_mass).find("/particles/mass"), std::string::npos) << load_error(short_mass);
}

TEST(Checkpoint, a_pair_naming_a_particle_out_of_range_is_an_input_error) {
  shearlab::test::TempDir dir;
  std::vector<std::uint32_t> second;
  io::Hdf5File(sheared_checkpoint(dir), io::Hdf5File::Mode::read).read("/neighbors/pairs/second", second);
  ASSERT_FALSE(second.empty());
  second.back() = 300;  // of 300 particles
  const std::string path = checkpoint_with(dir, "/neighbors/pairs/second", second);
  const std::string e = load_error(path);
  EXPECT_NE(e.find("/neighbors/pairs/second"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 300)"), std::string::npos) << e;
}

TEST(Checkpoint, a_record_cut_short_is_an_input_error) {
  shearlab::test::TempDir dir;
  const std::string path = checkpoint_with(dir, "/settings/contact", std::vector<double>(4, 0.0));
  const std::string e = load_error(path);
  EXPECT_NE(e.find("/settings/contact"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 12"), std::string::npos) << e;
}
