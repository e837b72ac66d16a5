// Particles attached to a wall (engine/attached_particles.h): moved rigidly with it, their
// loads the wall's, their contacts the wall's, stored in checkpoints, thread-count independent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/errors.h"
#include "engine/io/checkpoint.h"
#include "engine/simulation.h"
#include "tests/engine/dense_packing.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
using namespace shearlab::engine;

namespace {

Wall floor_plane() {
  Wall w;
  w.name = "floor";
  w.point = Vec3::Zero();
  w.hinge = Vec3::Zero();
  w.normal = Vec3::UnitZ();
  w.axis_u = Vec3::UnitX();
  return w;
}

// A dense periodic packing with a far plane below it whose velocity drags 20 of its grains
// (every 15th) through the others: attached particles in a crowd, for the bitwise checks.
Simulation dragged_packing(int threads) {
  Simulation sim = engine::test::dense_periodic_packing(300, 0.58, threads);
  Wall w = floor_plane();
  w.point = sim.cell().lo - Vec3(0, 0, 1.0);  // 1 m below: no contact with any grain
  w.hinge = w.point;
  const std::size_t wi = sim.add_wall(w);
  sim.set_wall_velocity(wi, Vec3(1.0, 0.0, 0.0));
  for (std::size_t i = 0; i < sim.particle_count(); i += 15) sim.attach_to_wall(i, wi);
  return sim;
}

}  // namespace

TEST(AttachedParticle, moves_rigidly_with_a_translating_and_turning_wall) {
  // Its coordinates in the wall's frame stay what they were (to round-off, 1e-12 m over 2000
  // steps), while a free particle next to it would not move at all.
  Simulation sim(engine::test::plain_linear_settings(1e5));
  sim.add_wall(floor_plane());
  const std::size_t i = sim.add_particle({.position = Vec3(2e-3, 0, -0.2e-3), .radius = 1e-3});
  sim.attach_to_wall(i, 0);
  sim.set_wall_velocity(0, Vec3(1e-2, 0, 3e-3));
  sim.set_wall_angular_velocity(0, Vec3(0, 2.0, 0), Vec3(-1e-3, 0, 0));
  sim.set_timestep(1e-5);
  auto frame = [&](const Vec3& x) {
    const Wall& w = sim.wall(0);
    const Vec3 d = x - w.point;
    return Vec3(d.dot(w.axis_u), d.dot(w.axis_v()), d.dot(w.normal));
  };
  const Vec3 before = frame(sim.particles().position[i]);
  sim.step(2000);  // 0.02 s: the wall turned by 0.04 rad and moved 0.2 mm
  const Vec3 after = frame(sim.particles().position[i]);
  EXPECT_NEAR((after - before).norm(), 0.0, 1e-12);
  EXPECT_NEAR(sim.wall(0).normal.x(), std::sin(0.04), 1e-9);  // the wall did turn
  EXPECT_NEAR(sim.particles().rotation[i].y(), 0.04, 1e-12);  // and the grain with it
  EXPECT_EQ(sim.energy().kinetic, 0.0);  // part of the wall: no kinetic energy of its own
}

TEST(AttachedParticle, passes_the_weight_of_a_grain_resting_on_it_to_its_wall) {
  // A free grain on an attached one, under gravity, damped to rest: the wall carries its weight
  // (1e-3 relative: the residual oscillation) through one contact, reported as the wall's.
  const double r = 1e-3, g = 9.81;
  SimulationSettings s = engine::test::plain_linear_settings(1e4);
  s.local_damping = 0.7;
  s.gravity = Vec3(0, 0, -g);
  s.timestep = 2e-6;
  Simulation sim(s);
  sim.add_wall(floor_plane());
  const std::size_t glued = sim.add_particle({.position = Vec3(0, 0, -0.01 * r), .radius = r});
  const std::size_t grain = sim.add_particle({.position = Vec3(0, 0, 1.99 * r), .radius = r});
  sim.attach_to_wall(glued, 0);
  sim.step(40000);
  const double weight = sim.particles().mass[grain] * g;
  EXPECT_NEAR(sim.wall_load(0).force.z(), -weight, 1e-3 * weight);
  EXPECT_NEAR(sim.wall_load(0).force.x(), 0.0, 1e-9 * weight);
  EXPECT_EQ(sim.wall_load(0).contacts, 1u);
  EXPECT_EQ(sim.particles().position[glued], Vec3(0, 0, -0.01 * r));  // it never moved
  const auto cs = sim.contacts();
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_TRUE(cs[0].with_wall);
  EXPECT_EQ(cs[0].first, grain);
  EXPECT_EQ(cs[0].second, 0u);
  EXPECT_NEAR(cs[0].normal_force, weight, 1e-3 * weight);
  EXPECT_LT(cs[0].branch.z(), -0.99 * r);  // from the free centre down to the contact point
  // Love-Weber of the free grain alone: sigma_zz V = F r (compression positive).
  EXPECT_NEAR(love_weber_stress(sim, 1.0)(2, 2), weight * r, 2e-3 * weight * r);
}

