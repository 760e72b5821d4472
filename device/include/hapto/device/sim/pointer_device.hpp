// pointer_device.hpp: a 3-DOF Cartesian device moved by a pointer (the mouse of `hapto view`).
//
// The tool goes where set_target() last put it, at no more than max_speed_m_per_s (a hand
// moving a handle, not a jump the runaway guard would stop), and stays inside the workspace
// box. It pushes nothing: the force the engine commands is kept and reported (last_force())
// so it can be drawn, as a real device would have pushed it. The device knows no window:
// any thread sets the target, lock-free for the haptic thread that reads it (a sequence
// lock: a read that overlaps a write keeps the previous target). Wall clock, or virtual
// time (advance(dt)) for tests.
#pragma once

#include <atomic>
#include <cstdint>

#include <Eigen/Core>

#include "hapto/device/haptic_device.hpp"

namespace hapto::device {

struct PointerDeviceDef {
  // the box the tool stays in, frame D [m] (hapto view: the scene device's workspace)
  Workspace workspace{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1)};
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();  // [m], frame D (clamped)
  double max_speed_m_per_s = 1.0;  // how fast the tool follows the target [m/s]
  double max_force_n = 20.0;       // what the drawn force is reported against [N]
  double rate_hz = 1000.0;
  bool virtual_time = false;
};

// std::invalid_argument naming the field for a value out of range
void check(const PointerDeviceDef& def);

class PointerDevice final : public HapticDevice {
 public:
  explicit PointerDevice(PointerDeviceDef def = {});

  void open() override;
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }
  bool read(ToolSample& sample) noexcept override;
  bool write(const ToolCommand& command) noexcept override;
  bool write_zero() noexcept override;
  bool advance(double dt) noexcept override;
  const HapticCapabilities& capabilities() const noexcept override { return caps_; }

  // where the tool should go, frame D [m] (clamped to the workspace; non-finite ignored).
  // Any thread; writers take turns, the reader never waits.
  void set_target(const Eigen::Vector3d& p_D) noexcept;
  Eigen::Vector3d target() const noexcept;
  // the tool's position (the haptic thread's, published), frame D [m]: any thread
  Eigen::Vector3d position() const noexcept;
  // the force last commanded, frame D [N] (not pushed: there is no motor): any thread
  Eigen::Vector3d last_force() const noexcept;
  // the point of the workspace box nearest p_D
  Eigen::Vector3d clamp(const Eigen::Vector3d& p_D) const noexcept;

 private:
  struct Vec3Atomic {
    std::atomic<double> x{0.0}, y{0.0}, z{0.0};
    void store(const Eigen::Vector3d& v) noexcept;
    Eigen::Vector3d load() const noexcept;
  };
  bool read_target(Eigen::Vector3d& out) const noexcept;
  void move_to(double t) noexcept;

  PointerDeviceDef def_;
  HapticCapabilities caps_;
  bool open_ = false;
  // the target: a sequence lock (odd while written) and a flag writers take turns on
  std::atomic<std::uint32_t> seq_{0};
  std::atomic_flag writing_ = ATOMIC_FLAG_INIT;
  Vec3Atomic target_;
  // the haptic thread's
  Eigen::Vector3d goal_, x_, v_ = Eigen::Vector3d::Zero();
  double t_ = 0.0, t_moved_ = 0.0, wall_start_s_ = 0.0;
  std::uint32_t sequence_ = 0;
  // published for other threads
  Vec3Atomic position_, force_;
};

}  // namespace hapto::device
