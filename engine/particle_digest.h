#pragma once
// A fingerprint of the particles a scene starts from. The scene's JSON text is stored with
// its results, but particles read from a CSV file are not in it: a checkpoint compares this
// digest too, so that it never continues with particles the file no longer holds.
#include <string>
#include <vector>

#include "engine/particles.h"

namespace shearlab::engine {

// 64-bit FNV-1a over every field of every particle, in order, as 16 hex digits. It tells an
// edited particle set from the one a checkpoint was written for (not meant to resist forgery).
std::string particle_digest(const std::vector<ParticleSpec>& particles);

}  // namespace shearlab::engine
