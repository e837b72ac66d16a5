#pragma once
#include <Eigen/Core>
#include <cmath>

namespace shearlab::engine {

// A side wall hinged at a bottom corner that turns with the top's horizontal displacement
// so the specimen stays a parallelogram (paper Fig. 6): its direction from the hinge is
// (u, 0, H) normalised, u the top displacement and H the current height, hence
// gamma = u / H = tan(angle from vertical).
struct HingedSideWall {
  Eigen::Vector3d hinge;  // the bottom corner
  bool left = true;       // left wall: normal +x (into the specimen); right wall: -x

  // Unit normal pointing into the specimen.
  Eigen::Vector3d normal(double top_displacement, double height) const {
    const Eigen::Vector3d along = Eigen::Vector3d(top_displacement, 0, height).normalized();
    const Eigen::Vector3d n(along.z(), 0, -along.x());  // along rotated by -90 deg about y
    return left ? n : Eigen::Vector3d(-n);
  }
  // Angular velocity about +y that keeps the wall on its hinge when u and H change at
  // rates u_dot and h_dot (angle theta = atan(u / H) from vertical, rotating about -y for +u).
  double angular_velocity_y(double u, double h, double u_dot, double h_dot) const {
    const double theta_dot = (u_dot * h - u * h_dot) / (u * u + h * h);
    return theta_dot;  // theta measured from +z toward +x is a rotation about +y
  }
};

}  // namespace shearlab::engine
