#pragma once
#include <Eigen/Core>
#include <span>

namespace shearlab::engine {

// One contact as the average-stress formula sees it: the force on body B and the branch
// vector l = x_B - x_A. Particle-particle: A, B the two centres. Particle-wall: A is the
// contact point and B the particle (so the boundary tractions enter the average too).
struct ContactForce {
  Eigen::Vector3d force;
  Eigen::Vector3d branch;
};

// Love-Weber average stress over any list of contacts (a sub-volume, a test), compression positive (physics reference section 3):
// sigma_ij = (1/V) sum_c f_i l_j. With the convention above a contact pushing its two
// bodies apart contributes a positive normal stress.
inline Eigen::Matrix3d average_stress(std::span<const ContactForce> contacts, double volume) {
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  for (const auto& c : contacts) sigma.noalias() += c.force * c.branch.transpose();
  return sigma / volume;
}

// Shear stress of the simple shear test from a compression-positive tensor: tau is the
// Cauchy sigma_xz, positive in the direction the top moves (+x), hence the minus sign.
inline double simple_shear_tau(const Eigen::Matrix3d& sigma_compression_positive) {
  return -0.5 * (sigma_compression_positive(0, 2) + sigma_compression_positive(2, 0));
}

}  // namespace shearlab::engine
