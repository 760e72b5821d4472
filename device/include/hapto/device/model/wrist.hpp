// wrist.hpp: the serial wrist of eq. (3) and the gripper (section II-B).
//
// Three pivot joints with intersecting, mutually orthogonal axes; at zero the wrist
// frame W is parallel to D. The wrist's angular-velocity Jacobian is the identity in
// the paper's simplification (section II-C).
#pragma once

#include <Eigen/Core>

namespace hapto::device {

// R_DW = Rot(x, theta_x) Rot(y, theta_y) Rot(z, theta_z), written out as eq. (3)
Eigen::Matrix3d wrist_rotation(const Eigen::Vector3d& theta);

// gripper opening angle [rad] from the gripper motor angle through the gear ratio
inline double gripper_angle(double motor_angle, double gear_ratio) {
  return motor_angle / gear_ratio;
}

// gripper motor torque [N m] for a gripping torque at the gripper sector [N m]
inline double gripper_motor_torque(double sector_torque, double gear_ratio) {
  return sector_torque / gear_ratio;
}

}  // namespace hapto::device
