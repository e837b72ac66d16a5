// The contact law as pure functions: normal, shear and rolling parts, mixing rules.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/contact/law.h"
#include "engine/contact/model.h"

using namespace shearlab::engine;

namespace {

contact::Params params() {
  contact::Params p;
  p.kn = 1e5;
  p.ks = 5e4;
  p.friction = 0.5;
  p.kr = 5e4 * 1e-6;  // ks R_bar^2 with R_bar = 1 mm
  p.rolling_limit_per_fn = 0.1 * 1e-3;
  return p;
}

contact::Kinematics kinematics(double overlap, const Vec3& vrel, const Vec3& spin) {
  contact::Kinematics k;
  k.normal = Vec3::UnitZ();
  k.overlap = overlap;
  k.relative_velocity = vrel;
  k.relative_spin = spin;
  k.dt = 1e-6;
  return k;
}

}  // namespace

TEST(ContactLaw, normal_force_is_kn_times_overlap_without_dashpot) {
  const contact::Outcome o = contact::evaluate(params(), kinematics(1e-6, Vec3::Zero(), Vec3::Zero()), {});
  EXPECT_DOUBLE_EQ(o.normal_force, 0.1);
  EXPECT_DOUBLE_EQ(o.force.z(), 0.1);
  EXPECT_FALSE(o.sliding);
}

TEST(ContactLaw, dashpot_never_pulls_when_no_tension_is_on) {
  contact::Params p = params();
  p.normal_damping = 10.0;
  // Separating fast: kn d = 0.1 N, dashpot -10 * 1 = -10 N.
  const contact::Outcome o = contact::evaluate(p, kinematics(1e-6, Vec3(0, 0, 1.0), Vec3::Zero()), {});
  EXPECT_EQ(o.normal_force, 0.0);
  p.no_tension = false;
  const contact::Outcome t = contact::evaluate(p, kinematics(1e-6, Vec3(0, 0, 1.0), Vec3::Zero()), {});
  EXPECT_DOUBLE_EQ(t.normal_force, 0.1 - 10.0);
  // Sliding under that pull: the limit is mu |Fn| and still opposes the motion.
  const contact::Outcome s = contact::evaluate(p, kinematics(1e-6, Vec3(100.0, 0, 1.0), Vec3::Zero()), {});
  EXPECT_TRUE(s.sliding);
  EXPECT_NEAR(s.force.x(), -0.5 * 9.9, 1e-12);
}

TEST(ContactLaw, shear_spring_opposes_tangential_motion_until_coulomb_limit) {
  const contact::Params p = params();
  // 1 mm/s tangential for one step: Fs = -ks * 1e-9 m.
  const contact::Outcome a = contact::evaluate(p, kinematics(1e-6, Vec3(1e-3, 0, 0), Vec3::Zero()), {});
  EXPECT_DOUBLE_EQ(a.force.x(), -5e4 * 1e-9);
  EXPECT_FALSE(a.sliding);
  // A large increment is capped at mu Fn = 0.05 N, along the trial direction.
  const contact::Outcome b = contact::evaluate(p, kinematics(1e-6, Vec3(10.0, 0, 0), Vec3::Zero()), {});
  EXPECT_TRUE(b.sliding);
  EXPECT_NEAR(b.force.x(), -0.05, 1e-15);
  EXPECT_GT(b.slip_dissipation, 0.0);
}

TEST(ContactLaw, stored_shear_force_is_turned_into_the_new_contact_plane_with_its_magnitude) {
  const Vec3 stored(0.01, 0, 0);
  const double angle = 1e-3;
  const Vec3 n(std::sin(angle), 0, std::cos(angle));
  const Vec3 t = contact::rotate_into_plane(stored, n);
  EXPECT_NEAR(t.dot(n), 0.0, 1e-18);
  EXPECT_NEAR(t.norm(), 0.01, 1e-14);  // relative 1e-12
}

