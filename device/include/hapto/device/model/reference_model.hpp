// reference_model.hpp: the distributed-mass model that stands in for the paper's Adams
// prototype (section IV). It shares no gravity code with gravity.hpp: every link is a
// rigid body placed through the full kinematics, passive joints included, and the
// gravity torque is the gradient of the total potential energy, taken by automatic
// differentiation.
//
// Link frames (each com in ReferenceBodies is expressed in its link's frame):
//   chain C_i   = Rot_x(phi_i), origin at the base centre
//   capstan K_i = C_i Rot_y(alpha_i), origin at the actuated joint (0, 0, a) of C_i; its z
//                 axis points along the arm to the elbow at (0, 0, R); the point-mass
//                 model puts the capstan centroid at (-r, 0, 0), a quarter turn behind
//   rod         = C_i Rot_y(beta_i) Rot_x(gamma_i), origin at the rod's elbow end
//                 (elbow +- rod_spacing/2 along y of C_i); its y axis runs along the rod
//   distal link = C_i, origin at the rod's platform end p + C_i (0, 0, b)
//   platform    = D (it only translates), origin at p
//   wrist k     = Rot_x(theta_x) [Rot_y(theta_y) [Rot_z(theta_z)]], origin at p, eq. (3)
//   handle      = wrist 3
#pragma once

#include <Eigen/Core>

#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

struct ReferenceGravity {
  KinStatus status = KinStatus::ok;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();  // joint torque holding the device [N m]
  double potential = 0.0;                         // total potential energy [J]
};

// gravity torque of the reference model at alpha with the wrist at theta
ReferenceGravity reference_gravity(const DeviceModel& model, const Eigen::Vector3d& alpha,
                                   const Eigen::Vector3d& theta = Eigen::Vector3d::Zero());

// total mass of all links [kg]
double reference_total_mass(const DeviceModel& model);

}  // namespace hapto::device
