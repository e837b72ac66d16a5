#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace shearlab::engine {

// Double precision everywhere in the engine (physics.md section 2).
using Vec3 = Eigen::Vector3d;

// The contact law is a handful of small functions called once per contact per step:
// they must be inlined into the force loop (measured: 40 % of the loop was call
// overhead and struct copies when GCC declined to inline them).
#define SHEARLAB_INLINE [[gnu::always_inline]] inline

}  // namespace shearlab::engine
