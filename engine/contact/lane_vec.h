#pragma once
// A plain 3-vector of doubles with the few operations the contact law uses, spelled as
// Eigen spells them, so that one templated law serves both the scalar callers (Eigen's
// Vector3d) and the batched force loop. Eigen's 3-vectors are packed by hand into SSE
// registers, which stops the compiler from vectorising a loop over many contacts; this
// type is three scalars that the loop vectoriser spreads across contacts instead.
#include "engine/vec.h"

namespace shearlab::engine::contact {

struct LaneVec {
  double vx = 0.0, vy = 0.0, vz = 0.0;

  LaneVec() = default;
  LaneVec(double x, double y, double z) : vx(x), vy(y), vz(z) {}
  // Copied component by component: a whole-struct copy is one memory operation that
  // stops the vectoriser.
  LaneVec(const LaneVec& o) : vx(o.vx), vy(o.vy), vz(o.vz) {}
  LaneVec& operator=(const LaneVec& o) {
    vx = o.vx;
    vy = o.vy;
    vz = o.vz;
    return *this;
  }

  static LaneVec Zero() { return {}; }
  double x() const { return vx; }
  double y() const { return vy; }
  double z() const { return vz; }
  // Summed left to right, as Eigen sums a fixed-size 3-vector.
  double dot(const LaneVec& o) const { return vx * o.vx + vy * o.vy + vz * o.vz; }
  double squaredNorm() const { return dot(*this); }
  LaneVec cross(const LaneVec& o) const {
    return {vy * o.vz - vz * o.vy, vz * o.vx - vx * o.vz, vx * o.vy - vy * o.vx};
  }
};

SHEARLAB_INLINE LaneVec operator+(const LaneVec& a, const LaneVec& b) { return {a.vx + b.vx, a.vy + b.vy, a.vz + b.vz}; }
SHEARLAB_INLINE LaneVec operator-(const LaneVec& a, const LaneVec& b) { return {a.vx - b.vx, a.vy - b.vy, a.vz - b.vz}; }
SHEARLAB_INLINE LaneVec operator-(const LaneVec& a) { return {-a.vx, -a.vy, -a.vz}; }
SHEARLAB_INLINE LaneVec operator*(double s, const LaneVec& a) { return {s * a.vx, s * a.vy, s * a.vz}; }
SHEARLAB_INLINE LaneVec operator*(const LaneVec& a, double s) { return {a.vx * s, a.vy * s, a.vz * s}; }

}  // namespace shearlab::engine::contact