TEST(ContactLaw, rolling_moment_resists_relative_rotation_up_to_mu_r_fn_rbar) {
  const contact::Params p = params();
  // omega1 - omega2 along +y (bending): M on body 1 along -y, kr * w * dt.
  const contact::Outcome a = contact::evaluate(p, kinematics(1e-6, Vec3::Zero(), Vec3(0, 1.0, 0)), {});
  EXPECT_DOUBLE_EQ(a.rolling_moment.y(), -p.kr * 1e-6);
  EXPECT_FALSE(a.rolling_slip);
  // Twisting (along the normal) is not resisted.
  const contact::Outcome t = contact::evaluate(p, kinematics(1e-6, Vec3::Zero(), Vec3(0, 0, 1e3)), {});
  EXPECT_EQ(t.rolling_moment.norm(), 0.0);
  // Capped at mu_r Fn R_bar = 0.1 * 0.1 N * 1 mm.
  const contact::Outcome c = contact::evaluate(p, kinematics(1e-6, Vec3::Zero(), Vec3(0, 1e6, 0)), {});
  EXPECT_TRUE(c.rolling_slip);
  EXPECT_NEAR(c.rolling_moment.norm(), 0.1 * 0.1 * 1e-3, 1e-18);
}

TEST(Mixing, mean_and_min_rules_and_walls_take_the_particles_mu_r) {
  EXPECT_DOUBLE_EQ(mix_rolling_friction(0.2, 0.4, RollingMixing::mean), 0.3);
  EXPECT_DOUBLE_EQ(mix_rolling_friction(0.2, 0.4, RollingMixing::min), 0.2);
  ContactModel m;
  m.rolling_mixing = RollingMixing::min;
  const contact::Params bb = ball_ball_params(m, 1e-3, 1e-3, 1, 1, 0.2, 0.4);
  EXPECT_DOUBLE_EQ(bb.rolling_limit_per_fn, 0.2 * 0.5e-3);  // R_bar = R/2
  EXPECT_DOUBLE_EQ(bb.kr, bb.ks * 0.5e-3 * 0.5e-3);
  const contact::Params bw = ball_wall_params(m, 1e-3, 1, 0.4, 1.0, -1.0);
  EXPECT_DOUBLE_EQ(bw.rolling_limit_per_fn, 0.4 * 1e-3);  // the particle's own, R_bar = R
  EXPECT_DOUBLE_EQ(bw.friction, 1.0);                      // the wall's friction
}

TEST(Mixing, deformability_rule_gives_the_pfc_stiffnesses) {
  ContactModel m;  // E* = 4e8, kratio = 2
  const contact::Params bb = ball_ball_params(m, 1e-3, 2e-3, 1, 1, 0, 0);
  EXPECT_DOUBLE_EQ(bb.kn, std::numbers::pi * 1e-6 * 4e8 / 3e-3);
  EXPECT_DOUBLE_EQ(bb.ks, bb.kn / 2);
  EXPECT_DOUBLE_EQ(ball_wall_params(m, 1e-3, 1, 0, 0.5, -1).kn, std::numbers::pi * 1e-3 * 4e8);
}

TEST(ContactLaw, a_large_turn_of_the_contact_plane_is_rescaled_exactly_and_flagged_for_the_batched_loop) {
  // 60 degrees in one step (tilt = sin^2 60 = 0.75 > 0.25): the second-order rescale
  // would be 25 % off; the exact one keeps the magnitude.
  const Vec3 stored(0.01, 0, 0);
  const double angle = std::numbers::pi / 3.0;
  const Vec3 n(std::sin(angle), 0, std::cos(angle));
  bool large = false;
  const Vec3 exact = contact::rotate_into_plane<true>(stored, n, large);
  EXPECT_TRUE(large);
  EXPECT_NEAR(exact.dot(n), 0.0, 1e-17);
  EXPECT_NEAR(exact.norm(), 0.01, 1e-15);
  // The fast variant says it needs redoing; a small turn does not.
  contact::rotate_into_plane<false>(stored, n, large);
  EXPECT_TRUE(large);
  contact::rotate_into_plane<false>(stored, Vec3(std::sin(1e-3), 0, std::cos(1e-3)), large);
  EXPECT_FALSE(large);
}
