// sim_device.hpp: the simulated 7-DOF interface.
//
// The plant is the distributed-mass reference model (reference_model.hpp), not the
// point-mass model a controller compensates: full configuration-dependent mass matrix,
// gravity, viscous and Coulomb joint friction, motor torque limits, a first-order
// current-loop lag, encoder quantization, and optional capstan-cable compliance with
// backlash. It integrates at a fixed internal step (>= 10 kHz, RK4) and is
// deterministic for a given SimDef.
//
// Clock: in virtual time the caller advances the plant (advance(dt)), typically one
// haptic period per tick, faster than real time and bit-for-bit repeatable. In real
// time, read() first integrates up to the monotonic clock; a host too slow or stalled to
// keep up integrates at most max_catch_up_s per read and skips the rest of the gap (the
// plant holds its state across it, skipped_s() counts it), so a read's cost is bounded
// and a plant slower than real time cannot starve the haptic thread.
#pragma once

#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "hapto/core/clock.hpp"
#include "hapto/device/device.hpp"
#include "hapto/device/sim/sim_plant.hpp"

namespace hapto::device {

struct SimDef {
  bool virtual_time = true;
  WallClock wall_clock = &monotonic_seconds;  // what real time follows
  double internal_rate_hz = 10000.0;          // plant integration rate [Hz], >= 10 kHz
  double max_catch_up_s = 0.02;               // real time: most plant time one read integrates [s]
  PlantDef plant;                             // friction, lag, cable, limits (sim_plant.hpp)
  bool quantize_encoders = true;              // report angles in whole encoder counts
  Eigen::Vector3d start_position{0.0, 0.0, 0.0};  // [m]; zero: the workspace centre
};

class SimDevice final : public Device {
 public:
  explicit SimDevice(DeviceModel model, SimDef def = {});

  void open() override;
  void close() noexcept override;
  bool is_open() const noexcept override { return open_; }
  bool read(JointSample& sample) noexcept override;

  // virtual time: integrate the plant for dt seconds, holding the last command (returns
  // false, doing nothing, on real time)
  bool advance(double dt) noexcept override;
  double time() const noexcept { return plant_.time(); }
  // real time: plant time skipped, not integrated, because the host fell behind [s]
  double skipped_s() const noexcept { return skipped_s_; }

  // put the device at rest at p (frame D); false when p is unreachable
  bool place_at(const Eigen::Vector3d& p);

  // the operator (plant.hpp HandDef) and the Fig. 9 sensor fixture
  void set_hand(const HandDef& hand) { plant_.set_hand(hand); }
  void release_hand() { plant_.set_hand(HandDef{}); }
  void clamp_to_sensor(const Eigen::Vector3d& p, const SensorDef& sensor = {});
  void unclamp() { plant_.set_sensor(SensorDef{}); }
  // force the end effector exerts on the sensor, frame D [N]
  Eigen::Vector3d sensor_force() const { return plant_.sensor_force(); }

  const SimPlant& plant() const noexcept { return plant_; }
  SimPlant& plant() noexcept { return plant_; }

 protected:
  bool send(const JointCommand& command) noexcept override;

 private:
  SimDef def_;
  SimPlant plant_;
  bool open_ = false;
  std::uint32_t sequence_ = 0;
  double wall_start_s_ = 0.0;
  bool clock_started_ = false;
  double skipped_s_ = 0.0;
  // velocity estimate from quantized angles between reads
  Eigen::Vector3d last_alpha_q_ = Eigen::Vector3d::Zero();
  double last_read_t_ = -1.0;
};

// angle in whole encoder counts at the joint: counts per motor turn times the ratio
double quantize_angle(double angle, int counts_per_rev, double ratio) noexcept;

}  // namespace hapto::device
