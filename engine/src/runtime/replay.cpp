// replay.cpp: recorded samples in, recorded exchange order, commands compared.
//
// Soft bodies: the soft world steps lazily, in the recorded order, when a tick needs the
// surface of a step not run yet (each step against the hand states of its recorded ticks);
// each step's surfaces and contact models queue per hand and channel, and each tick is
// handed, before it runs, the surface its recording says it held.
#include "hapto/engine/runtime/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <stdexcept>

#include "hapto/core/errors.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/soft_world.hpp"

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

namespace {

// the recent history a replay keeps: impulse sums per tick, body poses per step
constexpr std::size_t kHistory = 1u << 12;
constexpr std::size_t kPoseHistory = 1u << 10;

// a soft body's surface after one of its steps, not handed to a hand yet: its publication
// on the channel (as the physics thread counts them), the body's step, the surface and the
// hand's contact model then
struct QueuedSurface {
  std::uint64_t publication = 0;
  std::uint64_t step = 0;
  std::vector<Eigen::Vector3d> surface;
  SoftContactModel contact;
};

// one hand of a replay: its recorded stream, the device playing it, where it is
struct ReplayHand {
  const Recording* rec = nullptr;
  bool cartesian = false;
  std::unique_ptr<ReplayDevice> joints;
  std::unique_ptr<ReplayToolDevice> tool;
  std::unique_ptr<device::KinematicDevice> kinematic;  // over joints
  device::HapticDevice* device = nullptr;
  HapticLoop* loop = nullptr;
  std::vector<BodyImpulses> history = std::vector<BodyImpulses>(kHistory);
  std::size_t next = 0;          // the next tick record
  std::uint64_t last_tick = 0;   // the tick number last run (0: none)
  std::uint64_t poses_step = 0;  // the step whose poses its mailbox holds
  // soft bodies: the state each tick published (by tick), the next surface record, and per
  // channel the surfaces queued, the publications made and the one handed over
  std::vector<HapticState> states;
  std::size_t next_surface = 0;
  std::vector<std::deque<QueuedSurface>> queued;
  std::vector<std::uint64_t> published;
  std::vector<std::uint64_t> held;
  ReplayHandResult result;
  bool done() const { return next >= rec->ticks.size(); }
};

// the soft world's side of a replay
struct SoftReplay {
  SoftWorld* world = nullptr;
  std::size_t next = 0;             // soft steps run (the next step record)
  std::size_t count = 0;            // the step records every file holds
  std::vector<HapticState> inputs;  // each hand's state for a step (work)
};

enum class Wait { kNone, kBlocked, kPast };  // ready; another hand first; past the records

// the next soft step, once every hand has run the tick whose state it read; its surfaces
// queued for every hand
Wait soft_step(SoftReplay& soft, std::vector<ReplayHand>& hands) {
  if (soft.next >= soft.count) return Wait::kPast;
  for (std::size_t i = 0; i < hands.size(); ++i) {
    const std::uint64_t t = hands[i].rec->steps[soft.next].state_tick;
    if (t > hands[i].last_tick) return hands[i].done() ? Wait::kPast : Wait::kBlocked;
    if (t + kHistory <= hands[i].last_tick) {
      throw InputError(hands[i].rec->path, 0, 0, "steps",
                       "soft step " + std::to_string(soft.next + 1) +
                           " read the hand state of tick " + std::to_string(t) +
                           ", older than the " + std::to_string(kHistory) +
                           " ticks a replay keeps (a corrupt recording)");
    }
    soft.inputs[i] = hands[i].states[t % kHistory];
  }
  soft.world->step(soft.inputs.data(), soft.inputs.size());
  ++soft.next;
  for (std::size_t i = 0; i < hands.size(); ++i) {
    ReplayHand& h = hands[i];
    const auto& channels = h.loop->exchange().soft;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const auto body = static_cast<std::size_t>(channels[c]->body);
      if (!soft.world->stepped(body)) continue;
      h.queued[c].push_back({++h.published[c], soft.world->body(body).steps(),
                             soft.world->surface_W(body), soft.world->contact_model(body, i)});
    }
  }
  return Wait::kNone;
}

