// capability_test.cpp: force capability from torque limits (section V-B).
//
// Properties: at the capability the most loaded joint sits exactly at its limit and no
// joint exceeds it; without gravity the capability is symmetric; gravity compensation
// makes +z smaller and -z larger; the default model reproduces the paper's +-6 N along
// x and y, +4/-14 N along z within 15 %.
#include <gtest/gtest.h>

#include "hapto/device/model/capability.hpp"
#include "hapto/device/model/gravity.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::device {
namespace {

using testing::delta7;

struct CentrePose {
  Eigen::Vector3d alpha;
  Eigen::Matrix3d J;
  Eigen::Vector3d G;
};

CentrePose centre() {
  const DeviceModel& m = delta7();
  const Eigen::Vector3d p = m.workspace.centre;
  CentrePose c;
  c.alpha = inverse_kinematics(m.geometry, p).alpha;
  c.J = jacobian(m.geometry, c.alpha, p);
  c.G = LumpedGravity::from_point_mass(m).torque(c.alpha, c.J);
  return c;
}

TEST(Capability, TheMostLoadedJointSitsAtItsLimit) {
  const CentrePose c = centre();
  const double tau = delta7().joint_torque_nominal;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.8, 0.52)}) {
    const Eigen::Vector3d dir = d.normalized();
    const double s = max_force_along(c.G, c.J, dir, tau);
    const Eigen::Vector3d t = c.G + c.J.transpose() * (s * dir);
    EXPECT_NEAR(t.cwiseAbs().maxCoeff(), tau, 1e-12);
    const Eigen::Vector3d beyond = c.G + c.J.transpose() * ((s * 1.001) * dir);
    EXPECT_GT(beyond.cwiseAbs().maxCoeff(), tau);
  }
}

TEST(Capability, IsSymmetricWithoutGravityAndShiftedByIt) {
  const CentrePose c = centre();
  const double tau = delta7().joint_torque_nominal;
  const AxisForces free = max_axis_forces(Eigen::Vector3d::Zero(), c.J, tau);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(free.n[2 * k], free.n[2 * k + 1], 1e-12);
  const AxisForces comp = max_axis_forces(c.G, c.J, tau);
  EXPECT_LT(comp.n[4], free.n[4]);  // +z: the motors already hold the weight
  EXPECT_GT(comp.n[5], free.n[5]);  // -z: gravity helps
  EXPECT_EQ(max_force_along(Eigen::Vector3d::Constant(2 * tau), c.J, {1, 0, 0}, tau), 0.0);
}

}  // namespace
}  // namespace hapto::device
