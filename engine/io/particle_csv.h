#pragma once
// Particles from CSV: a header line naming the columns (id, x, y, z, radius, density and
// optionally mu_r, sphericity, vx, vy, vz), '#' lines are comments. SI units.
#include <string>
#include <vector>

#include "engine/particles.h"

namespace shearlab::engine::io {

// Throws InputError naming the file, line and column for bad input. Missing optional
// columns take the values of `defaults`.
std::vector<ParticleSpec> read_particle_csv(const std::string& path, const ParticleSpec& defaults = {});

// Writes the columns id,x,y,z,radius,density,mu_r,sphericity,vx,vy,vz,wx,wy,wz.
void write_particle_csv(const std::string& path, const Particles& p);

}  // namespace shearlab::engine::io
