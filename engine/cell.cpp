#include "engine/cell.h"

#include <cmath>

#include "core/errors.h"

namespace shearlab::engine {

void PeriodicCell::reduce_offset() {
  if (!sheared()) return;
  const double lx = length().x();
  shear_offset -= std::floor(shear_offset / lx) * lx;
}

void PeriodicCell::wrap(Vec3& x, Vec3& v) const {
  const Vec3 l = length();
  if (periodic[2]) {
    double nz = std::floor((x.z() - lo.z()) / l.z());
    double z = x.z() - nz * l.z();
    // Rounding can land a coordinate just below lo exactly on hi: it is then at lo, one
    // image fewer across (and the sheared boundary's shift must follow that count).
    if (z >= hi.z()) {
      nz += 1.0;
      z = lo.z();
    }
    x.z() = z;
    if (nz != 0.0 && sheared()) {
      x.x() -= nz * shear_offset;
      v.x() -= nz * shear_rate * l.z();
    }
  }
  for (int a = 0; a < 2; ++a) {
    if (!periodic[a]) continue;
    const double n = std::floor((x[a] - lo[a]) / l[a]);
    x[a] -= n * l[a];
    if (x[a] >= hi[a]) x[a] = lo[a];  // rounding, as above (no shift along x or y)
  }
}

void PeriodicCell::validate(const std::string& source) const {
  for (int a = 0; a < 3; ++a) {
    if (periodic[a] && !(hi[a] > lo[a]))
      throw InputError(source, std::string("hi[") + "xyz"[a] + "]",
                       "a periodic axis needs hi > lo");
  }
  if (shear_rate != 0.0 && !sheared())
    throw InputError(source, "shear_rate", "a sheared cell must be periodic in x and z");
  if (!std::isfinite(shear_rate)) throw InputError(source, "shear_rate", "must be finite");
}

}  // namespace shearlab::engine
