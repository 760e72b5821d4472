// engine.cpp: the two threads (or one, in virtual time) and their exchange.
#include "hapto/engine/runtime/engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hapto/core/clock.hpp"

namespace hapto::engine {

EngineDef engine_def_for(const SceneModel& scene) {
  EngineDef d;
  d.haptic.rate_hz = scene.def.run.haptic_rate_hz;
  d.haptic.workspace = scene.def.workspace;
  d.haptic.passivity = scene.def.passivity;
  for (const SceneHandDef& hand : scene.def.more_hands) {
    HapticLoopDef loop = d.haptic;
    loop.workspace = hand.workspace;
    loop.passivity = hand.passivity;
    d.more_hands.push_back(loop);
  }
  d.physics_enabled = scene.def.physics.enabled;
  d.physics.step_s = scene.def.physics.step_s;
  d.physics.gravity = scene.def.physics.gravity_m_s2;
  d.frame_rate_hz = scene.def.run.frame_rate_hz;
  return d;
}

Engine::Engine(const SceneModel& scene, device::HapticDevice& device, EngineDef def)
    : Engine(scene, nullptr, &device, std::move(def)) {}

Engine::Engine(const SceneModel& scene, device::Device& joints, EngineDef def)
    : Engine(scene, std::make_unique<device::KinematicDevice>(joints, kinematic_def_of(def.haptic)),
             nullptr, def) {}

Engine::Engine(const SceneModel& scene, std::unique_ptr<device::KinematicDevice> owned,
               device::HapticDevice* device, EngineDef def)
    : scene_(scene), def_(std::move(def)), step_time_(std::make_unique<DurationHistogram>()) {
  def_.more_hands.clear();  // one device: one hand
  build_worlds();
  device::HapticDevice& first = device ? *device : *owned;
  add_hand(first, std::move(owned), def_.haptic);
}

Engine::Engine(const SceneModel& scene, const std::vector<device::HapticDevice*>& devices,
               EngineDef def)
    : scene_(scene), def_(std::move(def)), step_time_(std::make_unique<DurationHistogram>()) {
  if (devices.size() != def_.more_hands.size() + 1) {
    throw std::invalid_argument("Engine: " + std::to_string(devices.size()) + " devices for " +
                                std::to_string(def_.more_hands.size() + 1) + " hands");
  }
  for (const device::HapticDevice* d : devices)
    if (!d) throw std::invalid_argument("Engine: a null device");
  build_worlds();
  add_hand(*devices[0], nullptr, def_.haptic);
  for (std::size_t i = 1; i < devices.size(); ++i) {
    // every hand feels the same bodies and runs at the first's rate
    HapticLoopDef loop = def_.more_hands[i - 1];
    loop.bodies = def_.haptic.bodies;
    loop.rate_hz = def_.haptic.rate_hz;
    add_hand(*devices[i], nullptr, loop);
  }
}

void Engine::build_worlds() {
  if (!(def_.frame_rate_hz >= 0.0 && def_.frame_rate_hz <= 1000.0)) {
    throw std::invalid_argument("EngineDef.frame_rate_hz must be within 0 .. 1000");
  }
  // the physics world first: the haptic loops need its bodies (a scene without dynamic
  // bodies has nothing for Bullet to move, so it gets none)
  bool any_dynamic = false;
  for (const ObjectDef& o : scene_.def.objects) any_dynamic = any_dynamic || o.body.dynamic;
  if (def_.physics_enabled && any_dynamic) {
    physics_ = std::make_unique<PhysicsWorld>(scene_, def_.physics);
    def_.haptic.bodies = physics_->haptic_links();
    physics_->write_poses(poses_);
  } else {
    def_.haptic.bodies.clear();
  }
  // the soft bodies step on the same thread, beside Bullet
  if (def_.physics_enabled && !scene_.soft.empty()) soft_ = std::make_unique<SoftWorld>(scene_);
}

void Engine::add_hand(device::HapticDevice& device, std::unique_ptr<device::KinematicDevice> owned,
                      HapticLoopDef def) {
  auto hand = std::make_unique<Hand>();
  hand->owned = std::move(owned);
  hand->device = &device;
  if (soft_) soft_->add_channels(hand->exchange);  // its surfaces, before the loop takes them
  hand->loop = std::make_unique<HapticLoop>(device, HapticWorld(scene_.haptic_model),
                                            std::move(def), &hand->exchange);
  // the haptic side starts from the bodies' initial poses
  if (physics_) hand->exchange.body_poses.write(poses_);
  hands_.push_back(std::move(hand));
  hand_states_.resize(hands_.size());
  impulse_ticks_.resize(hands_.size());
}

bool Engine::stopped() const noexcept {
  for (const auto& h : hands_)
    if (!h->loop->ramped_down()) return false;
  return true;
}

Engine::~Engine() {
  stop();
  for (const auto& r : recorders_) r->close();
}

void Engine::record(const std::string& path, const std::string& scene_file,
                    const std::string& device_name) {
  if (hands_.size() > 1) {
    throw std::invalid_argument("Engine::record: " + std::to_string(hands_.size()) +
                                " hands: give each hand's device name");
  }
  record(path, scene_file, std::vector<std::string>{device_name});
}

void Engine::record(const std::string& path, const std::string& scene_file,
                    const std::vector<std::string>& device_names) {
  if (device_names.size() != hands_.size()) {
    throw std::invalid_argument("Engine::record: " + std::to_string(device_names.size()) +
                                " device names for " + std::to_string(hands_.size()) + " hands");
  }
  RecordingHeader h;
  h.scene = scene_file;
  h.haptic_rate_hz = def_.haptic.rate_hz;
  h.physics_step_s = def_.physics.step_s;
  h.physics = steps_physics();  // (rigid or soft bodies: the steps are recorded)
  h.hands = static_cast<std::uint32_t>(hands_.size());
  // the files of one run share an id (the clock's nanoseconds and this engine's address)
  h.run_id = static_cast<std::uint64_t>(std::llround(monotonic_seconds() * 1e9)) ^
             reinterpret_cast<std::uintptr_t>(this);
  std::vector<std::unique_ptr<Recorder>> made;
  try {
    for (std::size_t i = 0; i < hands_.size(); ++i) {
      h.hand = static_cast<std::uint32_t>(i);
      h.device = device_names[i];
      made.push_back(std::make_unique<Recorder>(recording_hand_path(path, i), h));
    }
  } catch (...) {
    for (const auto& r : made) r->discard();  // none replaces an earlier recording
    throw;
  }
  recorders_ = std::move(made);
  for (std::size_t i = 0; i < hands_.size(); ++i)
    hands_[i]->loop->set_recorder(recorders_[i].get());
  recording_now_.store(true);
}

void Engine::drain_recording() noexcept {
  if (recorders_.empty() || !recording_error_.empty()) return;
  if (end_recording_.exchange(false) && !recorders_[0]->closed()) {
    // the ticks and steps queued so far, then each file closed and renamed into place
    for (const auto& r : recorders_)
      if (!r->close() && recording_error_.empty()) recording_error_ = r->error();
    recording_now_.store(false);
    return;
  }
  for (const auto& r : recorders_)
    if (!r->drain() && recording_error_.empty()) recording_error_ = r->error();
}

void Engine::physics_step() noexcept {
  const double t0 = monotonic_seconds();
  // the impulse sums every hand has given so far, added (each a running sum, so their sum
  // is the total's); the step applies what is new
  for (std::size_t i = 0; i < hands_.size(); ++i) {
    BodyImpulses& sums = i == 0 ? impulses_ : hand_impulses_;
    hands_[i]->exchange.body_impulses.read(sums);
    impulse_ticks_[i] = sums.tick;
    if (i == 0) continue;
    impulses_.count = std::max(impulses_.count, sums.count);
    for (int b = 0; b < sums.count; ++b) {
      impulses_.linear[static_cast<std::size_t>(b)] += sums.linear[static_cast<std::size_t>(b)];
      impulses_.angular[static_cast<std::size_t>(b)] += sums.angular[static_cast<std::size_t>(b)];
    }
  }
  if (physics_) {
    physics_->step(&impulses_);
    physics_->write_poses(poses_);
    for (const auto& h : hands_) h->exchange.body_poses.write(poses_);
  }
  // every hand's reaction as of its newest tick
  if (soft_) {
    soft_->step(hand_states_.data(), hand_states_.size());
    for (std::size_t i = 0; i < hands_.size(); ++i) soft_->publish(hands_[i]->exchange, i);
  }
  ++counters_.physics_steps;
  physics_t_ += def_.physics.step_s;
  steps_now_.store(counters_.physics_steps, std::memory_order_relaxed);
  // per hand: the tick of the impulse sums the bodies got, and of the hand state the soft
  // bodies read
  for (std::size_t i = 0; i < recorders_.size(); ++i)
    recorders_[i]->push_step({counters_.physics_steps, impulse_ticks_[i], hand_states_[i].tick});
  step_time_->record(monotonic_seconds() - t0);
}

void Engine::take_haptic_state() noexcept {
  for (std::size_t i = 1; i < hands_.size(); ++i) hands_[i]->exchange.state.read(hand_states_[i]);
  const bool fresh = hands_.front()->exchange.state.read(haptic_state_);
  hand_states_.front() = haptic_state_;
  if (!fresh || !trace_) return;
  try {
    trace_(haptic_state_);
  } catch (...) {
    // a failing trace (out of memory) must not stop the run
  }
}

void Engine::maybe_frame(double t) noexcept {
  if (def_.frame_rate_hz <= 0.0 || t + 1e-12 < next_frame_t_) return;
  next_frame_t_ += 1.0 / def_.frame_rate_hz;
  if (next_frame_t_ <= t) next_frame_t_ = t + 1.0 / def_.frame_rate_hz;  // fell behind
  FrameInput in;
  in.frame = counters_.frames++;
  in.t = t;
  in.haptic = haptic_state_;
  in.hands = &hand_states_;
  in.poses = physics_ ? &poses_ : nullptr;
  in.physics = physics_.get();
  in.soft = soft_.get();
  if (sink_) {
    try {
      sink_(in);
    } catch (...) {
      // a failing frame sink must not take the physics thread (or the hand) with it
    }
  }
}

void Engine::run_for(double seconds) {
  for (const auto& h : hands_)
    if (!h->device->advance(0.0))
      throw std::logic_error("Engine::run_for needs every device on virtual time");
  const double T = 1.0 / def_.haptic.rate_hz;
  const long ticks = std::lround(seconds / T);
  for (long k = 0; k < ticks; ++k) {
    // a haptic tick of each hand, then every physics step whose time has come, then a
    // frame if due
    for (const auto& h : hands_) {
      h->loop->tick();
      h->device->advance(T);
    }
    t_virtual_ += T;
    take_haptic_state();
    while (steps_physics() && physics_t_ + def_.physics.step_s <= t_virtual_ + 1e-9) {
      physics_step();
    }
    maybe_frame(t_virtual_);
    if ((k & 63) == 63 || end_recording_.load(std::memory_order_relaxed)) drain_recording();
  }
  drain_recording();
}

void Engine::physics_thread() noexcept {
  const double h = def_.physics.step_s;
  const double t0 = monotonic_seconds();
  double next = t0 + h;
  while (!stop_physics_.load(std::memory_order_relaxed)) {
    const double stall = stall_s_.exchange(0.0);
    if (stall > 0.0) stall_physics(stall);
    const double now = monotonic_seconds();
    if (now < next) {
      sleep_until_seconds(next);
      continue;
    }
    // the steps due since the last pass; far behind (a stall or a slow frame) the
    // schedule restarts instead of racing to catch up
    int due = static_cast<int>((now - next) / h) + 1;
    if (due > 50) {
      counters_.physics_dropped_steps += static_cast<std::uint64_t>(due - 1);
      due = 1;
      next = now;
    }
    take_haptic_state();
    if (physics_paused_.load(std::memory_order_relaxed)) {
      due = 0;  // paused: no steps, and none owed when it goes on
      next = now + h;
    }
    for (int i = 0; i < due && steps_physics(); ++i) physics_step();
    next += due * h;
    maybe_frame(monotonic_seconds() - t0);
    drain_recording();
  }
  if (frame_thread_end_) {
    try {
      frame_thread_end_();
    } catch (...) {
    }
  }
}

void Engine::stall_physics(double seconds) noexcept {
  stalled_.store(true);
  const double until = monotonic_seconds() + seconds;
  while (!stop_physics_.load(std::memory_order_relaxed) && monotonic_seconds() < until) {
    sleep_until_seconds(std::min(until, monotonic_seconds() + 1e-3));
  }
  stalled_.store(false);
}

void Engine::start() {
  for (const auto& h : hands_) h->loop->start();
  stop_physics_.store(false);
  thread_ = std::thread([this] { physics_thread(); });
}

void Engine::stop() noexcept {
  bool running = false;
  for (const auto& h : hands_) running = running || h->loop->running();
  if (running) {
    // fade every hand's force out first (bounded: the ramp, plus a margin)
    request_stop();
    const double until = monotonic_seconds() + def_.haptic.force_ramp_down_s + 0.5;
    while (!stopped() && monotonic_seconds() < until) {
      sleep_until_seconds(monotonic_seconds() + 1e-3);
    }
  }
  for (const auto& h : hands_) h->loop->stop();
  stop_physics_.store(true);
  if (thread_.joinable()) thread_.join();
  drain_recording();
}

}  // namespace hapto::engine
