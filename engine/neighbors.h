#pragma once
// Contact detection: a cell grid feeding a Verlet list with a skin. The list is rebuilt
// when particles (or walls, or the sheared boundary) may have moved far enough for a
// pair outside the list to touch; contact history is carried over at every rebuild.
#include <cstdint>
#include <vector>

#include "engine/cell.h"
#include "engine/contacts.h"
#include "engine/particles.h"
#include "engine/gathered_sums.h"
#include "engine/walls.h"

namespace shearlab::engine {

class NeighborList {
 public:
  // Wraps positions into the periodic box (remapping velocities across a sheared
  // boundary), then rebuilds pairs and wall candidates with cutoff R_i + R_j + skin,
  // moving the history of every surviving contact into the new lists. Returns the kinetic
  // energy the remapped velocities gained (J): the work of the sheared boundary on the
  // particles that crossed it, which the energy ledger counts as boundary work.
  double build(Particles& particles, PeriodicCell& cell, const std::vector<Wall>& walls, double skin);

  // True when a contact not in the lists could have formed since the last build. Pairs:
  // 2 max|w| + |d gamma| max cutoff > skin, where w is a particle's displacement less the
  // affine part of the cell's shear since the build (d gamma = d offset / Lz; see
  // docs/engine.md: the bound holds for every pair and image, and unlike 2 max|dx| +
  // |d offset| it does not grow with the box). Walls: max|dx| + wall travel > skin.
  bool stale(double max_nonaffine, double max_displacement, const PeriodicCell& cell,
             const std::vector<Wall>& walls, double skin) const;
  // The cell's shear strain since the last build, given its shear offset.
  double shear_since_build(const PeriodicCell& cell, double shear_offset) const;

  // How many threads the force loop runs on: with more than one, each build also cuts
  // the pairs and the particles among the threads and indexes the pairs by second body
  // (gathered_sums.h).
  void set_threads(int threads);

  PairList& pairs() { return pairs_; }
  const PairList& pairs() const { return pairs_; }
  WallContactList& wall_contacts() { return walls_; }
  const WallContactList& wall_contacts() const { return walls_; }
  GatheredSums& gathered_sums() { return sums_; }
  const GatheredSums& gathered_sums() const { return sums_; }

  // Positions at the last build: the integrator measures displacements against these.
  const HugePageVector<Vec3>& reference_position() const { return reference_; }
  std::uint64_t builds() const { return builds_; }
  std::size_t memory_bytes() const;  // heap bytes of both list buffers and the grid

  // An affine stretch of the box along `axis` about `lo` (consolidating a periodic sample):
  // the reference positions follow, and pair distances may shrink by |1 - factor| times
  // the largest cutoff, which the staleness test then counts against the skin.
  void stretch(int axis, double lo, double factor, double max_cutoff);
  bool built() const { return built_; }

  // After a step: the largest step of a particle less the affine shear of the step,
  // |dx - d gamma (z - z0) e_x|, and that step's d gamma; grows the pairs' approach bound
  // (contacts.h) by what any listed pair can have closed in it.
  void close_in(double max_step_nonaffine, double step_shear);
  void invalidate() { built_ = false; }

  // For checkpoints: the complete state that decides the next steps.
  struct State {
    HugePageVector<Vec3> reference;
    double reference_offset = 0.0;
    std::vector<Vec3> wall_reference_point;
    std::vector<Vec3> wall_reference_normal;
    std::vector<double> wall_reach;
    double affine_slack = 0.0;
    double max_cutoff = 0.0;
    std::uint64_t builds = 0;
  };
  State state() const;
  void restore(const State& s, PairList pairs, WallContactList walls, bool built = true);

 private:
  void keep_history(std::size_t n);
  void build_pairs(const Particles& p, const PeriodicCell& cell, double skin);
  void build_wall_candidates(const Particles& p, const std::vector<Wall>& walls, double skin);
  void build_sums();

  PairList pairs_;
  WallContactList walls_;
  // What a rebuild needs of the previous lists to carry history over (swapped, not copied).
  HugePageVector<std::uint32_t> old_second_, old_first_offset_;
  std::vector<std::uint32_t> old_wall_, old_particle_offset_;
  HugePageVector<Vec3> old_history_;  // per carried pair: shear force, rolling moment
  std::vector<contact::History> old_wall_history_;
  HugePageVector<Vec3> reference_;
  double reference_offset_ = 0.0;
  std::vector<Vec3> wall_reference_point_, wall_reference_normal_;
  std::vector<double> wall_reach_;  // lever arm that turns a wall rotation into travel
  HugePageVector<std::int32_t> cell_head_, cell_next_;
  GatheredSums sums_;
  double affine_slack_ = 0.0;
  double max_cutoff_ = 0.0;  // 2 max R + skin at the last build
  std::uint64_t builds_ = 0;
  bool built_ = false;
  int threads_ = 1;
};

}  // namespace shearlab::engine