TEST(AttachedParticle, its_contacts_do_work_on_the_free_grains_as_the_walls_do) {
  // A grain pushed along by an attached one (the wall drives it at constant speed against the
  // grain's damping-free inertia, no gravity): the boundary work equals the kinetic energy it
  // gains plus what the contact stores and dissipates (5e-3 relative).
  const double r = 1e-3;
  SimulationSettings s = engine::test::plain_linear_settings(1e4);
  s.timestep = 2e-6;
  s.contact.normal_damping_ratio = 0.2;
  Simulation sim(s);
  sim.add_wall(floor_plane());
  const std::size_t glued = sim.add_particle({.position = Vec3(0, 0, 5 * r), .radius = r});
  sim.add_particle({.position = Vec3(2.05 * r, 0, 5 * r), .radius = r});
  sim.attach_to_wall(glued, 0);
  sim.set_wall_velocity(0, Vec3(0.05, 0, 0));
  sim.step(5000);
  const EnergyReport e = sim.energy();
  ASSERT_GT(e.kinetic, 0.0);  // it was hit and moves
  const double out =
      e.kinetic + e.elastic + e.ledger.dashpot_dissipated + e.ledger.friction_dissipated;
  EXPECT_NEAR(e.ledger.boundary_work, out, 5e-3 * out);
}

TEST(AttachedParticle, one_and_two_threads_give_bit_identical_states) {
  Simulation a = dragged_packing(1);
  Simulation b = dragged_packing(2);
  a.step(1000);  // they move 0.33 mm, past the 0.3 mm skin: the lists are rebuilt
  b.step(1000);
  ASSERT_GT(a.neighbor_builds(), 1u);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  const std::size_t bytes = pa.size() * sizeof(Vec3);
  EXPECT_EQ(0, std::memcmp(pa.position.data(), pb.position.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.velocity.data(), pb.velocity.data(), bytes));
  EXPECT_EQ(0, std::memcmp(pa.angular_velocity.data(), pb.angular_velocity.data(), bytes));
  const std::size_t w = a.wall_count() - 1;
  EXPECT_GT(a.wall_load(w).contacts, 5u);
  EXPECT_EQ(a.wall_load(w).force, b.wall_load(w).force);
  EXPECT_EQ(a.wall_load(w).torque, b.wall_load(w).torque);
  EXPECT_EQ(a.energy().ledger.boundary_work, b.energy().ledger.boundary_work);
  EXPECT_GT(a.energy().ledger.boundary_work, 0.0);  // the wall drives them through the crowd
}

TEST(AttachedParticle, a_checkpoint_keeps_the_attachments_and_the_run_continues_bit_identically) {
  shearlab::test::TempDir dir;
  Simulation a = dragged_packing(1);
  Simulation c = dragged_packing(1);
  a.step(500);
  save_checkpoint(a, (dir.path() / "cp.h5").string());
  Simulation b = load_checkpoint((dir.path() / "cp.h5").string());
  EXPECT_EQ(b.attached_particles(), a.attached_particles());
  EXPECT_TRUE(b.attached(15));
  EXPECT_FALSE(b.attached(16));
  a.step(700);
  b.step(700);
  c.step(1200);
  const std::size_t bytes = a.particles().size() * sizeof(Vec3);
  EXPECT_EQ(0, std::memcmp(a.particles().position.data(), b.particles().position.data(), bytes));
  EXPECT_EQ(0, std::memcmp(c.particles().position.data(), b.particles().position.data(), bytes));
  const std::size_t w = a.wall_count() - 1;
  EXPECT_EQ(a.wall_load(w).force, b.wall_load(w).force);
}

TEST(AttachedParticle, attaching_to_a_missing_wall_or_particle_names_it) {
  Simulation sim(engine::test::plain_linear_settings(1e5));
  sim.add_wall(floor_plane());
  sim.add_particle({.position = Vec3(0, 0, 1e-3), .radius = 1e-3});
  EXPECT_THROW(sim.attach_to_wall(0, 1), InputError);
  EXPECT_THROW(sim.attach_to_wall(1, 0), InputError);
  EXPECT_TRUE(sim.attached_particles().empty());
  EXPECT_TRUE(sim.particles().driver_wall.empty());  // nothing held while none is attached
}
