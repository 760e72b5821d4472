// device.hpp: the one interface through which the engine talks to every haptic device.
//
// A device is named by a string: "sim", "sim:FILE.yaml" (the simulated interface of a
// model file) or "serial:/dev/ttyACM0" (the paper's prototype, or the firmware emulator,
// over the framed protocol of docs/protocol.md). open_device() parses the name.
//
// read() and write() are called from the haptic tick: they never allocate, lock, throw
// or block longer than the device's own I/O. Commands pass through write(), which
// saturates them to the model's torque limits and turns NaN/Inf into zero torque,
// counting both, before the device-specific send().
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "hapto/device/model/model.hpp"

namespace hapto::device {

// bits of JointSample::status and of the device's fault state
enum StatusBits : std::uint32_t {
  kStatusOk = 0,
  kStatusLinkFault = 1u << 0,   // link closed, CRC or framing errors beyond tolerance
  kStatusStale = 1u << 1,       // no new sample since the last read
  kStatusWatchdog = 1u << 2,    // the device side zeroed torque: no valid command in time
  kStatusSaturated = 1u << 3,   // the last command was clipped to the torque limits
  kStatusBadCommand = 1u << 4,  // the last command had NaN/Inf and was replaced by zero
  kStatusClamped = 1u << 5,     // simulated device: end effector in the sensor fixture
};

// one sample of every joint, as the device measured it
struct JointSample {
  double t = 0.0;                                       // device clock [s]
  std::uint32_t sequence = 0;                           // increments per sample
  std::uint32_t status = kStatusOk;                     // StatusBits
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();      // delta joints [rad]
  Eigen::Vector3d alpha_dot = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();      // theta_x, theta_y, theta_z [rad]
  Eigen::Vector3d wrist_dot = Eigen::Vector3d::Zero();  // [rad/s]
  double gripper = 0.0;                                 // gripper angle [rad]
  double gripper_dot = 0.0;                             // [rad/s]
};

// torques to apply, at the joints (not at the motors)
struct JointCommand {
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();  // delta joints [N m]
  double gripper_tau = 0.0;                       // gripper sector [N m]
};

// static capabilities (CHAI3D-style, with units)
struct DeviceCapabilities {
  std::string name;
  Workspace workspace;                 // promised box in frame D [m]
  double max_force_n = 0.0;            // continuous force at the workspace centre, weakest axis [N]
  double max_stiffness_n_per_m = 0.0;  // stable wall stiffness at rate_hz (see docs) [N/m]
  double joint_torque_nominal_nm = 0.0;  // continuous joint torque [N m]
  double joint_torque_peak_nm = 0.0;     // peak joint torque [N m]
  double gripper_torque_nominal_nm = 0.0;
  double gripper_torque_peak_nm = 0.0;
  double rate_hz = 1000.0;  // sample/command rate the device is built for [Hz]
};

// what the host-side guard counted
struct CommandCounters {
  std::uint64_t commands = 0;
  std::uint64_t saturated = 0;   // commands clipped to the torque limit
  std::uint64_t non_finite = 0;  // commands with NaN/Inf, sent as zero torque
};

class Device {
 public:
  virtual ~Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // open/close the link; open throws std::runtime_error with a clear message
  virtual void open() = 0;
  virtual void close() noexcept = 0;
  virtual bool is_open() const noexcept = 0;

  // the newest sample; false when none could be had (sample.status says why)
  virtual bool read(JointSample& sample) noexcept = 0;

  // saturate, sanitise, count, then send; false when the link could not take it
  bool write(const JointCommand& command) noexcept;

  // zero torque on every joint, bypassing nothing: used on every fault path
  bool write_zero() noexcept { return write(JointCommand{}); }

  // virtual-time devices advance their clock by dt here (one haptic period per tick) and
  // return true; devices on real time return false and the caller keeps the time
  virtual bool advance(double dt) noexcept {
    (void)dt;
    return false;
  }

  const DeviceModel& model() const noexcept { return model_; }
  const DeviceCapabilities& capabilities() const noexcept { return caps_; }
  const CommandCounters& command_counters() const noexcept { return counters_; }
  // the command as it left the host after the guard
  const JointCommand& last_sent() const noexcept { return last_sent_; }

 protected:
  explicit Device(DeviceModel model);
  virtual bool send(const JointCommand& command) noexcept = 0;

 private:
  DeviceModel model_;
  DeviceCapabilities caps_;
  CommandCounters counters_;
  JointCommand last_sent_;
};

// the guard of write(): clip to +-limit, NaN/Inf -> all zero; returns the status bits
std::uint32_t sanitize_command(const JointCommand& in, double joint_limit_nm,
                               double gripper_limit_nm, JointCommand& out) noexcept;

// capabilities derived from a model (workspace, continuous force at the centre, ...)
DeviceCapabilities capabilities_of(const DeviceModel& model, const std::string& name);

// "sim", "sim:FILE", "serial:PATH"; throws hapto::InputError naming the string for a bad
// name and std::runtime_error when the device cannot be opened
std::unique_ptr<Device> open_device(const std::string& name);

}  // namespace hapto::device
