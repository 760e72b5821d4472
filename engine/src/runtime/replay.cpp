// replay.cpp: recorded samples in, recorded exchange order, commands compared.
#include "hapto/engine/runtime/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/model_io.hpp"

namespace hapto::engine {

namespace {

bool same_bits(const device::JointCommand& a, const device::JointCommand& b) {
  const double x[4] = {a.tau[0], a.tau[1], a.tau[2], a.gripper_tau};
  const double y[4] = {b.tau[0], b.tau[1], b.tau[2], b.gripper_tau};
  return std::memcmp(x, y, sizeof x) == 0;
}

}  // namespace

ReplayDevice::ReplayDevice(device::DeviceModel model, const std::vector<TickRecord>& ticks)
    : Device(std::move(model)), ticks_(ticks) {}

bool ReplayDevice::read(device::JointSample& sample) noexcept {
  if (next_ >= ticks_.size()) {
    sample.status = device::kStatusLinkFault;
    return false;
  }
  sample = ticks_[next_++].sample;
  return true;
}

bool ReplayDevice::advance(double) noexcept { return true; }

bool ReplayDevice::send(const device::JointCommand&) noexcept { return true; }

device::DeviceModel replay_device_model(const RecordingHeader& h) {
  return device::device_model_of(device::parse_device_spec(h.device, "recording", 0, 0, "device"));
}

ReplayResult replay(const SceneModel& scene, const Recording& rec, EngineDef def) {
  def.haptic.rate_hz = rec.header.haptic_rate_hz;
  def.physics.step_s = rec.header.physics_step_s;
  def.physics_enabled = rec.header.physics;
  def.frame_rate_hz = 0.0;
  ReplayDevice device(replay_device_model(rec.header), rec.ticks);
  Engine engine(scene, device, def);
  HapticLoop& loop = engine.haptic();
  PhysicsWorld* physics = engine.physics();

  // the impulse sums of recent ticks, for the steps that read them
  constexpr std::size_t kHistory = 1u << 12;
  std::vector<BodyImpulses> history(kHistory);
  history[0] = loop.bodies().impulses();  // tick 0: nothing given yet
  BodyPoses poses;
  ReplayResult out;
  std::size_t next_step = 0;
  for (const TickRecord& r : rec.ticks) {
    // what happened between the previous tick and this one
    if (r.flags & kRecordWatchdogBefore) loop.trip_watchdog();
    if (r.flags & kRecordRampDown) loop.request_ramp_down();
    // the physics steps this tick's poses came from, each with the sums it applied
    while (physics && physics->steps() < r.poses_step && next_step < rec.steps.size()) {
      const StepRecord& s = rec.steps[next_step++];
      if (s.impulses_tick + kHistory <= r.tick) {
        throw std::runtime_error("replay: a physics step used impulses older than the history");
      }
      physics->step(&history[s.impulses_tick % kHistory]);
      ++out.steps;
      if (physics->steps() == r.poses_step) {
        physics->write_poses(poses);
        loop.bodies().poses_inbox().write(poses);
      }
    }
    loop.tick();
    ++out.ticks;
    history[r.tick % kHistory] = loop.bodies().impulses();
    // the command, bit for bit
    const device::JointCommand& sent = device.last_sent();
    if (!same_bits(sent, r.sent)) {
      if (out.mismatches++ == 0) out.first_mismatch = r.tick;
      out.max_torque_difference =
          std::max({out.max_torque_difference, (sent.tau - r.sent.tau).cwiseAbs().maxCoeff(),
                    std::abs(sent.gripper_tau - r.sent.gripper_tau)});
    }
  }
  return out;
}

}  // namespace hapto::engine
