// identification.hpp: least-squares fit of the lumped gravity parameters.
//
// G(alpha) of gravity.hpp is linear in seven numbers: G = Y(alpha) theta with
// theta = (m_e, c_1..c_3, s_1..s_3). Holding torques measured at static poses (from the
// reference model here, or from a real device) give one 3-row block of Y each; the fit
// needs at least three well-spread poses and takes many more to average noise.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

struct StaticPose {
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();  // joint angles [rad]
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();    // torque holding the pose [N m]
};

using GravityRegressor = Eigen::Matrix<double, 3, 7>;

// Y(alpha) with J = J(alpha)
GravityRegressor gravity_regressor(double gravity, const Eigen::Vector3d& alpha,
                                   const Eigen::Matrix3d& J);

struct IdentificationResult {
  LumpedGravity model;
  double residual_rms_nm = 0.0;  // fit residual over the poses [N m]
  int poses = 0;
};

// throws std::invalid_argument when the poses are too few, not finite, unreachable or do
// not determine all seven parameters
IdentificationResult identify_gravity(const DeviceModel& model,
                                      const std::vector<StaticPose>& poses);

}  // namespace hapto::device
