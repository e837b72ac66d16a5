#pragma once
// Particles from CSV: a header line naming the columns, x, y, z, radius required and
// id, density, mu_r, sphericity, vx, vy, vz, wx, wy, wz optional (the columns that
// write_particle_csv writes); '#' lines are comments. SI units. docs/scene-format.md.
#include <string>
#include <vector>

#include "engine/particles.h"

namespace shearlab::engine::io {

// Throws InputError naming the file, line and column for bad input: an unknown or repeated
// column, a row of more or fewer cells than the header, a value outside the range of the
// scene file's JSON field. Missing optional columns take the values of `defaults`.
std::vector<ParticleSpec> read_particle_csv(const std::string& path, const ParticleSpec& defaults = {});

// Writes the columns id,x,y,z,radius,density,mu_r,sphericity,vx,vy,vz,wx,wy,wz.
void write_particle_csv(const std::string& path, const Particles& p);

}  // namespace shearlab::engine::io
