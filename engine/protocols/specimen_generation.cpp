#include "engine/protocols/specimen_generation.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "engine/apparatus/random.h"

namespace shearlab::engine {

std::vector<Vec3> place_without_overlap(const std::vector<double>& radii, const Vec3& lo,
                                        const Vec3& hi, bool periodic_x, bool periodic_y,
                                        bool periodic_z, std::uint64_t seed) {
  SeededRandom random(seed ^ 0x9E0A11CEull);
  const double rmax = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
  const Vec3 size = hi - lo;
  const std::array<bool, 3> periodic{periodic_x, periodic_y, periodic_z};
  // A grid of cells of side >= 2 rmax: a sphere can only overlap spheres in its 27 neighbours.
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(size[a] / (2.0 * rmax)));
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  std::vector<Vec3> out;
  out.reserve(radii.size());
  auto cell_of = [&](const Vec3& x, int a) {
    return std::clamp(static_cast<int>((x[a] - lo[a]) / size[a] * n[a]), 0, n[a] - 1);
  };
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double r = radii[i];
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) {
        const double margin = periodic[a] ? 0.0 : r;
        x[a] = random.uniform(lo[a] + margin, hi[a] - margin);
      }
      bool free = true;
      const int cx = cell_of(x, 0), cy = cell_of(x, 1), cz = cell_of(x, 2);
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            std::array<int, 3> c{cx + dx, cy + dy, cz + dz};
            bool skip = false;
            for (int a = 0; a < 3; ++a) {
              if (c[a] < 0 || c[a] >= n[a]) {
                if (!periodic[a]) skip = true;
                c[a] = (c[a] + n[a]) % n[a];
              }
            }
            if (skip) continue;
            // With fewer than 3 cells along a periodic axis the same cell comes up twice: harmless.
            for (std::uint32_t j :
                 cells[(static_cast<std::size_t>(c[2]) * n[1] + c[1]) * n[0] + c[0]]) {
              Vec3 d = out[j] - x;
              for (int a = 0; a < 3; ++a)
                if (periodic[a]) d[a] -= size[a] * std::round(d[a] / size[a]);
              if (d.squaredNorm() < (r + radii[j]) * (r + radii[j])) {
                free = false;
                break;
              }
            }
          }
      if (free) {
        cells[(static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx].push_back(
            static_cast<std::uint32_t>(i));
        out.push_back(x);
        placed = true;
      }
    }
    if (!placed)
      throw RuntimeError("specimen generation: no room for particle " + std::to_string(i) +
                         " at the initial radius factor; lower it");
  }
  return out;
}

GrowthResponse growth_response(const Simulation& sim, double volume) {
  const Particles& p = sim.particles();
  const double e_star = sim.settings().contact.e_star;
  double trace = 0, stiffness = 0;
  sim.for_each_contact([&](const ContactRecord& c) {
    trace += c.force.dot(c.branch);
    const double l2 = c.branch.squaredNorm();
    const double kn =
        c.with_wall ? normal_stiffness_ball_wall(e_star, p.radius[c.first])
                    : normal_stiffness_ball_ball(e_star, p.radius[c.first], p.radius[c.second]);
    stiffness += kn * l2;
  });
  return {trace / (3.0 * volume), stiffness / (3.0 * volume)};
}

double unbalanced_force_ratio(const Simulation& sim) {
  const Particles& p = sim.particles();
  double contact_sum = 0;
  std::size_t contacts = 0;
  sim.for_each_contact([&](const ContactRecord& c) {
    contact_sum += c.force.norm();
    ++contacts;
  });
  if (contacts == 0 || contact_sum == 0) return 0.0;
  double unbalanced = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.attached(i)) unbalanced += p.force[i].norm();  // an attached one is held by its wall
  return (unbalanced / static_cast<double>(p.size() - sim.attached_particles().size())) /
         (contact_sum / static_cast<double>(contacts));
}

double next_generation_target(double e0, double aimed, double reached, double aimed_before,
                              double reached_before, int passes_done) {
  double slope = 1.0;
  if (passes_done >= 2 && aimed != aimed_before)
    slope = std::clamp((reached - reached_before) / (aimed - aimed_before), 0.3, 1.5);
  return aimed + (e0 - reached) / slope;
}

}  // namespace shearlab::engine
