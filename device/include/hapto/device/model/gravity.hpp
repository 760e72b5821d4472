// gravity.hpp: the physical-model gravity compensation of section II-D, eqs. (10)-(13).
//
// The point-mass model puts the end effector (with wrist, handle and the rods' distal
// share) at the platform centre, and per chain the capstan at its centroid and the
// rods' proximal share at the elbow. Its torque is linear in a few lumped parameters:
//   G(alpha) = g ( m_e J^T z + sum_i e_i (c_i cos alpha_i + s_i sin alpha_i) ),
// with, for eqs. (12)-(13), c_i = m_d r cos(phi_i) and s_i = -m_p R cos(phi_i).
// The identified model (identification.hpp) fits the same seven numbers freely.
// G is the torque the motors must apply to hold the device still against gravity.
#pragma once

#include <Eigen/Core>

#include "hapto/device/model/model.hpp"

namespace hapto::device {

struct LumpedGravity {
  double gravity = 9.81;                        // [m/s^2]
  double m_e = 0.0;                             // platform-equivalent mass [kg]
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  // per chain, cos(alpha_i) term [kg m]
  Eigen::Vector3d s = Eigen::Vector3d::Zero();  // per chain, sin(alpha_i) term [kg m]

  // the nominal point-mass model of eqs. (10)-(13)
  static LumpedGravity from_point_mass(const DeviceModel& model);

  // joint torque [N m] that holds the device against gravity at alpha, given J(alpha)
  Eigen::Vector3d torque(const Eigen::Vector3d& alpha, const Eigen::Matrix3d& J) const {
    Eigen::Vector3d tau = m_e * J.row(2).transpose();
    for (int i = 0; i < 3; ++i) tau[i] += c[i] * std::cos(alpha[i]) + s[i] * std::sin(alpha[i]);
    return gravity * tau;
  }
};

// the point-mass dynamics of eqs. (8)-(9): M = I + m_e J^T J, C = m_e J^T J_dot
Eigen::Matrix3d point_mass_inertia(const DeviceModel& model, const Eigen::Matrix3d& J);
Eigen::Matrix3d point_mass_coriolis(const DeviceModel& model, const Eigen::Matrix3d& J,
                                    const Eigen::Matrix3d& J_dot);

}  // namespace hapto::device
