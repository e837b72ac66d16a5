#include "engine/packing.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "core/errors.h"
#include "engine/simulation.h"

namespace shearlab::engine {

std::vector<ParticleSpec> random_periodic_gas(std::size_t n, double d_min, double d_max, double solid_fraction,
                                              double density, std::uint64_t seed, double& side) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<double> radius(n);
  double volume = 0.0;
  for (auto& r : radius) {
    r = 0.5 * (d_min + (d_max - d_min) * u01(rng));
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  // Largest first: sequential addition then reaches higher solid fractions.
  std::sort(radius.begin(), radius.end(), std::greater<>());
  side = std::cbrt(volume / solid_fraction);
  // A coarse grid of cell size d_max makes the overlap check local.
  const int nc = std::max(1, static_cast<int>(side / d_max));
  const double cs = side / nc;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nc) * nc * nc);
  std::vector<ParticleSpec> out;
  out.reserve(n);
  auto cell_of = [&](double x) { return std::min(nc - 1, static_cast<int>(x / cs)); };
  for (std::size_t i = 0; i < n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < 1000000 && !placed; ++attempt) {
      const Vec3 x(side * u01(rng), side * u01(rng), side * u01(rng));
      bool free = true;
      const int cx = cell_of(x.x()), cy = cell_of(x.y()), cz = cell_of(x.z());
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int gx = (cx + dx + nc) % nc, gy = (cy + dy + nc) % nc, gz = (cz + dz + nc) % nc;
            for (std::uint32_t j : grid[(static_cast<std::size_t>(gz) * nc + gy) * nc + gx]) {
              Vec3 d = out[j].position - x;
              for (int a = 0; a < 3; ++a) d[a] -= side * std::round(d[a] / side);
              const double rs = out[j].radius + radius[i];
              if (d.squaredNorm() < rs * rs) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      ParticleSpec s;
      s.position = x;
      s.radius = radius[i];
      s.density = density;
      s.id = static_cast<std::int64_t>(i + 1);
      grid[(static_cast<std::size_t>(cz) * nc + cy) * nc + cx].push_back(static_cast<std::uint32_t>(out.size()));
      out.push_back(s);
      placed = true;
    }
    if (!placed) throw RuntimeError("random_periodic_gas: could not place sphere " + std::to_string(i) +
                                    " at solid fraction " + std::to_string(solid_fraction));
  }
  return out;
}

double solid_fraction(const Simulation& sim) {
  double v = 0.0;
  for (double r : sim.particles().radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v / sim.cell().volume();
}

std::uint64_t compress_periodic(Simulation& sim, double target, std::uint64_t settle_steps,
                                double strain_per_step) {
  std::uint64_t steps = 0;
  const double factor = 1.0 - strain_per_step;
  while (solid_fraction(sim) < target * (1.0 - 1e-9)) {
    const double need = std::cbrt(solid_fraction(sim) / target);
    const double f = std::max(factor, need);
    for (int a = 0; a < 3; ++a) sim.scale_box(a, f);
    sim.step(1);
    ++steps;
  }
  sim.step(settle_steps);
  steps += settle_steps;
  for (std::size_t i = 0; i < sim.particle_count(); ++i) {
    sim.set_velocity(i, Vec3::Zero());
    sim.set_angular_velocity(i, Vec3::Zero());
  }
  return steps;
}

std::vector<ParticleSpec> periodic_tiling(const std::vector<ParticleSpec>& specs, const Vec3& lo, const Vec3& length,
                                          int n) {
  std::vector<ParticleSpec> out;
  out.reserve(specs.size() * static_cast<std::size_t>(n * n * n));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c)
        for (ParticleSpec s : specs) {
          for (int k = 0; k < 3; ++k)
            s.position[k] -= length[k] * std::floor((s.position[k] - lo[k]) / length[k]);
          s.position += Vec3(a * length.x(), b * length.y(), c * length.z());
          out.push_back(s);
        }
  return out;
}

}  // namespace shearlab::engine
