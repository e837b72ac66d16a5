#include "analysis/micromechanics.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace shearlab::analysis {

namespace {
bool is_particle(std::int64_t i, size_t n) { return i >= 0 && static_cast<size_t>(i) < n; }
}  // namespace

ForceNetwork contact_force_network(const Snapshot& s) {
  ForceNetwork net;
  for (size_t c = 0; c < s.n_contacts; ++c) {
    const auto i = s.pair[2 * c], j = s.pair[2 * c + 1];
    if (!is_particle(i, s.n_particles) || !is_particle(j, s.n_particles)) continue;
    const double* pi = &s.position[3 * static_cast<size_t>(i)];
    const double* pj = &s.position[3 * static_cast<size_t>(j)];
    // y is periodic and x, z are bounded by walls, so the x-z projection of the two
    // centres is the contact's true in-plane segment.
    net.x1_mm.push_back(1e3 * pi[0]);
    net.z1_mm.push_back(1e3 * pi[2]);
    net.x2_mm.push_back(1e3 * pj[0]);
    net.z2_mm.push_back(1e3 * pj[2]);
    const double* f = s.force.empty() ? nullptr : &s.force[3 * c];
    net.force_N.push_back(f ? std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) : 0.0);
  }
  return net;
}

RotationField rotation_field(const Snapshot& s) {
  RotationField field;
  for (size_t i = 0; i < s.n_particles; ++i) {
    field.x_mm.push_back(1e3 * s.position[3 * i]);
    field.z_mm.push_back(1e3 * s.position[3 * i + 2]);
    field.radius_mm.push_back(1e3 * s.radius[i]);
    field.rotation_deg.push_back(
        s.rotation.empty() ? 0.0 : s.rotation[3 * i + 1] * 180.0 / std::numbers::pi);
  }
  return field;
}

double coordination_number(const Snapshot& s) {
  if (s.n_particles == 0) return std::numeric_limits<double>::quiet_NaN();
  size_t pp = 0;
  for (size_t c = 0; c < s.n_contacts; ++c)
    pp +=
        is_particle(s.pair[2 * c], s.n_particles) && is_particle(s.pair[2 * c + 1], s.n_particles);
  return 2.0 * static_cast<double>(pp) / static_cast<double>(s.n_particles);
}

double sliding_fraction(const Snapshot& s) {
  if (s.sliding.empty()) return std::numeric_limits<double>::quiet_NaN();
  double n = 0;
  for (double v : s.sliding) n += v != 0.0;
  return n / static_cast<double>(s.sliding.size());
}

std::vector<size_t> pick_snapshots(std::span<const SnapshotInfo> snapshots,
                                   std::span<const double> targets, bool by_cycle) {
  std::vector<size_t> picked;
  std::vector<bool> used(snapshots.size(), false);
  for (double t : targets) {
    size_t best = snapshots.size();
    double dist = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < snapshots.size(); ++k) {
      const double v = by_cycle ? snapshots[k].cycle : std::abs(snapshots[k].gamma);
      if (!used[k] && std::abs(v - t) < dist) dist = std::abs(v - t), best = k;
    }
    if (best == snapshots.size()) break;
    used[best] = true;
    picked.push_back(best);
  }
  return picked;
}

}  // namespace shearlab::analysis
