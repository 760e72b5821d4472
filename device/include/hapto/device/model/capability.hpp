// capability.hpp: the largest continuous force the device can output along a direction.
//
// The motors hold tau = G(alpha) + J^T F (gravity compensation plus output force). With
// |tau_i| <= tau_max for every joint, the largest s with F = s d is found joint by joint.
#pragma once

#include <array>

#include <Eigen/Core>

namespace hapto::device {

// largest s >= 0 such that |G + s J^T d| <= tau_max on every joint (0 if G alone
// already exceeds the limit)
double max_force_along(const Eigen::Vector3d& G, const Eigen::Matrix3d& J, const Eigen::Vector3d& d,
                       double tau_max);

// the six axis directions in the order +x, -x, +y, -y, +z, -z
struct AxisForces {
  std::array<double, 6> n{};  // [N]
  static constexpr std::array<const char*, 6> names{"+x", "-x", "+y", "-y", "+z", "-z"};
};
AxisForces max_axis_forces(const Eigen::Vector3d& G, const Eigen::Matrix3d& J, double tau_max);

}  // namespace hapto::device
