// Periodic wrap-around, sheared (Lees-Edwards) images, momentum conservation,
// determinism across thread counts, history across neighbour rebuilds.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/engine/dense_packing.h"
#include "tests/engine/identical_states.h"

using namespace shearlab::engine;

namespace {

PeriodicCell cube(double side) {
  PeriodicCell c;
  c.hi = Vec3::Constant(side);
  c.periodic = {true, true, true};
  return c;
}

Vec3 momentum(const Simulation& sim) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < sim.particle_count(); ++i) p += sim.particles().mass[i] * sim.particles().velocity[i];
  return p;
}

}  // namespace

TEST(PeriodicCell, spheres_collide_across_the_boundary_and_wrap_back_into_the_box) {
  const double r = 1e-3, side = 10e-3, v0 = 0.1, kn = 1e5;
  SimulationSettings s = test::plain_linear_settings(kn);
  const double m = 2650 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double tc = std::numbers::pi * std::sqrt(m / 2 / kn);
  s.timestep = tc / 1000;
  Simulation sim(s, cube(side));
  // 0 sits just right of x = 0 and moves left; 1 sits just left of x = side, moves right:
  // they meet across the boundary.
  sim.add_particle({.position = Vec3(1.05 * r, 5e-3, 5e-3), .radius = r, .velocity = Vec3(-v0, 0, 0)});
  sim.add_particle({.position = Vec3(side - 1.05 * r, 5e-3, 5e-3), .radius = r, .velocity = Vec3(v0, 0, 0)});
  const double t_end = 0.1 * r / v0 + 2 * tc;
  while (sim.time() < t_end) sim.step();
  // Equal masses, elastic, head-on: the velocities are reversed (0.5 %).
  EXPECT_NEAR(sim.particles().velocity[0].x(), v0, 0.005 * v0);
  EXPECT_NEAR(sim.particles().velocity[1].x(), -v0, 0.005 * v0);
  // A free flight across the box comes back in at the other side.
  sim.set_velocity(0, Vec3(0, 0, -1.0));
  sim.set_velocity(1, Vec3(0, 0, 0));
  sim.step(static_cast<std::uint64_t>(7e-3 / sim.timestep()));  // 7 mm down from z = 5 mm
  sim.step(static_cast<std::uint64_t>(2.0 * 0.4 * r / sim.timestep()) + 2);  // past the next rebuild
  const Vec3 x = sim.particles().position[0];
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(x[a], -r) << a;
    EXPECT_LT(x[a], side + r) << a;
  }
  EXPECT_NEAR(std::fmod(x.z() + side, side), std::fmod(5e-3 - sim.time() + 2 * side, side) , 2 * r);
}

TEST(PeriodicCell, sheared_image_is_offset_by_the_strain_and_moves_with_the_shear_velocity) {
  const double r = 1e-3, side = 10e-3, kn = 1e5, rate = 10.0;
  SimulationSettings s = test::plain_linear_settings(kn);
  s.timestep = 1e-7;
  PeriodicCell c = cube(side);
  c.shear_rate = rate;
  c.shear_offset = 3e-3;  // the image above is displaced by 3 mm in x
  Simulation sim(s, c);
  // Top sphere at x = 5 mm; the bottom sphere's image above sits at x_b + 3 mm = 5 mm,
  // z_b + side: 1.8 r above the top sphere, so they overlap by 0.2 r across z.
  sim.add_particle({.position = Vec3(5e-3, 5e-3, side - 0.9 * r), .radius = r});
  sim.add_particle({.position = Vec3(2e-3, 5e-3, 0.9 * r), .radius = r});
  sim.step();
  const auto cs = sim.contacts();
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].first, 0u);
  // Read after the step: the offset (and so the image) has moved on by rate * side * dt.
  EXPECT_NEAR(cs[0].branch.x(), rate * side * s.timestep, 1e-12);
  EXPECT_NEAR(cs[0].branch.z(), 1.8 * r, 1e-4 * r);  // the pair pushes apart by ~2e-5 r in a step
  // Normal force kn * 0.2 r on the top sphere, downwards; the image slides by +x at
  // rate * side, so the first shear increment ks * rate * side * dt drags it along +x.
  const Vec3 f0 = sim.particles().force[0];
  EXPECT_NEAR(f0.z(), -kn * 0.2 * r, 1e-9 * kn * r);
  EXPECT_NEAR(f0.x(), kn / 2 * rate * side * s.timestep, 1e-9 * kn * rate * side * s.timestep);
  EXPECT_NEAR(sim.cell().shear_offset, 3e-3 + rate * side * s.timestep, 1e-15);
}

