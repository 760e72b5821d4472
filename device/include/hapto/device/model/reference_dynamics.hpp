// reference_dynamics.hpp: mass matrix and gravity torque of the reference model, for
// the simulated plant (analytic link velocities; no automatic differentiation).
#pragma once

#include <Eigen/Core>

#include "hapto/device/model/model.hpp"

namespace hapto::device {

struct ReferenceDynamics {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  // joint-space mass matrix [kg m^2]
  Eigen::Vector3d G = Eigen::Vector3d::Zero();  // gravity holding torque [N m]
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // platform centre [m]
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();  // dp/dalpha [m/rad]
};

// false where forward kinematics fails (out is then unchanged); the motor rotors are
// not included (the plant adds them on the side of the transmission they sit on)
bool reference_dynamics(const DeviceModel& model, const Eigen::Vector3d& alpha,
                        ReferenceDynamics& out) noexcept;

}  // namespace hapto::device
