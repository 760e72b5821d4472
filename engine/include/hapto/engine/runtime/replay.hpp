// replay.hpp: a recording played back through the same engine, in virtual time.
//
// The device is replaced by one that returns the recorded joint samples; the physics
// steps run in the recorded order against the recorded impulse sums, and each tick
// gets the body poses of the recorded step. The commands the engine sends are compared
// with the recorded ones bit for bit.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hapto/device/device.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/engine.hpp"

namespace hapto::engine {

// a device that plays recorded joint samples (virtual time; sends are kept, not sent)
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

struct ReplayResult {
  std::size_t ticks = 0;
  std::size_t steps = 0;
  std::size_t mismatches = 0;        // ticks whose command differs in any bit
  std::size_t first_mismatch = 0;    // tick number of the first (0: none)
  double max_torque_difference = 0;  // [N m]
};

// the device model the recording's device name stands for (sim, sim:FILE; others: the
// default model)
device::DeviceModel replay_device_model(const RecordingHeader& header);

ReplayResult replay(const SceneModel& scene, const Recording& recording, EngineDef def);

}  // namespace hapto::engine
