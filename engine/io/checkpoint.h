#pragma once
// Checkpoints: the complete state of a Simulation in one HDF5 file (particles, walls,
// cell, contact lists with their history, neighbour-list reference state, energy
// ledger, timestep, random generator). Loading it and stepping on gives bit for bit the
// same states as the uninterrupted run, in this process or another.
#include <string>

#include "engine/simulation.h"

namespace shearlab::engine {

// Writes to `path` + ".tmp" and renames, so that a crash never leaves half a checkpoint.
void save_checkpoint(const Simulation& sim, const std::string& path);
Simulation load_checkpoint(const std::string& path);

}  // namespace shearlab::engine
