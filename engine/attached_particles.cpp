#include "engine/attached_particles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace shearlab::engine {

void prescribe_attached_velocities(Particles& p, const std::vector<std::uint32_t>& attached,
                                   const std::vector<Wall>& walls) {
  for (const std::uint32_t i : attached) {
    const Wall& w = walls[static_cast<std::size_t>(p.driver_wall[i])];
    p.velocity[i] = w.velocity_at(p.position[i]);
    p.angular_velocity[i] = w.angular_velocity;
  }
}

double load_walls_from_attached(const Particles& p, const std::vector<std::uint32_t>& attached,
                                const std::vector<Wall>& walls, const PairList& pairs,
                                std::vector<WallLoad>& loads, double dt) {
  double work = 0.0;
  for (const std::uint32_t i : attached) {
    const std::size_t w = static_cast<std::size_t>(p.driver_wall[i]);
    WallLoad& load = loads[w];
    load.force += p.force[i];
    load.torque += (p.position[i] - walls[w].hinge).cross(p.force[i]) + p.torque[i];
    work -= (p.force[i].dot(p.velocity[i]) + p.torque[i].dot(p.angular_velocity[i])) * dt;
  }
  // Contacts: one pass over the touching pairs (serial; a glued layer is a few hundred
  // grains, the pass reads two indices and a byte per listed pair).
  const std::vector<std::int32_t>& driver = p.driver_wall;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(pairs.state[k] & kTouching)) continue;
    const std::int32_t a = driver[pairs.first[k]], b = driver[pairs.second[k]];
    if (a == b) continue;  // both free, or both in the same wall
    if (a >= 0) ++loads[static_cast<std::size_t>(a)].contacts;
    if (b >= 0) ++loads[static_cast<std::size_t>(b)].contacts;
  }
  return work;
}

CarriedMotion carry_attached_particles(Particles& p, const std::vector<std::uint32_t>& attached,
                                       const std::vector<Wall>& walls, double dt,
                                       const HugePageVector<Vec3>& reference, double step_shear, double z0) {
  double max_d2 = 0.0, max_e2 = 0.0;
  for (const std::uint32_t i : attached) {
    const Vec3 x0 = p.position[i];
    const Wall& w = walls[static_cast<std::size_t>(p.driver_wall[i])];
    const double rate = w.angular_velocity.norm();
    if (rate == 0.0) {
      p.position[i] += dt * w.velocity;
    } else {
      const Eigen::AngleAxisd rot(rate * dt, w.angular_velocity / rate);
      p.position[i] =
          w.hinge + dt * w.velocity + rot.toRotationMatrix() * (p.position[i] - w.hinge);
    }
    p.rotation[i] += dt * w.angular_velocity;
    if (!reference.empty()) max_d2 = std::max(max_d2, (p.position[i] - reference[i]).squaredNorm());
    Vec3 e = p.position[i] - x0;
    e.x() -= step_shear * (x0.z() - z0);
    max_e2 = std::max(max_e2, e.squaredNorm());
  }
  return {std::sqrt(max_d2), std::sqrt(max_e2)};
}

}  // namespace shearlab::engine