TEST(Momentum, is_conserved_to_round_off_in_a_periodic_box_without_walls) {
  Simulation sim = test::dense_periodic_packing(300, 0.6, 1);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 0.05);
  for (std::size_t i = 0; i < sim.particle_count(); ++i) {
    sim.set_velocity(i, Vec3(n01(rng), n01(rng), n01(rng)));
    sim.set_angular_velocity(i, Vec3(n01(rng), n01(rng), n01(rng)) * 100.0);
  }
  const Vec3 p0 = momentum(sim);
  double scale = 0.0;
  for (std::size_t i = 0; i < sim.particle_count(); ++i)
    scale += sim.particles().mass[i] * sim.particles().velocity[i].norm();
  std::size_t touching = 0;
  for (int k = 0; k < 30; ++k) {
    sim.step(100);
    touching += sim.contact_count();
  }
  ASSERT_GT(touching, 300u);
  // Pair forces are equal and opposite: only round-off remains (1e-12 of sum m |v|).
  EXPECT_LT((momentum(sim) - p0).norm(), 1e-12 * scale);
}

TEST(Determinism, one_and_two_threads_give_bit_identical_states) {
  const Simulation a = test::sheared_dense_packing(600, 1, 3000);
  const Simulation b = test::sheared_dense_packing(600, 2, 3000);
  ASSERT_GT(a.neighbor_builds(), 1u);
  test::expect_identical_states(a, b);
  // The two-thread run prefetched in some steps and not in others (its trials run both
  // ways: engine/prefetch_choice.h), and the bits are those of one thread all the same.
  EXPECT_TRUE(b.prefetch_choice().tuned());
  EXPECT_GT(b.prefetch_choice().steps_prefetched(), 0u);
  EXPECT_LT(b.prefetch_choice().steps_prefetched(), b.prefetch_choice().steps());
}

TEST(ContactHistory, survives_neighbour_rebuilds) {
  // A sphere pressed on another and sheared slowly keeps its shear spring when the list
  // is rebuilt (forced here by moving a third, far away sphere).
  const double r = 1e-3, kn = 1e5;
  SimulationSettings s = test::plain_linear_settings(kn);
  s.timestep = 1e-7;
  s.skin = 0.1 * r;
  s.contact.friction = 10.0;  // no slip
  Simulation sim(s);
  sim.add_particle({.position = Vec3(0, 0, 0), .radius = r, .density = 1e12});  // effectively fixed
  sim.add_particle({.position = Vec3(0, 0, 1.99 * r), .radius = r, .density = 1e12, .velocity = Vec3(1e-3, 0, 0)});
  sim.add_particle({.position = Vec3(1, 1, 1), .radius = r, .velocity = Vec3(100, 0, 0)});  // triggers rebuilds
  sim.step(2000);
  ASSERT_GT(sim.neighbor_builds(), 3u);
  const auto cs = sim.contacts();
  ASSERT_EQ(cs.size(), 1u);
  // Shear displacement 1e-3 m/s * t along x: Fs = ks * u (to first order, 1 %).
  const double u = 1e-3 * sim.time();
  const Vec3 n = cs[0].branch.normalized();
  const Vec3 fs = cs[0].force - cs[0].force.dot(n) * n;
  EXPECT_NEAR(fs.norm(), kn / 2 * u, 1e-3 * kn / 2 * u);  // 0.1 %
  EXPECT_LT(fs.x(), 0.0);  // it resists the motion of the upper sphere
}

