// Normal and oblique impacts against the analytic linear-spring answers (physics.md section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.h"

using namespace shearlab::engine;

namespace {

SimulationSettings impact_settings(double kn, double ks, double mu) {
  SimulationSettings s;
  s.contact.stiffness_rule = StiffnessRule::given;
  s.contact.kn = kn;
  s.contact.ks = ks;
  s.contact.friction = mu;
  s.contact.rolling_resistance = false;
  s.local_damping = 0.0;
  return s;
}

struct ImpactTrace {
  double contact_time = 0.0;
  double max_overlap = 0.0;
  double max_force = 0.0;
  double rebound_speed = 0.0;
};

// Two equal spheres approach head-on along x at +-v0; steps until they separate.
ImpactTrace ball_ball_impact(SimulationSettings s, double r, double rho, double v0, double dt) {
  s.timestep = dt;
  Simulation sim(s);
  const double gap = 0.01 * r;
  sim.add_particle({.position = Vec3(-r - gap, 0, 0), .radius = r, .density = rho, .velocity = Vec3(v0, 0, 0)});
  sim.add_particle({.position = Vec3(r + gap, 0, 0), .radius = r, .density = rho, .velocity = Vec3(-v0, 0, 0)});
  ImpactTrace t;
  bool started = false;
  double t_start = 0.0;
  for (int k = 0; k < 10000000; ++k) {
    sim.step();
    const double overlap = 2 * r - (sim.particles().position[1] - sim.particles().position[0]).norm();
    const bool touching = sim.contact_count() > 0;
    if (touching && !started) {
      started = true;
      t_start = sim.time() - dt;  // forces act from the step that found the overlap
    }
    if (started) {
      t.max_overlap = std::max(t.max_overlap, overlap);
      t.max_force = std::max(t.max_force, sim.particles().force[1].norm());
      if (!touching) {
        t.contact_time = sim.time() - dt - t_start;
        t.rebound_speed = sim.particles().velocity[1].x();
        break;
      }
    }
  }
  return t;
}

}  // namespace

TEST(NormalImpact, ball_ball_contact_time_overlap_and_peak_force_match_linear_spring) {
  const double r = 1e-3, rho = 2650, v0 = 0.1, kn = 1e5;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double meff = m / 2;
  const double tc = std::numbers::pi * std::sqrt(meff / kn);
  const ImpactTrace t = ball_ball_impact(impact_settings(kn, kn / 2, 0.5), r, rho, v0, tc / 2000);
  const double vrel = 2 * v0;
  const double dmax = vrel * std::sqrt(meff / kn);
  // Tolerance 0.5 % (issue 3); the time resolution is tc / 2000.
  EXPECT_NEAR(t.contact_time, tc, 0.005 * tc);
  EXPECT_NEAR(t.max_overlap, dmax, 0.005 * dmax);
  EXPECT_NEAR(t.max_force, kn * dmax, 0.005 * kn * dmax);
  EXPECT_NEAR(t.rebound_speed, v0, 0.005 * v0);  // elastic: e = 1
}
