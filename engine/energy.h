#pragma once
// Energy bookkeeping (J). The balance that must close:
//   boundary_work + body_work = kinetic + elastic - (initial kinetic + elastic)
//                               + friction + rolling + dashpot + damping dissipated.
namespace shearlab::engine {

// Cumulative since the start of the run.
struct EnergyLedger {
  double friction_dissipated = 0.0;  // Coulomb slip, ball-ball and ball-wall
  double rolling_dissipated = 0.0;   // rolling-resistance slip
  double dashpot_dissipated = 0.0;   // normal and shear viscous dashpots
  double damping_dissipated = 0.0;   // local non-viscous damping
  double boundary_work = 0.0;        // by moving walls and the sheared periodic boundary
  double body_work = 0.0;            // by the body force (gravity)
};

struct EnergyReport {
  double kinetic = 0.0;  // translational + rotational
  double elastic = 0.0;  // stored in the contact springs (normal, shear, rolling)
  EnergyLedger ledger;

  double dissipated() const {
    return ledger.friction_dissipated + ledger.rolling_dissipated + ledger.dashpot_dissipated +
           ledger.damping_dissipated;
  }
  double work_in() const { return ledger.boundary_work + ledger.body_work; }
};

}  // namespace shearlab::engine
