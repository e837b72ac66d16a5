// A run split at a checkpoint and restarted equals the uninterrupted run bit for bit.
#include <gtest/gtest.h>


#include "core/errors.h"
#include "engine/io/checkpoint.h"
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