// before hand hi's tick r: every soft surface its recording says it held by then, produced
// (soft steps run as needed) and handed to its channel
Wait hand_surfaces(std::size_t hi, std::vector<ReplayHand>& hands, const TickRecord& r,
                   SoftReplay& soft) {
  ReplayHand& h = hands[hi];
  const std::vector<SurfaceRecord>& records = h.rec->surfaces;
  const auto& channels = h.loop->exchange().soft;
  const auto corrupt = [&](const SurfaceRecord& f, const std::string& what) {
    return InputError(h.rec->path, 0, 0, "soft",
                      "tick " + std::to_string(f.tick) + " held publication " +
                          std::to_string(f.publication) + " of soft channel " +
                          std::to_string(f.channel) + ", " + what);
  };
  std::size_t k = h.next_surface;
  for (; k < records.size() && records[k].tick <= r.tick; ++k) {
    const SurfaceRecord& f = records[k];
    if (f.channel >= channels.size()) {
      throw corrupt(f, "but the scene has " + std::to_string(channels.size()) +
                           " soft bodies felt (a recording of another scene, or corrupt)");
    }
    while (h.published[f.channel] < f.publication) {
      const Wait w = soft_step(soft, hands);
      if (w != Wait::kNone) return w;
    }
  }
  for (; h.next_surface < k; ++h.next_surface) {
    const SurfaceRecord& f = records[h.next_surface];
    if (f.publication == h.held[f.channel]) continue;
    std::deque<QueuedSurface>& q = h.queued[f.channel];
    while (!q.empty() && q.front().publication < f.publication) q.pop_front();
    if (q.empty() || q.front().publication != f.publication) {
      throw corrupt(f, "which the soft steps never published (a corrupt recording)");
    }
    SoftSurfaceChannel& channel = *channels[f.channel];
    SoftSurfaceSlot& slot = channel.surfaces.back();
    if (!slot.bvh || !slot.bvh->refit(q.front().surface)) {
      throw corrupt(f, "whose surface does not refit (a corrupt recording)");
    }
    slot.step = q.front().step;
    slot.publication = f.publication;
    slot.contact = q.front().contact;
    channel.surfaces.publish();
    h.held[f.channel] = f.publication;
  }
  return Wait::kNone;
}

// the recorded tick: flags, the poses of its step, the tick, its command compared
void replay_tick(ReplayHand& h, const TickRecord& r, const std::vector<BodyPoses>& poses,
                 const PhysicsWorld* physics) {
  if (r.flags & kRecordWatchdogBefore) h.loop->trip_watchdog();
  if (r.flags & kRecordRampDown) h.loop->request_ramp_down();
  if (physics && r.poses_step != h.poses_step && r.poses_step <= physics->steps()) {
    if (r.poses_step + kPoseHistory <= physics->steps()) {
      throw std::runtime_error("replay: a tick used body poses older than the history");
    }
    h.loop->exchange().body_poses.write(poses[r.poses_step % kPoseHistory]);
    h.poses_step = r.poses_step;
  }
  h.loop->tick();
  ++h.next;
  h.last_tick = r.tick;
  ++h.result.ticks;
  h.history[r.tick % kHistory] = h.loop->bodies().impulses();
  if (!h.states.empty()) {
    HapticState st;
    if (h.loop->exchange().state.read(st)) h.states[st.tick % kHistory] = st;
  }
  ReplayHandResult& out = h.result;
  if (h.cartesian) {
    const device::ToolCommand& sent = h.loop->last_command();
    if (!same_bits(sent, r.tool_sent)) {
      if (out.mismatches++ == 0) out.first_mismatch = r.tick;
      out.max_force_difference =
          std::max({out.max_force_difference, (sent.f_D - r.tool_sent.f_D).cwiseAbs().maxCoeff(),
                    std::abs(sent.gripper_force_n - r.tool_sent.gripper_force_n)});
    }
    return;
  }
  const device::JointCommand& sent = h.joints->last_sent();
  if (!same_bits(sent, r.sent)) {
    if (out.mismatches++ == 0) out.first_mismatch = r.tick;
    out.max_torque_difference =
        std::max({out.max_torque_difference, (sent.tau - r.sent.tau).cwiseAbs().maxCoeff(),
                  std::abs(sent.gripper_tau - r.sent.gripper_tau)});
  }
}

