// ideal_device.hpp: a simulated 3-DOF Cartesian haptic device with no kinematics.
//
// A point mass m on which the commanded force F (clipped to max_force_n), an optional
// viscous damping -b v and the operator's hand act:
//
//   m dv/dt = F + F_hand - b v,   F_hand = k_h (x_h(t) - x) + c_h (v_h(t) - v)
//
// integrated at a fixed internal step with the forces held over each step and the
// damping solved exactly (an exponential integrator: with no hand and a constant F it is
// exact to rounding, v(t) = F/b + (v0 - F/b) e^{-bt/m}). Virtual time (advance(dt)) or
// the monotonic clock. The device the engine is tested against where no mechanism
// should matter, and the proof that the engine needs none.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "hapto/device/haptic_device.hpp"
#include "hapto/device/sim/sim_plant.hpp"

namespace hapto::device {

struct IdealDeviceDef {
  double mass_kg = 0.1;            // the handle's mass m [kg]
  double damping_n_s_per_m = 0.0;  // b [N s/m]
  double max_force_n = 20.0;       // commands are clipped to this norm [N]
  bool virtual_time = true;
  double internal_rate_hz = 10000.0;                         // integration rate [Hz], >= 1 kHz
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();  // [m], frame D
  // the box it promises (no mechanism limits it: the hand can take it anywhere)
  Workspace workspace{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1)};
  double rate_hz = 1000.0;
};

// std::invalid_argument naming the field for a value out of range
void check(const IdealDeviceDef& def);

class IdealDevice final : public HapticDevice {
 public:
  explicit IdealDevice(IdealDeviceDef def = {});

  void open() override;
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }
  bool read(ToolSample& sample) noexcept override;
  bool write(const ToolCommand& command) noexcept override;
  bool write_zero() noexcept override;
  // virtual time: integrate dt seconds under the last command (false on real time)
  bool advance(double dt) noexcept override;
  const HapticCapabilities& capabilities() const noexcept override { return caps_; }

  // the operator's hand (sim_plant.hpp HandDef: stiffness, damping and a target over time;
  // its mass and the wrist and gripper parts are not used)
  void set_hand(const HandDef& hand) { hand_ = hand; }
  double time() const noexcept { return t_; }
  const Eigen::Vector3d& position() const noexcept { return x_; }
  const Eigen::Vector3d& velocity() const noexcept { return v_; }
  // the force being applied after the clip [N]
  const Eigen::Vector3d& applied_force() const noexcept { return f_; }
  std::uint64_t non_finite_commands() const noexcept { return non_finite_; }

 private:
  void integrate_to(double t) noexcept;
  Eigen::Vector3d hand_force() const;

  IdealDeviceDef def_;
  HapticCapabilities caps_;
  HandDef hand_;
  bool open_ = false;
  double t_ = 0.0;
  double wall_start_s_ = -1.0;
  std::uint32_t sequence_ = 0;
  std::uint64_t non_finite_ = 0;
  Eigen::Vector3d x_, v_ = Eigen::Vector3d::Zero(), f_ = Eigen::Vector3d::Zero();
};

}  // namespace hapto::device
