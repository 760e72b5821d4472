// replay.cpp: recorded samples in, recorded exchange order, commands compared.
#include "hapto/engine/runtime/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hapto/core/errors.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/model_io.hpp"

namespace hapto::engine {

namespace {

bool same_bits(const device::JointCommand& a, const device::JointCommand& b) {
  const double x[4] = {a.tau[0], a.tau[1], a.tau[2], a.gripper_tau};
  const double y[4] = {b.tau[0], b.tau[1], b.tau[2], b.gripper_tau};
  return std::memcmp(x, y, sizeof x) == 0;
}

bool same_bits(const device::ToolCommand& a, const device::ToolCommand& b) {
  const double x[8] = {a.f_D[0],   a.f_D[1],   a.f_D[2],          a.tau_D[0],
                       a.tau_D[1], a.tau_D[2], a.gripper_force_n, a.weight_hold};
  const double y[8] = {b.f_D[0],   b.f_D[1],   b.f_D[2],          b.tau_D[0],
                       b.tau_D[1], b.tau_D[2], b.gripper_force_n, b.weight_hold};
  return std::memcmp(x, y, sizeof x) == 0;
}

}  // namespace

ReplayToolDevice::ReplayToolDevice(const std::vector<TickRecord>& ticks) : ticks_(ticks) {
  caps_.name = "replay";
}

bool ReplayToolDevice::read(device::ToolSample& sample) noexcept {
  if (next_ >= ticks_.size()) {
    sample.status = device::kStatusLinkFault;
    return false;
  }
  sample = ticks_[next_++].tool;
  return true;
}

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
  // sim and sim:FILE name their model; any other device (serial, or a name this build does
  // not know) ran the built-in one
  device::DeviceSpec spec;
  try {
    spec = device::parse_device_spec(h.device, "recording", 0, 0, "device");
  } catch (const InputError&) {
    return device::default_device_model();
  }
  return device::device_model_of(spec);
}

ReplayResult replay(const SceneModel& scene, const Recording& rec, EngineDef def) {
  def.haptic.rate_hz = rec.header.haptic_rate_hz;
  def.physics.step_s = rec.header.physics_step_s;
  def.physics_enabled = rec.header.physics;
  def.frame_rate_hz = 0.0;
  // the device the recording was made on: at its joints, or Cartesian
  const bool cartesian = !rec.ticks.empty() && rec.ticks.front().cartesian;
  std::unique_ptr<ReplayDevice> joints;
  std::unique_ptr<ReplayToolDevice> tool;
  std::unique_ptr<Engine> engine_owner;
  if (cartesian) {
    tool = std::make_unique<ReplayToolDevice>(rec.ticks);
    engine_owner = std::make_unique<Engine>(scene, *tool, def);
  } else {
    joints = std::make_unique<ReplayDevice>(replay_device_model(rec.header), rec.ticks);
    engine_owner = std::make_unique<Engine>(scene, *joints, def);
  }
  Engine& engine = *engine_owner;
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
        loop.exchange().body_poses.write(poses);
      }
    }
    loop.tick();
    ++out.ticks;
    history[r.tick % kHistory] = loop.bodies().impulses();
    // the command, bit for bit
    if (cartesian) {
      const device::ToolCommand& sent = loop.last_command();
      if (!same_bits(sent, r.tool_sent)) {
        if (out.mismatches++ == 0) out.first_mismatch = r.tick;
        out.max_force_difference =
            std::max({out.max_force_difference, (sent.f_D - r.tool_sent.f_D).cwiseAbs().maxCoeff(),
                      std::abs(sent.gripper_force_n - r.tool_sent.gripper_force_n)});
      }
      continue;
    }
    const device::JointCommand& sent = joints->last_sent();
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
