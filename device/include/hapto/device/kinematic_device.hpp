// kinematic_device.hpp: the paper's delta as a Cartesian haptic device over its joints.
//
// The joint-level device underneath (the simulated plant, the serial link to the
// prototype, or your driver) speaks angles and torques; this turns them into the tool's
// pose and a force, with the paper's stages inside:
//
//   read:  joint sample -> limits and rates -> forward kinematics (delta + wrist) -> J,
//          v = J alpha_dot
//   write: tau = J^T F + G(alpha) (the lumped gravity model, eq. 9), gripper torque from
//          the finger force
//
// Faults become status bits on the tool sample (kStatusJointLimit, kStatusKinematics), so
// the engine above sees one Cartesian device, whatever the mechanism.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "hapto/device/device.hpp"
#include "hapto/device/haptic_device.hpp"
#include "hapto/device/model/gravity.hpp"

namespace hapto::device {

struct KinematicDeviceDef {
  bool gravity_compensation = true;  // tau += G(alpha), at once from the first command
  double gripper_lever_m = 0.02;     // finger force -> gripper sector torque [m]
  // joint rates beyond this are no hand's, nor any motor's (the delta7's motors would turn
  // at 57,000 rpm): a fault, like an angle beyond the joint limits [rad/s]
  double max_joint_rate_rad_per_s = 500.0;
};

class KinematicDevice final : public HapticDevice {
 public:
  // over a joint-level device that outlives this one; std::invalid_argument for a bad def
  explicit KinematicDevice(Device& joints, KinematicDeviceDef def = {});
  // owning the joint-level device
  explicit KinematicDevice(std::unique_ptr<Device> joints, KinematicDeviceDef def = {});

  void open() override { joints_.open(); }
  void close() noexcept override { joints_.close(); }
  bool is_open() const noexcept override { return joints_.is_open(); }
  bool read(ToolSample& sample) noexcept override;
  bool write(const ToolCommand& command) noexcept override;
  bool write_zero() noexcept override;
  bool advance(double dt) noexcept override { return joints_.advance(dt); }
  const HapticCapabilities& capabilities() const noexcept override { return caps_; }
  const JointTelemetry* joints() const noexcept override { return &telemetry_; }

  Device& joint_device() noexcept { return joints_; }
  const Device& joint_device() const noexcept { return joints_; }
  const LumpedGravity& gravity() const noexcept { return gravity_; }
  // the Jacobian of the latest valid sample (zero before one)
  const Eigen::Matrix3d& jacobian() const noexcept { return J_; }

 private:
  // the angles and rates of the sample within what the mechanism and a hand can give
  bool joints_plausible(const JointSample& s) const noexcept;

  std::unique_ptr<Device> owned_;
  Device& joints_;
  KinematicDeviceDef def_;
  HapticCapabilities caps_;
  LumpedGravity gravity_;
  JointTelemetry telemetry_;
  Eigen::Matrix3d J_ = Eigen::Matrix3d::Zero();
  bool pose_valid_ = false;  // J_ and the angles are those of a valid sample
};

// the capabilities of a delta from its joint-level device
HapticCapabilities kinematic_capabilities(const Device& joints);

}  // namespace hapto::device
