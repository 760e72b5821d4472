// identification.cpp: stacked regressor and a rank-revealing least-squares solve.
#include "hapto/device/model/identification.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

#include "hapto/device/model/kinematics.hpp"

namespace hapto::device {

GravityRegressor gravity_regressor(double gravity, const Eigen::Vector3d& alpha,
                                   const Eigen::Matrix3d& J) {
  GravityRegressor Y = GravityRegressor::Zero();
  Y.col(0) = gravity * J.row(2).transpose();  // platform-equivalent mass: m_e J^T z
  for (int i = 0; i < 3; ++i) {
    Y(i, 1 + i) = gravity * std::cos(alpha[i]);
    Y(i, 4 + i) = gravity * std::sin(alpha[i]);
  }
  return Y;
}

IdentificationResult identify_gravity(const DeviceModel& model,
                                      const std::vector<StaticPose>& poses) {
  constexpr int kParams = 7;
  if (poses.size() < 3) {
    throw std::invalid_argument("gravity identification needs at least 3 poses, got " +
                                std::to_string(poses.size()));
  }
  // stack one block of three rows per pose
  const int rows = 3 * static_cast<int>(poses.size());
  Eigen::MatrixXd A(rows, kParams);
  Eigen::VectorXd y(rows);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const StaticPose& s = poses[k];
    if (!s.alpha.allFinite() || !s.tau.allFinite()) {
      throw std::invalid_argument("pose " + std::to_string(k) + " is not finite");
    }
    const FkResult fk = forward_kinematics(model.geometry, s.alpha);
    if (fk.status != KinStatus::ok) {
      throw std::invalid_argument("pose " + std::to_string(k) + ": forward kinematics " +
                                  to_string(fk.status));
    }
    const Eigen::Matrix3d J = jacobian(model.geometry, s.alpha, fk.p);
    A.block<3, kParams>(3 * static_cast<int>(k), 0) = gravity_regressor(model.gravity, s.alpha, J);
    y.segment<3>(3 * static_cast<int>(k)) = s.tau;
  }
  // a rank-revealing solve: poses that leave a parameter undetermined are refused
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(1e-10);
  if (qr.rank() < kParams) {
    throw std::invalid_argument("the poses determine only " + std::to_string(qr.rank()) +
                                " of the 7 gravity parameters; spread them over the workspace");
  }
  const Eigen::VectorXd theta = qr.solve(y);
  IdentificationResult out;
  out.model.gravity = model.gravity;
  out.model.m_e = theta[0];
  out.model.c = theta.segment<3>(1);
  out.model.s = theta.segment<3>(4);
  out.residual_rms_nm = std::sqrt((A * theta - y).squaredNorm() / rows);
  out.poses = static_cast<int>(poses.size());
  return out;
}

}  // namespace hapto::device
