#pragma once
// The force loop: one pass over the Verlet pairs and one over the wall candidates, each
// contact written to its own slot (no shared accumulation, so no race and no
// thread-count-dependent rounding). Energies are summed in fixed-size chunks.
#include <vector>

#include "engine/cell.h"
#include "engine/contact/model.h"
#include "engine/contacts.h"
#include "engine/energy.h"
#include "engine/particles.h"
#include "engine/walls.h"

namespace shearlab::engine {

// Per-step energy increments, J.
struct EnergyIncrement {
  double friction = 0.0;
  double rolling = 0.0;
  double dashpot = 0.0;
  double boundary = 0.0;
  EnergyIncrement& operator+=(const EnergyIncrement& o) {
    friction += o.friction;
    rolling += o.rolling;
    dashpot += o.dashpot;
    boundary += o.boundary;
    return *this;
  }
};

// Fills pairs.force/torque/state/history for every pair. With one thread it also sums the pair
// forces and torques into p.force / p.torque (bit for bit what the gather of
// advance_particles computes with more threads; see forces.cpp).
// `chunks` is scratch (kept by the caller so that the step allocates nothing).
// record_pair_forces = false (one thread only) leaves pairs.force as it was: the forces
// are read between calls to Simulation::step, so only its last step need store them
// (24 bytes per contact per step less to write, which counts once the list leaves the
// caches).
EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell, const ContactModel& model, double dt,
                                    PairList& pairs, std::vector<EnergyIncrement>& chunks, int threads,
                                    bool record_pair_forces = true);

// Fills the wall contact list and each wall's load (serial: walls touch few particles).
EnergyIncrement compute_wall_forces(const Particles& p, const std::vector<Wall>& walls, const ContactModel& model,
                                    double dt, WallContactList& contacts, std::vector<WallLoad>& loads);


}  // namespace shearlab::engine
