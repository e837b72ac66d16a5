#pragma once
#include <span>
#include <vector>

#include "analysis/series_reader.h"

namespace shearlab::analysis {

// Contact force network in the x-z plane (paper Fig. 12): one segment per
// particle-particle contact between the two centres, with the contact force magnitude.
// Positions in mm. Contacts with a wall (an index outside the particles) are left out.
struct ForceNetwork {
  std::vector<double> x1_mm, z1_mm, x2_mm, z2_mm, force_N;
};
ForceNetwork contact_force_network(const Snapshot& s);

// Particle rotation about the out-of-plane axis y, the in-plane rotation of simple shear
// in x-z (paper Fig. 12). Positions and radii in mm, rotation in degrees.
struct RotationField {
  std::vector<double> x_mm, z_mm, radius_mm, rotation_deg;
};
RotationField rotation_field(const Snapshot& s);

// Coordination number Z = 2 N_c / N_p over particle-particle contacts: a snapshot holds
// those only. The series' `coordination` also counts the wall contacts (docs/apparatus.md),
// so it reads higher in a box (demo SS-D-200 at gamma 0: 5.13 against 4.83).
double coordination_number(const Snapshot& s);
// Fraction of the snapshot's particle-particle contacts flagged sliding (the series'
// `sliding_fraction` counts the wall contacts too).
double sliding_fraction(const Snapshot& s);

// For each target, the index of the snapshot whose `key` value (gamma, or cycle when
// `by_cycle`) is nearest; the same snapshot is not picked twice. Fewer results when
// there are fewer snapshots.
std::vector<size_t> pick_snapshots(std::span<const SnapshotInfo> snapshots,
                                   std::span<const double> targets, bool by_cycle);

}  // namespace shearlab::analysis
