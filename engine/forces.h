#pragma once
// The force loop: one pass over the Verlet pairs and one over the wall candidates. Sums
// are taken in a fixed order (ascending pair order per particle, energies per block of
// particles), so no thread-count-dependent rounding.
#include <vector>

#include "engine/cell.h"
#include "engine/contact/model.h"
#include "engine/contacts.h"
#include "engine/energy.h"
#include "engine/particles.h"
#include "engine/gathered_sums.h"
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

// Fills pairs.state/history for every pair and sums each particle's pair forces and
// torques into p.force / p.torque, in ascending pair order whatever the thread count (with
// more than one thread through `sums`, built by the neighbour list: gathered_sums.h).
// `chunks` is scratch (kept by the caller so that the step allocates nothing).
// record_pair_forces = false leaves pairs.force as it was for pairs that touch (apart
// ones are zeroed): the forces are
// read between calls to Simulation::step, so only its last step need store them (24 bytes
// per contact per step less to write, which counts once the list leaves the caches;
// threaded runs store them always, as the particles' sums are gathered from them).
//
// `done`, if set, is called for each run of particles [begin, end) whose sums are
// complete, on the thread that summed them, while the pair loop goes on (one thread) or
// other threads may still be summing theirs. What it does to those particles (advance
// them: Simulation::step) cannot disturb the rest: no pair still to compute has a body
// among them (one thread: the list is sorted by first body, first < second; threaded: the
// pairs are all computed by then, and a sum reads only the pairs' stored loads).
struct RangeDone {
  void (*call)(void* context, std::size_t begin, std::size_t end) = nullptr;
  void* context = nullptr;
};

// Whether the pair loop prefetches each pair's second body and history some pairs ahead.
// It changes no bit, only the speed. by_size: from kPrefetchFrom particles on: with
// 135,000 particles (110 MB) the loop waited on the second body's data and the pair's
// history, and prefetching them ran 15-20 % faster; with 5,000 (4 MB) one thread ran 2-3 %
// slower with it. Threaded runs within the caches are left to measurement
// (engine/prefetch_choice.h).
constexpr std::size_t kPrefetchFrom = 20000;  // particles
enum class PairPrefetch { by_size, on, off };
EnergyIncrement compute_pair_forces(Particles& p, const PeriodicCell& cell, const ContactModel& model, double dt,
                                    PairList& pairs, GatheredSums& sums, std::vector<EnergyIncrement>& chunks,
                                    int threads, bool record_pair_forces = true, RangeDone done = {},
                                    PairPrefetch prefetch = PairPrefetch::by_size);

// Fills the wall contact list and each wall's load (serial: walls touch few particles).
EnergyIncrement compute_wall_forces(const Particles& p, const std::vector<Wall>& walls, const ContactModel& model,
                                    double dt, WallContactList& contacts, std::vector<WallLoad>& loads);


}  // namespace shearlab::engine
