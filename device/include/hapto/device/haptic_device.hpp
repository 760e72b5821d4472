// haptic_device.hpp: the Cartesian interface the engine speaks to every haptic device.
//
// This is the level every vendor SDK exposes (Force Dimension's DHD, OpenHaptics' HD, the
// Falcon's and Haply's APIs): the tool's position, orientation, velocity and gripper in,
// a force (and a torque or a gripper force where the device has them) out. Each device
// declares what it measures and what it can push (HapticCapabilities). The paper's delta
// is one such device, a KinematicDevice over its joints (kinematic_device.hpp); an ideal
// point mass (sim/ideal_device.hpp) is another; a vendor's SDK is wrapped in ~50 lines
// (examples/custom_device.cpp).
//
// read() and write() are called from the haptic tick: they never allocate, lock, throw
// or block longer than the device's own I/O. On any fault the engine calls write_zero().
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "hapto/device/device.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

// ToolSample::status bits beyond the joint-level StatusBits of device.hpp
inline constexpr std::uint32_t kStatusJointLimit = 1u << 6;  // an angle beyond its limits, or a
                                                             // joint rate no hand gives
inline constexpr std::uint32_t kStatusKinematics = 1u << 7;  // the joints give no pose (FK)
// a sample with any of these gives zero force
inline constexpr std::uint32_t kToolFaultBits =
    kStatusLinkFault | kStatusWatchdog | kStatusJointLimit | kStatusKinematics;

// what the device measured of its tool T, in its own frame D
struct ToolSample {
  double t = 0.0;                                      // device clock [s]
  std::uint32_t sequence = 0;                          // increments per sample
  std::uint32_t status = kStatusOk;                    // StatusBits and the bits above
  Eigen::Vector3d p_DT = Eigen::Vector3d::Zero();      // tool point [m]
  Eigen::Matrix3d R_DT = Eigen::Matrix3d::Identity();  // tool orientation
  Eigen::Vector3d v_DT = Eigen::Vector3d::Zero();      // tool point velocity [m/s]
  Eigen::Vector3d w_DT = Eigen::Vector3d::Zero();      // angular velocity [rad/s]
  double gripper_rad = 0.0;                            // gripper opening angle [rad]
  double gripper_rate_rad_per_s = 0.0;
};

// what the engine asks the device to do
struct ToolCommand {
  Eigen::Vector3d f_D = Eigen::Vector3d::Zero();    // force on the hand, frame D [N]
  Eigen::Vector3d tau_D = Eigen::Vector3d::Zero();  // torque on the hand [N m] (6-DOF output)
  double gripper_force_n = 0.0;                     // squeeze on the fingers, closing > 0 [N]
  // how much of its own weight a gravity-compensated device carries: 1, and a stop fades
  // it to 0 so the device is limp after it (devices without compensation ignore it)
  double weight_hold = 1.0;
};

// what a device measures and can push (CHAI3D-style, with units)
struct HapticCapabilities {
  std::string name;
  int dof_in = 3;                      // 3: position; 6: position and orientation
  bool gripper_in = false;             // measures a gripper angle
  int dof_out = 3;                     // 3: force; 6: force and torque
  bool gripper_out = false;            // pushes on the fingers
  Workspace workspace;                 // the box it promises in frame D [m]
  double max_force_n = 0.0;            // continuous force, weakest direction [N]
  double max_stiffness_n_per_m = 0.0;  // stable wall stiffness at rate_hz [N/m]
  double rate_hz = 1000.0;             // sample/command rate it is built for [Hz]
};

// a device with joints underneath: what it last read and sent there (traces, recordings)
struct JointTelemetry {
  JointSample sample;
  JointCommand sent;
};

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  HapticDevice(const HapticDevice&) = delete;
  HapticDevice& operator=(const HapticDevice&) = delete;

  // open/close the link; open throws std::runtime_error with a clear message
  virtual void open() = 0;
  virtual void close() noexcept = 0;
  virtual bool is_open() const noexcept = 0;

  // the newest sample; false when none could be had. A sample with kToolFaultBits set is
  // a fault: the engine sends write_zero() for it.
  virtual bool read(ToolSample& sample) noexcept = 0;
  // apply a command (the device limits it to what it can do); false when the link could
  // not take it
  virtual bool write(const ToolCommand& command) noexcept = 0;
  // no force, no torque, no weight held: every fault path
  virtual bool write_zero() noexcept = 0;

  // virtual-time devices advance their clock by dt here (one haptic period per tick) and
  // return true; devices on real time return false and the caller keeps the time
  virtual bool advance(double dt) noexcept {
    (void)dt;
    return false;
  }

  virtual const HapticCapabilities& capabilities() const noexcept = 0;
  // the joint level underneath, when there is one (nullptr for a Cartesian device)
  virtual const JointTelemetry* joints() const noexcept { return nullptr; }

 protected:
  HapticDevice() = default;
};

}  // namespace hapto::device
