// A sphere on a plane: sliding to rolling, rolling resistance (physics.md section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.h"

using namespace shearlab::engine;

namespace {

constexpr double kR = 1e-3, kRho = 2650, kKn = 1e5, kG = 9.81;

double mass() { return kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR; }

// A sphere resting on a horizontal wall at its equilibrium overlap under gravity g.
Simulation sphere_on_plane(double mu, double mu_r, const Vec3& g, const Vec3& v0, const Vec3& w0, double alpha = 0.0) {
  SimulationSettings s;
  s.contact.stiffness_rule = StiffnessRule::given;
  s.contact.kn = kKn;
  s.contact.ks = kKn / 2;
  s.contact.friction = mu;
  s.contact.rolling_resistance = mu_r > 0.0;
  s.local_damping = alpha;
  s.gravity = g;
  s.timestep = 0.02 * std::sqrt(mass() / kKn);
  Simulation sim(s);
  const double overlap = mass() * -g.z() / kKn;
  sim.add_particle({.position = Vec3(0, 0, kR - overlap), .radius = kR, .density = kRho, .rolling_friction = mu_r,
                    .velocity = v0, .angular_velocity = w0});
  Wall w;
  w.normal = Vec3::UnitZ();
  w.friction = mu;
  sim.add_wall(w);
  return sim;
}

}  // namespace

TEST(SlidingToRolling, rolling_starts_at_two_v0_over_seven_mu_g_with_five_sevenths_v0) {
  const double mu = 0.3, v0 = 0.05;
  Simulation sim = sphere_on_plane(mu, 0.0, Vec3(0, 0, -kG), Vec3(v0, 0, 0), Vec3::Zero());
  const double t_roll = 2 * v0 / (7 * mu * kG);
  double t_stick = -1, v_stick = 0;
  while (sim.time() < 2 * t_roll) {
    sim.step();
    const auto c = sim.contacts();
    ASSERT_EQ(c.size(), 1u);
    if (!c[0].sliding && t_stick < 0) {
      t_stick = sim.time();
      v_stick = sim.particles().velocity[0].x();
    }
  }
  // Tolerance 1 % (issue 3).
  EXPECT_NEAR(t_stick, t_roll, 0.01 * t_roll);
  EXPECT_NEAR(v_stick, 5 * v0 / 7, 0.01 * 5 * v0 / 7);
  // And it keeps rolling without slip at that speed.
  EXPECT_NEAR(sim.particles().velocity[0].x(), 5 * v0 / 7, 0.01 * 5 * v0 / 7);
  EXPECT_NEAR(sim.particles().angular_velocity[0].y() * kR, 5 * v0 / 7, 0.01 * 5 * v0 / 7);
}

TEST(RollingResistance, sphere_rolls_to_rest_at_analytic_distance) {
  const double mu = 0.5, mu_r = 0.05, v0 = 0.02;
  Simulation sim = sphere_on_plane(mu, mu_r, Vec3(0, 0, -kG), Vec3(v0, 0, 0), Vec3(0, v0 / kR, 0));
  const double s_expected = 7 * v0 * v0 / (10 * mu_r * kG);
  const double t_expected = v0 / (5.0 / 7.0 * mu_r * kG);
  while (sim.particles().velocity[0].x() > 0 && sim.time() < 2 * t_expected) sim.step();
  const double s = sim.particles().position[0].x();
  // Tolerance 2 % (issue 3).
  EXPECT_NEAR(s, s_expected, 0.02 * s_expected);
  EXPECT_NEAR(sim.time(), t_expected, 0.02 * t_expected);
}

TEST(RollingResistance, sphere_on_incline_stays_at_rest_below_mu_r_and_rolls_above) {
  const double mu = 0.5, mu_r = 0.1;
  // Below the limit: local damping lets the rolling spring take the static load.
  {
    const double theta = std::atan(0.8 * mu_r);
    Simulation sim = sphere_on_plane(mu, mu_r, kG * Vec3(std::sin(theta), 0, -std::cos(theta)), Vec3::Zero(),
                                     Vec3::Zero(), 0.7);
    sim.step(static_cast<std::uint64_t>(0.1 / sim.timestep()));
    const double moved = sim.particles().position[0].x();
    EXPECT_LT(std::abs(moved), 1e-3 * kR) << "moved " << moved;
    EXPECT_LT(std::abs(sim.particles().velocity[0].x()), 1e-6);
    EXPECT_FALSE(sim.contacts()[0].rolling_slip);
  }
  // Above: it rolls down at a = 5/7 g (sin - mu_r cos) (2 %).
  {
    const double theta = std::atan(1.2 * mu_r);
    Simulation sim = sphere_on_plane(mu, mu_r, kG * Vec3(std::sin(theta), 0, -std::cos(theta)), Vec3::Zero(),
                                     Vec3::Zero(), 0.0);
    const double t = 0.05;
    sim.step(static_cast<std::uint64_t>(t / sim.timestep()));
    const double a = 5.0 / 7.0 * kG * (std::sin(theta) - mu_r * std::cos(theta));
    const double s = sim.particles().position[0].x();
    EXPECT_NEAR(s, 0.5 * a * sim.time() * sim.time(), 0.02 * 0.5 * a * sim.time() * sim.time());
    EXPECT_TRUE(sim.contacts()[0].rolling_slip);
  }
}