ReplayResult replay_hands(const SceneModel& scene, const std::vector<const Recording*>& recs,
                          EngineDef def) {
  if (recs.empty() || recs.size() != def.more_hands.size() + 1) {
    throw std::invalid_argument("replay: " + std::to_string(recs.size()) +
                                " recorded hands for a scene of " +
                                std::to_string(def.more_hands.size() + 1));
  }
  // soft bodies: a recording before version 4 holds neither their steps' hand states nor
  // the surfaces each tick held
  for (const Recording* r : recs) {
    if (!scene.soft.empty() && r->header.version < 4) {
      throw InputError(r->path, 0, 0, "version",
                       std::to_string(r->header.version) +
                           ": a recording of this version holds no soft steps, and the scene "
                           "has soft bodies (" +
                           scene.soft.front()->name + "): record it again");
    }
  }
  const RecordingHeader& head = recs.front()->header;
  def.haptic.rate_hz = head.haptic_rate_hz;
  def.physics.step_s = head.physics_step_s;
  def.physics_enabled = head.physics;
  def.frame_rate_hz = 0.0;
  // each hand's device as recorded: at its joints (through the same KinematicDevice the
  // run made), or Cartesian
  std::vector<ReplayHand> hands(recs.size());
  std::vector<device::HapticDevice*> devices;
  for (std::size_t i = 0; i < recs.size(); ++i) {
    ReplayHand& h = hands[i];
    h.rec = recs[i];
    h.cartesian = !h.rec->ticks.empty() && h.rec->ticks.front().cartesian;
    if (h.cartesian) {
      h.tool = std::make_unique<ReplayToolDevice>(h.rec->ticks);
      h.device = h.tool.get();
    } else {
      h.joints = std::make_unique<ReplayDevice>(replay_device_model(h.rec->header), h.rec->ticks);
      h.kinematic = std::make_unique<device::KinematicDevice>(
          *h.joints, kinematic_def_of(i == 0 ? def.haptic : def.more_hands[i - 1]));
      h.device = h.kinematic.get();
    }
    devices.push_back(h.device);
  }
  Engine engine(scene, devices, def);
  PhysicsWorld* physics = engine.physics();
  std::vector<BodyPoses> poses(physics ? kPoseHistory : 0);
  if (physics) physics->write_poses(poses[0]);
  for (std::size_t i = 0; i < hands.size(); ++i) {
    hands[i].loop = &engine.haptic(i);
    hands[i].history[0] = hands[i].loop->bodies().impulses();  // tick 0: nothing given yet
  }
  // the steps every file holds
  std::size_t step_count = physics ? recs.front()->steps.size() : 0;
  for (const Recording* r : recs) step_count = std::min(step_count, r->steps.size());
  // the soft world, stepped when a tick needs it
  SoftReplay soft;
  soft.world = engine.soft();
  if (soft.world) {
    soft.count = recs.front()->steps.size();
    for (const Recording* r : recs) soft.count = std::min(soft.count, r->steps.size());
    soft.inputs.resize(hands.size());
    for (ReplayHand& h : hands) {
      h.states.resize(kHistory);  // (tick 0: the state before any tick)
      h.queued.resize(h.loop->exchange().soft.size());
      h.published.assign(h.loop->exchange().soft.size(), 0);
      h.held.assign(h.loop->exchange().soft.size(), 0);  // the rest surfaces
    }
  }

  ReplayResult out;
  std::size_t next_step = 0;
  BodyImpulses sums;
  const auto all_done = [&] {
    for (const ReplayHand& h : hands)
      if (!h.done()) return false;
    return true;
  };
  while (!all_done()) {
    bool progressed = false;
    // every hand's ticks up to one that needs a step not taken yet; one that needs a step
    // past the last there is ends that hand's comparison (the rest are not compared)
    for (std::size_t i = 0; i < hands.size(); ++i) {
      ReplayHand& h = hands[i];
      while (!h.done()) {
        const TickRecord& r = h.rec->ticks[h.next];
        const std::size_t soft_before = soft.next;
        Wait wait = Wait::kNone;
        if (physics && r.poses_step > physics->steps()) {
          wait = next_step < step_count ? Wait::kBlocked : Wait::kPast;
        } else if (soft.world) {
          wait = hand_surfaces(i, hands, r, soft);  // (may run soft steps)
        }
        progressed = progressed || soft.next != soft_before;
        if (wait == Wait::kBlocked) break;
        if (wait == Wait::kPast) {
          h.result.uncompared = h.rec->ticks.size() - h.next;
          h.next = h.rec->ticks.size();
          progressed = true;
          break;
        }
        replay_tick(h, r, poses, physics);
        progressed = true;
      }
    }
    if (next_step >= step_count) {
      if (progressed) continue;
      if (!all_done()) {
        throw InputError(recs.front()->path, 0, 0, "steps",
                         "the recorded ticks and soft steps wait on each other (a corrupt "
                         "recording)");
      }
      break;
    }
    // the next step, once every hand has run the tick whose sums it applied
    bool ready = true;
    for (std::size_t i = 0; i < hands.size(); ++i) {
      const std::uint64_t t = hands[i].rec->steps[next_step].impulses_tick;
      if (t > hands[i].last_tick) {
        ready = false;
        if (hands[i].done()) step_count = next_step;  // that tick was never recorded
      } else if (t + kHistory <= hands[i].last_tick) {
        throw std::runtime_error("replay: a physics step used impulses older than the history");
      }
    }
    if (next_step >= step_count) continue;
    if (!ready) {
      if (!progressed) {
        throw std::runtime_error(
            "replay: the recorded ticks and steps wait on each other (a corrupt recording)");
      }
      continue;
    }
    // the sums as the engine adds them: the first hand's, then each other's
    sums = hands[0].history[recs[0]->steps[next_step].impulses_tick % kHistory];
    for (std::size_t i = 1; i < hands.size(); ++i) {
      const BodyImpulses& s = hands[i].history[recs[i]->steps[next_step].impulses_tick % kHistory];
      sums.count = std::max(sums.count, s.count);
      for (int b = 0; b < s.count; ++b) {
        sums.linear[static_cast<std::size_t>(b)] += s.linear[static_cast<std::size_t>(b)];
        sums.angular[static_cast<std::size_t>(b)] += s.angular[static_cast<std::size_t>(b)];
      }
    }
    physics->step(&sums);
    physics->write_poses(poses[physics->steps() % kPoseHistory]);
    ++next_step;
    ++out.steps;
  }
  out.soft_steps = soft.next;
  out.steps = std::max(out.steps, soft.next);
  for (std::size_t i = 0; i < hands.size(); ++i) {
    const ReplayHandResult& h = hands[i].result;
    out.ticks += h.ticks;
    if (h.mismatches > 0 && out.mismatches == 0) {
      out.first_mismatch = h.first_mismatch;
      out.first_mismatch_hand = i;
    }
    out.mismatches += h.mismatches;
    out.max_torque_difference = std::max(out.max_torque_difference, h.max_torque_difference);
    out.max_force_difference = std::max(out.max_force_difference, h.max_force_difference);
    out.uncompared += h.uncompared;
    out.hands.push_back(h);
  }
  return out;
}

}  // namespace

ReplayResult replay(const SceneModel& scene, const Recording& rec, EngineDef def) {
  def.more_hands.clear();  // one hand recorded: one hand replayed
  return replay_hands(scene, {&rec}, std::move(def));
}

ReplayResult replay(const SceneModel& scene, const std::vector<Recording>& hands, EngineDef def) {
  std::vector<const Recording*> recs;
  for (const Recording& r : hands) recs.push_back(&r);
  return replay_hands(scene, recs, std::move(def));
}

}  // namespace hapto::engine
