// kinematic_device_test.cpp: the delta as a Cartesian device over its joints.
//
//   joints (alpha, wrist, gripper) --FK--> tool p, R;  v = J alpha_dot,  w from the wrist
//   force F on the hand          --------> tau = J^T F + G(alpha),  gripper = lever * f
//
// Expected properties: the tool point is FK of the angles; its velocity agrees with a
// finite difference of FK along the joint rates, the angular velocity with the rotation
// the wrist rates give over a short step (Pinocchio-style finite-difference checks); the
// torque does the force's virtual work (tau . alpha_dot = F . v, compensation off); with
// compensation on and no force the torque is G(alpha), scaled by weight_hold; an angle
// beyond its limits or a rate no hand gives is kStatusJointLimit and the next write sends
// zero torque; a failed read is a failed read.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/model/wrist.hpp"

namespace hapto::device {
namespace {

// a joint-level device that reports the sample it is given and keeps what it is sent
class GivenJoints final : public Device {
 public:
  GivenJoints() : Device(default_device_model()) {}
  void open() override {}
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(JointSample& s) noexcept override {
    s = sample;
    return read_ok;
  }
  JointSample sample;
  bool read_ok = true;

 protected:
  bool send(const JointCommand&) noexcept override { return true; }
};

JointSample moving_sample() {
  const DeviceModel& m = default_device_model();
  JointSample s;
  s.t = 0.5;
  s.alpha = inverse_kinematics(m.geometry, m.workspace.centre + Eigen::Vector3d(0.01, -0.02, 0.015))
                .alpha;
  s.alpha_dot = {0.3, -0.2, 0.5};
  s.wrist = {0.2, -0.3, 0.4};
  s.wrist_dot = {1.0, 0.5, -0.7};
  s.gripper = 0.3;
  s.gripper_dot = 0.1;
  return s;
}

TEST(KinematicDevice, TheToolIsForwardKinematicsAndItsVelocityAFiniteDifference) {
  GivenJoints joints;
  joints.sample = moving_sample();
  KinematicDevice dev(joints);
  ToolSample t;
  ASSERT_TRUE(dev.read(t));
  ASSERT_EQ(t.status & kToolFaultBits, 0u);
  const DeltaGeometry& g = joints.model().geometry;
  const JointSample& s = joints.sample;
  EXPECT_LE((t.p_DT - forward_kinematics(g, s.alpha).p).norm(), 1e-12);
  // v: central difference of FK along alpha_dot
  const double h = 1e-6;
  const Eigen::Vector3d v_fd = (forward_kinematics(g, s.alpha + h * s.alpha_dot).p -
                                forward_kinematics(g, s.alpha - h * s.alpha_dot).p) /
                               (2 * h);
  EXPECT_LE((t.v_DT - v_fd).norm(), 1e-6 * v_fd.norm());
  // w: R(theta + theta_dot dt) = exp([w] dt) R(theta) to O(dt^2)
  const double dt = 1e-5;
  const Eigen::Matrix3d R_next = wrist_rotation(s.wrist + dt * s.wrist_dot);
  const Eigen::Matrix3d R_pred =
      Eigen::AngleAxisd(t.w_DT.norm() * dt, t.w_DT.normalized()).toRotationMatrix() *
      wrist_rotation(s.wrist);
  EXPECT_LE((R_next - R_pred).norm(), 1e-8);
  EXPECT_LE((t.R_DT - wrist_rotation(s.wrist)).norm(), 1e-15);
  EXPECT_EQ(t.gripper_rad, s.gripper);
  EXPECT_TRUE(dev.capabilities().gripper_in && dev.capabilities().gripper_out);
  EXPECT_EQ(dev.capabilities().dof_out, 3);
}

TEST(KinematicDevice, TheTorqueDoesTheForcesVirtualWork) {
  GivenJoints joints;
  joints.sample = moving_sample();
  KinematicDeviceDef def;
  def.gravity_compensation = false;
  KinematicDevice dev(joints, def);
  ToolSample t;
  ASSERT_TRUE(dev.read(t));
  ToolCommand c;
  c.f_D = {0.7, -1.1, 2.3};
  c.gripper_force_n = 4.0;
  ASSERT_TRUE(dev.write(c));
  const JointCommand& sent = joints.last_sent();
  EXPECT_NEAR(sent.tau.dot(joints.sample.alpha_dot), c.f_D.dot(t.v_DT), 1e-12);
  EXPECT_NEAR(sent.gripper_tau, 4.0 * def.gripper_lever_m, 1e-15);
  EXPECT_EQ(dev.joints()->sent.tau, sent.tau);
}

TEST(KinematicDevice, WithoutForceItHoldsItsWeightScaledByWeightHold) {
  GivenJoints joints;
  joints.sample = moving_sample();
  KinematicDevice dev(joints);
  ToolSample t;
  ASSERT_TRUE(dev.read(t));
  const Eigen::Vector3d G = dev.gravity().torque(joints.sample.alpha, dev.jacobian());
  ASSERT_GT(G.norm(), 0.1);
  dev.write(ToolCommand{});
  EXPECT_LE((joints.last_sent().tau - G).norm(), 1e-12);
  ToolCommand half;
  half.weight_hold = 0.5;
  dev.write(half);
  EXPECT_LE((joints.last_sent().tau - 0.5 * G).norm(), 1e-12);
  dev.write_zero();
  EXPECT_TRUE(joints.last_sent().tau.isZero(0.0));
}

TEST(KinematicDevice, AnglesBeyondTheLimitsAndRatesNoHandGivesAreFaults) {
  GivenJoints joints;
  KinematicDevice dev(joints);
  ToolSample t;
  const auto status_of = [&](const JointSample& s) {
    joints.sample = s;
    EXPECT_TRUE(dev.read(t));
    return t.status;
  };
  EXPECT_EQ(status_of(moving_sample()) & kToolFaultBits, 0u);
  const JointLimits& lim = joints.model().limits;
  JointSample s = moving_sample();
  s.wrist.x() = lim.wrist_max.x() + 0.2;
  EXPECT_TRUE(status_of(s) & kStatusJointLimit);
  s = moving_sample();
  s.alpha.y() = lim.alpha_max + 0.2;
  EXPECT_TRUE(status_of(s) & kStatusJointLimit);
  s = moving_sample();
  s.alpha_dot.z() = 600.0;
  EXPECT_TRUE(status_of(s) & kStatusJointLimit);
  s = moving_sample();
  s.gripper_dot = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(status_of(s) & kStatusJointLimit);
  // a write after a faulted read sends zero torque, whatever it asks
  ToolCommand c;
  c.f_D = {5.0, 0.0, 0.0};
  dev.write(c);
  EXPECT_TRUE(joints.last_sent().tau.isZero(0.0));
  // a failed read
  joints.read_ok = false;
  EXPECT_FALSE(dev.read(t));
}

TEST(KinematicDevice, ABadDefIsRefused) {
  GivenJoints joints;
  KinematicDeviceDef def;
  def.max_joint_rate_rad_per_s = 0.0;
  EXPECT_THROW(KinematicDevice(joints, def), std::invalid_argument);
}

}  // namespace
}  // namespace hapto::device
