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

namespace {

// A sphere falls (no gravity) onto a wall at z = 0 with velocity v (v.z < 0), optional spin.
struct WallImpact {
  Vec3 velocity_after = Vec3::Zero();
  Vec3 spin_after = Vec3::Zero();
  double contact_time = 0.0;
  double max_overlap = 0.0;
  double max_force = 0.0;
  bool slid = false;
  int sliding_steps = 0;
};

WallImpact wall_impact(SimulationSettings s, double r, double rho, const Vec3& v, double dt, double wall_mu) {
  s.timestep = dt;
  Simulation sim(s);
  sim.add_particle({.position = Vec3(0, 0, r * 1.001), .radius = r, .density = rho, .velocity = v});
  Wall w;
  w.normal = Vec3::UnitZ();
  w.friction = wall_mu;
  sim.add_wall(w);
  WallImpact out;
  bool started = false;
  double t0 = 0.0;
  for (int k = 0; k < 10000000; ++k) {
    sim.step();
    const bool touching = sim.wall_load(0).contacts > 0;
    if (touching && !started) {
      started = true;
      t0 = sim.time() - dt;
    }
    if (!started) continue;
    if (touching) {
      out.max_overlap = std::max(out.max_overlap, r - sim.particles().position[0].z());
      out.max_force = std::max(out.max_force, -sim.wall_load(0).force.z());  // the wall is pushed down
      const auto c = sim.contacts();
      if (!c.empty() && c[0].sliding) {
        out.slid = true;
        ++out.sliding_steps;
      }
    } else {
      out.contact_time = sim.time() - dt - t0;
      out.velocity_after = sim.particles().velocity[0];
      out.spin_after = sim.particles().angular_velocity[0];
      break;
    }
  }
  return out;
}

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

}  // namespace

TEST(NormalImpact, ball_wall_contact_time_overlap_and_peak_force_match_linear_spring) {
  const double r = 1e-3, rho = 2650, v0 = 0.1, kn = 1e5;
  const double m = sphere_mass(r, rho);
  const double tc = std::numbers::pi * std::sqrt(m / kn);
  const WallImpact w = wall_impact(impact_settings(kn, kn / 2, 0.5), r, rho, Vec3(0, 0, -v0), tc / 2000, 0.5);
  const double dmax = v0 * std::sqrt(m / kn);
  // Tolerance 0.5 % (issue 3).
  EXPECT_NEAR(w.contact_time, tc, 0.005 * tc);
  EXPECT_NEAR(w.max_overlap, dmax, 0.005 * dmax);
  EXPECT_NEAR(w.max_force, kn * dmax, 0.005 * kn * dmax);
  EXPECT_NEAR(w.velocity_after.z(), v0, 0.005 * v0);
}

TEST(NormalImpact, deformability_rule_gives_pi_R_Estar_against_a_wall) {
  // kn = pi R E* for ball-wall (physics.md section 1): the contact time tells kn.
  const double r = 1e-3, rho = 2650, v0 = 0.05;
  SimulationSettings s = impact_settings(1, 1, 0.5);
  s.contact.stiffness_rule = StiffnessRule::deformability;
  s.contact.e_star = 4e8;
  s.contact.kratio = 2;
  const double kn = std::numbers::pi * r * 4e8;
  const double m = sphere_mass(r, rho);
  const double tc = std::numbers::pi * std::sqrt(m / kn);
  const WallImpact w = wall_impact(s, r, rho, Vec3(0, 0, -v0), tc / 2000, 0.5);
  EXPECT_NEAR(w.contact_time, tc, 0.005 * tc);
}

