#pragma once
// Flat per-contact storage (style.md habit 4): ball-ball pairs from the Verlet list and
// ball-wall candidates, with their history. Both lists are rebuilt together by the
// neighbour search; the force loop fills force and flags each step.
#include <cstdint>
#include <vector>

#include "engine/cell.h"
#include "engine/contact/linear.h"
#include "engine/huge_pages.h"
#include "engine/vec.h"

namespace shearlab::engine {

// Bits of a contact's state after the last step.
enum ContactFlag : std::uint8_t {
  kTouching = 1,      // overlap > 0: the contact carries force
  kSliding = 2,       // |Fs| reached mu Fn
  kRollingSlip = 4,   // |M| reached mu_r Fn R_bar
};

// Half list: first < second; sorted by first, then by discovery order (deterministic).
// Its arrays go on huge pages once they are that large (engine/huge_pages.h).
struct PairList {
  HugePageVector<std::uint32_t> first, second;
  HugePageVector<Image> image;  // which image of `second` interacts with `first`
  HugePageVector<contact::History> history;
  HugePageVector<std::uint8_t> state;
  HugePageVector<Vec3> force;  // on `second` this step (first gets the opposite), N
  HugePageVector<std::uint32_t> first_offset;  // pairs of particle i as first: [off[i], off[i+1])
  // Screening only where a contact may have formed. `approach` bounds how far any listed
  // pair whose separation stays within `reach` (the list's largest cutoff) can have closed
  // since the build (the sum over steps of 2 max|e| + |d gamma| reach, e a particle's step
  // less the affine shear: NeighborList::close_in); a pair found apart with gap g needs no
  // screening until `approach` has grown by min(g, reach - R_i - R_j) beyond its value
  // then, and `screen_at` holds that mark (0: screen every step). Exact: a pair skipped
  // cannot touch, so the results are those of screening every pair.
  HugePageVector<float> screen_at;  // rounded down from the double (earlier is safe; 4 bytes a pair)
  double approach = 0.0;  // m
  double reach = 0.0;     // m

  void reset_screening() {
    screen_at.assign(first.size(), 0.0f);
    approach = 0.0;
  }

  std::size_t size() const { return first.size(); }
  void reserve(std::size_t n) {
    first.reserve(n);
    second.reserve(n);
    image.reserve(n);
    history.reserve(n);
    state.reserve(n);
    force.reserve(n);
    screen_at.reserve(n);
  }
  void resize(std::size_t n) {
    first.resize(n);
    second.resize(n);
    image.resize(n);
    history.resize(n);
    state.resize(n);
    force.resize(n);
    screen_at.resize(n);
  }
};

// Ball-wall candidates, sorted by particle then wall.
struct WallContactList {
  std::vector<std::uint32_t> particle, wall;
  std::vector<contact::History> history;
  std::vector<std::uint8_t> state;
  std::vector<Vec3> force;   // on the particle, N
  std::vector<Vec3> torque;  // on the particle, N m
  std::vector<Vec3> point;   // contact point on the wall plane, m
  std::vector<std::uint32_t> particle_offset;  // candidates of particle i: [off[i], off[i+1])

  std::size_t size() const { return particle.size(); }
  void resize(std::size_t n) {
    particle.resize(n);
    wall.resize(n);
    history.resize(n);
    state.resize(n);
    force.resize(n);
    torque.resize(n);
    point.resize(n);
  }
};

}  // namespace shearlab::engine
