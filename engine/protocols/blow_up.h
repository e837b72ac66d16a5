#pragma once
#include <cmath>
#include <optional>
#include <string>

namespace shearlab::engine {

// What a blow-up check looks at once per output step.
struct StabilityProbe {
  bool all_finite = true;   // positions, velocities, forces
  double worst_escape = 0;  // largest distance of a particle centre outside the box [m]
  double kinetic_J = 0, elastic_J = 0, boundary_work_J = 0;
};

struct BlowUpLimits {
  double escape_distance = 0;  // [m], a particle further out than this has escaped
  // Energy growth: kinetic energy above this multiple of (elastic energy + |work in|);
  // a quasi-static test keeps it orders of magnitude below.
  double kinetic_over_stored = 10.0;
  double kinetic_floor_J = 1e-9;  // ignore the ratio below this absolute level
};

// The reason a simulation blew up, or nothing.
inline std::optional<std::string> blow_up_reason(const StabilityProbe& p, const BlowUpLimits& l) {
  if (!p.all_finite) return "non-finite values (NaN or Inf) in the particle state";
  if (p.worst_escape > l.escape_distance)
    return "a particle escaped the box by " + std::to_string(p.worst_escape * 1e3) + " mm";
  const double stored = p.elastic_J + std::abs(p.boundary_work_J);
  if (p.kinetic_J > l.kinetic_floor_J && p.kinetic_J > l.kinetic_over_stored * stored)
    return "energy growth: kinetic energy " + std::to_string(p.kinetic_J) + " J exceeds " +
           std::to_string(l.kinetic_over_stored) + " x stored and supplied energy";
  return std::nullopt;
}

}  // namespace shearlab::engine