TEST(Restitution, normal_dashpot_gives_analytic_coefficient_ball_ball_and_ball_wall) {
  const double r = 1e-3, rho = 2650, v0 = 0.1, kn = 1e5;
  for (double beta : {0.05, 0.2, 0.5}) {
    SimulationSettings s = impact_settings(kn, kn / 2, 0.5);
    s.contact.normal_damping_ratio = beta;
    s.contact.no_tension = false;  // the classical linear spring-dashpot solution
    const double e = std::exp(-beta * std::numbers::pi / std::sqrt(1 - beta * beta));
    const double m = sphere_mass(r, rho);
    const double tc = std::numbers::pi * std::sqrt(m / 2 / kn);
    const ImpactTrace b = ball_ball_impact(s, r, rho, v0, tc / 2000);
    EXPECT_NEAR(b.rebound_speed / v0, e, 0.01 * e) << "ball-ball, beta " << beta;  // 1 %
    const WallImpact w = wall_impact(s, r, rho, Vec3(0, 0, -v0), tc / 2000, 0.5);
    EXPECT_NEAR(w.velocity_after.z() / v0, e, 0.01 * e) << "ball-wall, beta " << beta;
  }
}

TEST(ObliqueImpact, gross_sliding_follows_coulomb_impulse_theory) {
  // Chung & Ooi test 6 in spirit: at a steep incidence the contact slides throughout, so
  // the tangential impulse is mu times the normal one: v_t' = v_t - mu (1+e) v_n,
  // omega' = 5 mu (1+e) v_n / (2 R) (solid sphere, e = 1 without dashpot).
  const double r = 1e-3, rho = 2650, kn = 1e5, mu = 0.3, vn = 0.05;
  const double m = sphere_mass(r, rho);
  const double tc = std::numbers::pi * std::sqrt(m / kn);
  const double vt = 10 * vn;  // vt/vn = 10 > 7/2 mu (1+e) = 2.1: gross sliding
  const WallImpact w = wall_impact(impact_settings(kn, kn / 2, mu), r, rho, Vec3(vt, 0, -vn), tc / 2000, mu);
  const double vt_expected = vt - mu * 2 * vn;
  const double spin_expected = 5 * mu * 2 * vn / (2 * r);  // about +y for motion along +x
  EXPECT_TRUE(w.slid);
  EXPECT_NEAR(w.velocity_after.x(), vt_expected, 0.005 * vt_expected);         // 0.5 %
  EXPECT_NEAR(w.spin_after.y(), spin_expected, 0.005 * spin_expected);        // 0.5 %
  EXPECT_NEAR(w.velocity_after.z(), vn, 0.005 * vn);
}

TEST(ObliqueImpact, sticking_contact_conserves_angular_momentum_and_reverses_contact_velocity) {
  // At a shallow incidence with kt/kn = 2/7 the tangential and normal oscillations have the
  // same period (Maw et al. 1976): the contact point's tangential velocity is reversed
  // exactly, and the angular momentum about the contact point is conserved (no friction
  // impulse limit is reached).
  const double r = 1e-3, rho = 2650, kn = 1e5, mu = 0.5, vn = 0.05;
  const double m = sphere_mass(r, rho);
  const double tc = std::numbers::pi * std::sqrt(m / kn);
  const double vt = 0.2 * vn;
  const WallImpact w =
      wall_impact(impact_settings(kn, 2.0 / 7.0 * kn, mu), r, rho, Vec3(vt, 0, -vn), tc / 4000, mu);
  // Only the first step of the contact may slip: the overlap found there is a fraction of
  // vn dt while the shear increment is a full vt dt (discrete detection, as in any DEM code).
  EXPECT_LE(w.sliding_steps, 1);
  const double inertia = 0.4 * m * r * r;
  // L about the contact point, which lies below the centre: L_y = I w_y + m r v_x.
  const double l0 = m * r * vt;
  const double l1 = inertia * w.spin_after.y() + m * r * w.velocity_after.x();
  EXPECT_NEAR(l1, l0, 0.01 * std::abs(l0));  // 1 %
  const double vc_after = w.velocity_after.x() - r * w.spin_after.y();
  EXPECT_NEAR(vc_after, -vt, 0.02 * vt);  // 2 %: the lever arm shrinks with the overlap
}

