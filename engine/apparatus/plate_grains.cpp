#include "engine/apparatus/plate_grains.h"

#include <cmath>
#include <numbers>

#include "core/errors.h"

namespace shearlab::engine {

double PlateGrainLayout::protruding_volume() const {
  // A spherical cap of height h = r - embedding: pi h^2 (3 r - h) / 3.
  const double h = protrusion();
  return std::numbers::pi * h * h * (3.0 * radius - h) / 3.0;
}

PlateGrainLayout plate_grain_layout(const ShearBoxGeometry& g, double radius,
                                    const std::string& source) {
  if (!(radius > 0.0))
    throw InputError(source, "material.plate_roughness", "glued grains need a radius > 0");
  PlateGrainLayout l;
  l.radius = radius;
  l.embedding = kPlateGrainEmbedding * radius;
  const double pitch = kPlateGrainPitch * 2.0 * radius;
  const double clear = kPlateGrainSideClearance * radius;
  const double span = g.length - 2.0 * clear;
  if (span < 0.0)
    throw InputError(
        source, "specimen.length_mm",
        "too short for glued grains on the plates (at least 6 d50 with material.plate_roughness "
        "glued_grains)");
  const int nx = 1 + static_cast<int>(std::floor(span / pitch));
  const double x0 = -0.5 * (nx - 1) * pitch;  // centred on the plate
  for (int k = 0; k < nx; ++k) l.x.push_back(x0 + k * pitch);
  const int ny = std::max(1, static_cast<int>(std::floor(g.thickness / pitch)));
  const double pitch_y = g.thickness / ny;
  for (int k = 0; k < ny; ++k) l.y.push_back((k + 0.5) * pitch_y);
  return l;
}

std::size_t add_plate_grains(Simulation& sim, const ShearBox& box, const PlateGrainLayout& layout,
                             const ParticleSpec& grain) {
  const std::size_t first = sim.particle_count();
  for (const std::size_t w : {box.bottom, box.top}) {
    const Wall& plate = sim.wall(w);
    for (const double y : layout.y)
      for (const double x : layout.x) {
        ParticleSpec s = grain;
        s.radius = layout.radius;
        s.position = {plate.point.x() + x, y, plate.point.z()};
        s.position -= layout.embedding * plate.normal;  // just behind the plane
        s.velocity = Vec3::Zero();
        s.angular_velocity = Vec3::Zero();
        s.id = -1;
        sim.attach_to_wall(sim.add_particle(s), w);
      }
  }
  return first;
}

}  // namespace shearlab::engine
