// wrist_test.cpp: eq. (3) and the gripper gear.
//
// Properties: the wrist rotation is orthonormal with det +1, equals the product
// Rot(x) Rot(y) Rot(z) of elementary rotations, and is the identity at zero.
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "hapto/device/model/wrist.hpp"

namespace hapto::device {
namespace {

TEST(Wrist, RotationIsOrthonormalAndEqualsTheElementaryProduct) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d t(angle(rng), angle(rng), angle(rng));
    const Eigen::Matrix3d R = wrist_rotation(t);
    EXPECT_LE((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const Eigen::Matrix3d product = (Eigen::AngleAxisd(t.x(), Eigen::Vector3d::UnitX()) *
                                     Eigen::AngleAxisd(t.y(), Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(t.z(), Eigen::Vector3d::UnitZ()))
                                        .toRotationMatrix();
    EXPECT_LE((R - product).cwiseAbs().maxCoeff(), 1e-14);
  }
  EXPECT_TRUE(wrist_rotation(Eigen::Vector3d::Zero()).isIdentity(0.0));
}

TEST(Wrist, SingleAxisTurnsAboutThatAxis) {
  const Eigen::Matrix3d Ry = wrist_rotation({0.0, 0.5, 0.0});
  EXPECT_NEAR((Ry * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(Ry(0, 2), std::sin(0.5), 1e-15);
}

TEST(Gripper, AngleAndTorqueGoThroughTheGearRatio) {
  EXPECT_DOUBLE_EQ(gripper_angle(8.0, 8.0), 1.0);
  EXPECT_DOUBLE_EQ(gripper_motor_torque(0.4, 8.0), 0.05);
  // power is conserved through the gear: tau_m * w_m = tau_s * w_s
  const double w_motor = 3.0, tau_sector = 0.2, ratio = 6.5;
  EXPECT_NEAR(gripper_motor_torque(tau_sector, ratio) * w_motor,
              tau_sector * gripper_angle(w_motor, ratio), 1e-15);
}

}  // namespace
}  // namespace hapto::device
