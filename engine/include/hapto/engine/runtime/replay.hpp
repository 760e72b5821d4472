// replay.hpp: a recording played back through the same engine, in virtual time.
//
// The device is replaced by one that returns the recorded joint samples; the physics
// steps run in the recorded order against the recorded impulse sums, and each tick
// gets the body poses of the recorded step. The commands the engine sends are compared
// with the recorded ones bit for bit. Several hands replay in lockstep: each hand's ticks
// wait for the steps whose poses they had, each step for the ticks whose impulses it
// applied. Soft bodies step in the recorded order against the hand states of their
// recorded ticks, and each tick is handed the soft surface it held (a recording of
// version 4 or later; an older one on a scene with soft bodies is an InputError naming
// its version).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hapto/device/device.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/engine.hpp"

namespace hapto::engine {

// a joint-level device that plays recorded joint samples (virtual time; sends are kept,
// not sent): a recording of the delta replays through the same KinematicDevice
class ReplayDevice final : public device::Device {
 public:
  ReplayDevice(device::DeviceModel model, const std::vector<TickRecord>& ticks);
  void open() override { open_ = true; }
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }
  bool read(device::JointSample& sample) noexcept override;
  bool advance(double dt) noexcept override;
  std::size_t position() const noexcept { return next_; }

 protected:
  bool send(const device::JointCommand& command) noexcept override;

 private:
  const std::vector<TickRecord>& ticks_;
  std::size_t next_ = 0;
  bool open_ = true;
};

// a Cartesian device that plays recorded tool samples (a recording of a device without
// joints, such as the ideal device)
class ReplayToolDevice final : public device::HapticDevice {
 public:
  explicit ReplayToolDevice(const std::vector<TickRecord>& ticks);
  void open() override { open_ = true; }
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }
  bool read(device::ToolSample& sample) noexcept override;
  bool write(const device::ToolCommand&) noexcept override { return true; }
  bool write_zero() noexcept override { return true; }
  bool advance(double) noexcept override { return true; }
  const device::HapticCapabilities& capabilities() const noexcept override { return caps_; }

 private:
  const std::vector<TickRecord>& ticks_;
  device::HapticCapabilities caps_;
  std::size_t next_ = 0;
  bool open_ = true;
};

// one hand's comparison
struct ReplayHandResult {
  std::size_t ticks = 0;
  std::size_t mismatches = 0;        // ticks whose command differs in any bit
  std::size_t first_mismatch = 0;    // tick number of the first (0: none)
  double max_torque_difference = 0;  // a recording at the joints [N m]
  double max_force_difference = 0;   // a recording of a Cartesian device [N]
  // recorded ticks not compared: past a step no file (or not every hand's file) holds,
  // as when another hand's file was cut short
  std::size_t uncompared = 0;
};

// every hand's (the totals: ticks and mismatches summed, differences the largest, the
// first mismatch the first hand's that has one)
struct ReplayResult {
  std::size_t ticks = 0;
  std::size_t steps = 0;       // physics steps replayed (the rigid bodies', or the soft ones')
  std::size_t soft_steps = 0;  // of them, the soft world's (those the ticks' surfaces needed)
  std::size_t mismatches = 0;
  std::size_t first_mismatch = 0;
  std::size_t first_mismatch_hand = 0;
  double max_torque_difference = 0;
  double max_force_difference = 0;
  std::size_t uncompared = 0;
  std::vector<ReplayHandResult> hands;
};

// the device model the recording's device name stands for (sim, sim:FILE; others: the
// default model)
device::DeviceModel replay_device_model(const RecordingHeader& header);

ReplayResult replay(const SceneModel& scene, const Recording& recording, EngineDef def);

// a recording of several hands (read_recordings: hand i's stream i), through an engine of
// as many hands: every hand's ticks and the physics steps in the recorded order (each
// tick given the body poses of its recorded step, each step every hand's impulse sums of
// its recorded ticks, added as the engine adds them), every command compared bit for bit.
// std::invalid_argument when the scene's hands (1 + def.more_hands) are not the
// recording's; std::runtime_error when the recorded order cannot be followed (corrupt)
ReplayResult replay(const SceneModel& scene, const std::vector<Recording>& hands, EngineDef def);

}  // namespace hapto::engine
