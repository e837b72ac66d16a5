#pragma once
// The simulation box: periodic in any subset of x, y, z, and optionally sheared with
// Lees-Edwards images (shear direction x, gradient z: the image one box above moves by
// +shear_rate * Lz in x). Positions stay unwrapped between neighbour rebuilds; each pair
// remembers which image it uses, so the shift below is all the step loop needs.
#include <array>
#include <cstdint>
#include <string>

#include "engine/vec.h"

namespace shearlab::engine {

using Image = std::array<std::int8_t, 3>;

struct PeriodicCell {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  std::array<bool, 3> periodic{false, false, false};
  double shear_rate = 0.0;    // d v_x / d z, 1/s; needs x and z periodic
  double shear_offset = 0.0;  // x offset of the image above (m), continuous between rebuilds
  double shear_strain = 0.0;  // accumulated engineering shear strain of the cell

  Vec3 length() const { return hi - lo; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  bool sheared() const { return periodic[0] && periodic[2]; }
  double volume() const {
    const Vec3 l = length();
    return l.x() * l.y() * l.z();
  }

  // Position of image `im` of a point is point + image_shift(im).
  Vec3 image_shift(const Image& im) const {
    const Vec3 l = length();
    return {im[0] * l.x() + im[2] * shear_offset, im[1] * l.y(), im[2] * l.z()};
  }
  // Velocity of image `im` relative to the original.
  Vec3 image_velocity(const Image& im) const {
    return {im[2] * shear_rate * length().z(), 0.0, 0.0};
  }

  // The Lees-Edwards offset one step of dt from now (what advance(dt) leaves).
  double offset_after(double dt) const { return shear_offset + shear_rate * length().z() * dt; }

  // Advance the Lees-Edwards offset by one step.
  void advance(double dt) {
    if (!sheared()) return;
    shear_offset = offset_after(dt);
    shear_strain += shear_rate * dt;
  }

  // Brings the offset back into [0, Lx): only at a neighbour rebuild (it changes images).
  void reduce_offset();

  // Maps a point into the box along periodic axes, remapping the velocity across the
  // sheared boundary (Lees-Edwards: crossing z by one box shifts x by the offset and
  // v_x by the shear velocity).
  void wrap(Vec3& x, Vec3& v) const;

  // Throws InputError if the box is not usable.
  void validate(const std::string& source = "cell") const;
};

}  // namespace shearlab::engine
