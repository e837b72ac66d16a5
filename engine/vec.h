#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace shearlab::engine {

// Double precision everywhere in the engine (physics.md section 2).
using Vec3 = Eigen::Vector3d;

}  // namespace shearlab::engine