namespace {

// Touching pairs by brute force over all pairs and the images around the box, with the
// Lees-Edwards offset the next step will use.
std::size_t touching_pairs_brute_force(const Simulation& sim) {
  const auto& x = sim.particles().position;
  const auto& r = sim.particles().radius;
  const PeriodicCell& c = sim.cell();
  const Vec3 l = c.length();
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      for (int iz = -1; iz <= 1; ++iz)
        for (int iy = -1; iy <= 1; ++iy)
          for (int ix = -3; ix <= 3; ++ix) {
            const Vec3 d = x[j] + Vec3(ix * l.x() + iz * c.shear_offset, iy * l.y(), iz * l.z()) - x[i];
            if (d.norm() < r[i] + r[j]) ++n;
          }
  return n;
}

// The same packing copied n x n x n (periodic_tiling): every copy moves as the original,
// in a box n times as high.
Simulation tiled(const Simulation& sim, int n) {
  PeriodicCell c = sim.cell();
  const Vec3 l = c.length();
  c.hi = c.lo + n * l;
  const Particles& p = sim.particles();
  std::vector<ParticleSpec> specs;
  for (std::size_t i = 0; i < p.size(); ++i)
    specs.push_back({.position = p.position[i], .radius = p.radius[i], .rolling_friction = p.rolling_friction[i]});
  Simulation out(sim.settings(), c);
  for (const ParticleSpec& s : periodic_tiling(specs, sim.cell().lo, l, n)) out.add_particle(s);
  return out;
}

}  // namespace

TEST(NeighborList, a_sheared_cell_finds_every_contact) {
  // Sheared fast (200 1/s: the top of the cell moves a skin in a few hundred steps), the
  // list is checked against brute force every 20 steps, across several rebuilds.
  Simulation sim = test::dense_periodic_packing(300, 0.6, 1);
  test::start_simple_shear(sim, 200.0);
  sim.step(1);
  const std::uint64_t builds0 = sim.neighbor_builds();
  const int checks = 150, every = 20;
  std::size_t checked = 0;
  for (int k = 0; k < checks; ++k) {
    sim.step(every - 1);
    const std::size_t expected = touching_pairs_brute_force(sim);
    sim.step(1);
    ASSERT_EQ(sim.contact_count(), expected) << "check " << k;
    checked += expected;
  }
  ASSERT_GT(checked, 100u * checks);
  EXPECT_GE(sim.neighbor_builds() - builds0, 4u);  // the criterion was exercised
}

TEST(NeighborList, two_threads_build_the_list_of_one) {
  // Past kThreadedBuildFrom particles the build counts and fills runs of particles on
  // each thread: the pairs, their order and the history carried over must be the one
  // thread's, at the first build and at a rebuild of a sheared cell with contacts.
  Simulation sim = test::dense_periodic_packing(1200, 0.6, 1);
  test::start_simple_shear(sim, 200.0);
  sim.step(200);
  ASSERT_GT(sim.contact_count(), 1000u);
  PairList lists[2];
  for (int t = 0; t < 2; ++t) {
    Particles p = sim.particles();
    PeriodicCell cell = sim.cell();
    NeighborList list;
    list.set_threads(t + 1);
    list.build(p, cell, {}, 2e-4);
    // The same particles moved a little: history is carried from the first list.
    for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += Vec3(1e-6 * std::sin(i), 0.0, 1e-6 * std::cos(i));
    for (std::size_t k = 0; k < list.pairs().size(); ++k)
      if (k % 3 == 0) list.pairs().history[k].shear_force = Vec3(1.0 + k, 0.0, 0.0);
    list.build(p, cell, {}, 2e-4);
    lists[t] = list.pairs();
  }
  ASSERT_GT(lists[0].size(), 2000u);
  EXPECT_EQ(lists[1].first, lists[0].first);
  EXPECT_EQ(lists[1].second, lists[0].second);
  EXPECT_EQ(lists[1].first_offset, lists[0].first_offset);
  ASSERT_EQ(lists[1].size(), lists[0].size());
  std::size_t carried = 0;
  for (std::size_t k = 0; k < lists[0].size(); ++k) {
    ASSERT_EQ(lists[1].image[k], lists[0].image[k]) << k;
    ASSERT_EQ(lists[1].history[k].shear_force, lists[0].history[k].shear_force) << k;
    ASSERT_EQ(lists[1].state[k], lists[0].state[k]) << k;
    carried += lists[0].history[k].shear_force.x() >= 1.0;
  }
  EXPECT_GT(carried, lists[0].size() / 4);  // the carry was exercised
}