TEST(NormalImpact, sphere_hitting_the_edge_of_a_finite_wall_rebounds_along_the_line_to_the_edge) {
  // A plate z = 0 ending at x = 5 R; the sphere comes at 45 degrees straight at that edge,
  // from beyond it (its centre never projects onto the plate). Head-on against a line:
  // contact time pi sqrt(m / kn) and rebound along the same line, within 0.5 %.
  const double r = 1e-3, rho = 2650, v0 = 0.1, kn = 1e5;
  const double m = sphere_mass(r, rho);
  const double tc = std::numbers::pi * std::sqrt(m / kn);
  SimulationSettings s = impact_settings(kn, kn / 2, 0.5);
  s.timestep = tc / 2000;
  Simulation sim(s);
  const Vec3 dir = Vec3(1, 0, 1).normalized();
  const Vec3 edge(5 * r, 0, 0);
  sim.add_particle({.position = edge + 1.01 * r * dir, .radius = r, .density = rho, .velocity = -v0 * dir});
  Wall w;
  w.normal = Vec3::UnitZ();
  w.half_u = 5 * r;
  sim.add_wall(w);
  bool started = false;
  double t0 = 0.0, contact_time = 0.0;
  for (int k = 0; k < 100000 && contact_time == 0.0; ++k) {
    sim.step();
    const bool touching = sim.wall_load(0).contacts > 0;
    if (touching && !started) {
      started = true;
      t0 = sim.time() - s.timestep;
    }
    if (started && !touching) contact_time = sim.time() - s.timestep - t0;
  }
  ASSERT_TRUE(started) << "the edge was never touched";
  EXPECT_NEAR(contact_time, tc, 0.005 * tc);
  const Vec3 v = sim.particles().velocity[0];
  EXPECT_NEAR(v.norm(), v0, 0.005 * v0);
  EXPECT_NEAR(v.normalized().dot(dir), 1.0, 1e-6);
}

TEST(FiniteWall, a_sphere_coming_up_from_level_with_the_plane_beside_an_edge_touches_it_at_once) {
  // A plate z = 0 ending at x = 5 R; the sphere's centre is 0.5 R beyond the edge and
  // 0.05 R behind the plane, rising at v. One-sided walls take the sphere once its centre
  // is in front (t = 0.05 R / v), and it is then 0.5 R from the edge: it touches at once.
  // (Wall candidates were taken from centres in front only, so the list missed it until
  // the next build, at half a skin of travel: 4 times later.)
  const double r = 1e-3, rho = 2650, v = 0.01, kn = 1e5;
  SimulationSettings s = impact_settings(kn, kn / 2, 0.5);
  s.timestep = 1e-6;
  Simulation sim(s);
  sim.add_particle({.position = Vec3(5.5 * r, 0, -0.05 * r), .radius = r, .density = rho,
                    .velocity = Vec3(0, 0, v)});
  Wall w;
  w.normal = Vec3::UnitZ();
  w.half_u = 5 * r;
  sim.add_wall(w);
  const double t_front = 0.05 * r / v;
  double t_touch = 0;
  while (t_touch == 0 && sim.time() < 5 * t_front) {
    sim.step();
    if (sim.wall_load(0).contacts > 0) t_touch = sim.time();
  }
  ASSERT_GT(t_touch, 0) << "the edge was never touched";
  EXPECT_NEAR(t_touch, t_front, 2 * s.timestep);
}

TEST(Timestep, a_given_timestep_holds_through_later_changes_of_sizes_walls_and_model) {
  SimulationSettings s = impact_settings(1e5, 5e4, 0.5);
  Simulation sim(s);
  sim.add_particle({.position = Vec3(0, 0, 0.01), .radius = 1e-3, .density = 2650});
  const double given = sim.timestep() / 10;
  sim.set_timestep(given);
  sim.set_contact_model(s.contact);
  sim.add_particle({.position = Vec3(0, 0, 0.02), .radius = 2e-3, .density = 2650});
  sim.set_radius(0, 0.5e-3);
  sim.add_wall(Wall{});
  EXPECT_EQ(sim.timestep(), given);
}
