// capability.cpp: force capability from joint torque limits.
#include "hapto/device/model/capability.hpp"

#include <algorithm>
#include <limits>

namespace hapto::device {

double max_force_along(const Eigen::Vector3d& G, const Eigen::Matrix3d& J, const Eigen::Vector3d& d,
                       double tau_max) {
  const Eigen::Vector3d j = J.transpose() * d;
  double s = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    // torque of joint i grows with s at rate j_i; it meets +tau_max or -tau_max
    if (j[i] > 0.0) s = std::min(s, (tau_max - G[i]) / j[i]);
    if (j[i] < 0.0) s = std::min(s, (tau_max + G[i]) / -j[i]);
    if (std::abs(G[i]) > tau_max) s = 0.0;
  }
  return std::max(0.0, s);
}

AxisForces max_axis_forces(const Eigen::Vector3d& G, const Eigen::Matrix3d& J, double tau_max) {
  AxisForces out;
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k / 2] = (k % 2 == 0) ? 1.0 : -1.0;
    out.n[static_cast<std::size_t>(k)] = max_force_along(G, J, d, tau_max);
  }
  return out;
}

}  // namespace hapto::device