// Two spheres closing on each other, checked against brute force on every step: a pair
// found apart is not screened again until the pairs' approach bound (contacts.h) has grown
// by its gap, and these tests fail if the bound grows by less than the pair really closes
// (checked: with half the closing of NeighborList::close_in, or without its shear term,
// the contact is found late or not at all).
void expect_contact_found_on_the_step_it_forms(Simulation& sim, int steps) {
  int first_touch = -1;
  for (int k = 0; k < steps; ++k) {
    const std::size_t expected = touching_pairs_brute_force(sim);
    if (expected > 0 && first_touch < 0) first_touch = k;
    sim.step(1);
    ASSERT_EQ(sim.contact_count(), expected) << "step " << k;
  }
  // The pair was apart for a long while first (so it went unscreened), then touched.
  EXPECT_GT(first_touch, steps / 4);
  EXPECT_LT(first_touch, steps - 10);
}

TEST(NeighborList, screening_finds_a_head_on_contact_on_the_step_it_forms) {
  // Gap 0.3 mm closed at 2 x 0.1 m/s: touches after 1500 steps of 1 us.
  const double r = 1e-3, side = 10e-3, v0 = 0.1;
  SimulationSettings s = test::plain_linear_settings(1e5);
  s.timestep = 1e-6;
  s.skin = 0.4e-3;
  Simulation sim(s, cube(side));
  sim.add_particle({.position = Vec3(5e-3 - r - 0.15e-3, 5e-3, 5e-3), .radius = r, .velocity = Vec3(v0, 0, 0)});
  sim.add_particle({.position = Vec3(5e-3 + r + 0.15e-3, 5e-3, 5e-3), .radius = r, .velocity = Vec3(-v0, 0, 0)});
  expect_contact_found_on_the_step_it_forms(sim, 1700);
  EXPECT_EQ(sim.neighbor_builds(), 1u);  // one list throughout: the screening did the work
}

TEST(NeighborList, screening_finds_a_contact_that_the_shear_alone_brings) {
  // Both spheres ride the affine field (no motion relative to it, so only the shear term
  // of the bound grows): the image of the bottom one, 1.9 r above the top one in z, slides
  // towards it in x at 1000 1/s x 1.9 r and touches once |dx| < 0.62 r.
  const double r = 1e-3, side = 10e-3, rate = 1000.0;
  SimulationSettings s = test::plain_linear_settings(1e5);
  s.timestep = 1e-7;
  s.skin = 0.4e-3;
  PeriodicCell c = cube(side);
  Simulation sim(s, c);
  const double z_top = side - 0.95 * r, z_bottom = 0.95 * r;
  // Image of the bottom one at x_bottom + offset (0): 0.62 r + 0.1 mm behind the top one.
  const double x_top = 5e-3, x_bottom = x_top - 0.62 * r - 0.1e-3;
  sim.add_particle({.position = Vec3(x_top, 5e-3, z_top), .radius = r});
  sim.add_particle({.position = Vec3(x_bottom, 5e-3, z_bottom), .radius = r});
  test::start_simple_shear(sim, rate);
  // Closing speed in x: rate * 1.9 r = 1.9 m/s, 0.1 mm in about 530 steps.
  expect_contact_found_on_the_step_it_forms(sim, 700);
}

TEST(NeighborList, rebuilds_of_a_sheared_cell_do_not_grow_with_its_height) {
  // Rebuilds follow the motion relative to the affine field (and the strain times the
  // largest cutoff), so the same local state in a box twice as high rebuilds as often. The
  // earlier test 2 max|dx| + |d offset| > skin rebuilt in proportion to the height (here 6
  // and 10 times; now 4 and 4).
  const Simulation base = test::dense_periodic_packing(300, 0.6, 1);
  std::uint64_t builds[2] = {0, 0};
  for (int n = 1; n <= 2; ++n) {
    Simulation sim = tiled(base, n);
    test::start_simple_shear(sim, 50.0);
    sim.step(1);
    const std::uint64_t b0 = sim.neighbor_builds();
    sim.step(3000);
    builds[n - 1] = sim.neighbor_builds() - b0;
  }
  EXPECT_GE(builds[0], 2u);
  EXPECT_LE(builds[1], builds[0] + 1) << "one box: " << builds[0];
}

// Crossing the sheared boundary changes a particle's lab velocity by the shear velocity:
// that kinetic energy is work of the boundary, and the ledger counts it so.
TEST(LeesEdwards, the_remap_across_the_sheared_boundary_is_boundary_work) {
  SimulationSettings s = test::plain_linear_settings(1e5);
  PeriodicCell c = cube(0.01);
  c.shear_rate = 50.0;
  Simulation sim(s, c);
  sim.add_particle({.position = Vec3(0.005, 0.005, 0.0099), .radius = 1e-3, .velocity = Vec3(0, 0, 1.0)});
  const EnergyReport e0 = sim.energy();
  sim.set_timestep(1e-6);
  sim.step(2000);  // crosses z = hi once (0.1 mm to go at 1 m/s, then on to 2 mm)
  const EnergyReport e1 = sim.energy();
  const double gained = e1.kinetic - e0.kinetic;
  // v_x picks up -shear_rate * Lz = -0.5 m/s: (1/2) m 0.25.
  const double m = sim.particles().mass[0];
  EXPECT_NEAR(sim.particles().velocity[0].x(), -0.5, 1e-12);
  EXPECT_NEAR(gained, 0.5 * m * 0.25, 1e-9 * m);
  EXPECT_NEAR(e1.ledger.boundary_work - e0.ledger.boundary_work, gained, 1e-12 * gained);
}

// A coordinate a rounding error below lo is at lo: it has not crossed the sheared boundary,
// so neither its x nor its velocity takes the boundary's shift.
TEST(LeesEdwards, a_particle_a_rounding_error_below_the_box_is_not_shifted) {
  PeriodicCell c = cube(0.01);
  c.shear_rate = 50.0;
  c.shear_offset = 0.002;
  Vec3 x(0.005, 0.005, -1e-20), v = Vec3::Zero();
  c.wrap(x, v);
  EXPECT_EQ(x, Vec3(0.005, 0.005, 0.0));
  EXPECT_EQ(v, Vec3::Zero());
  Vec3 y(0.005, 0.005, -1e-3), w = Vec3::Zero();  // a real crossing, for contrast
  c.wrap(y, w);
  EXPECT_NEAR(y.z(), 0.009, 1e-15);
  EXPECT_NEAR(y.x(), 0.005 + 0.002, 1e-15);
  EXPECT_NEAR(w.x(), 50.0 * 0.01, 1e-12);
}

// Local damping acts on a particle's motion about the sheared cell's affine flow
// v_x = shear_rate (z - z_mid), not on the flow itself: a particle carried with the flow,
// pushed along x, takes the whole push in its first step; damped against its lab
// velocity it would take (1 - alpha) of it.
TEST(LeesEdwards, local_damping_acts_on_the_motion_about_the_affine_flow) {
  const double rate = 50.0, side = 0.01, h = 0.003, g = 2.0, dt = 1e-6, alpha = 0.7;
  SimulationSettings s = test::plain_linear_settings(1e5);
  s.local_damping = alpha;
  s.gravity = Vec3(g, 0, 0);
  PeriodicCell c = cube(side);
  c.shear_rate = rate;
  Simulation sim(s, c);
  const double v_flow = rate * h;  // at h above the cell's middle
  sim.add_particle({.position = Vec3(0.005, 0.005, 0.5 * side + h), .radius = 1e-3, .velocity = Vec3(v_flow, 0, 0)});
  // The same lab velocity below the middle, where the flow goes the other way: it moves at
  // +2 v_flow about the flow, along the push, and is damped (1 - alpha).
  sim.add_particle({.position = Vec3(0.005, 0.005, 0.5 * side - h), .radius = 1e-3, .velocity = Vec3(v_flow, 0, 0)});
  sim.set_timestep(dt);
  sim.step(1);
  EXPECT_NEAR(sim.particles().velocity[0].x(), v_flow + g * dt, 1e-15);
  EXPECT_NEAR(sim.particles().velocity[1].x(), v_flow + (1 - alpha) * g * dt, 1e-15);
}
