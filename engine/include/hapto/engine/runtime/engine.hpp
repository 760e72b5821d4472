// engine.hpp: the dual-rate engine: the 1 kHz haptic loop beside Bullet and frames.
//
// Two threads in real time: the haptic thread (HapticLoop) and a physics/graphics thread
// that steps Bullet at a fixed step and hands a snapshot to the frame sink at the frame
// rate. They share nothing but the latest-value mailboxes of one HapticExchange the engine
// owns: body poses one way, impulse sums and the haptic state the other. The haptic
// thread never waits, and a stalled physics thread only makes the bodies stand still for
// the hand. In virtual time one thread runs both on a fixed interleaving (physics steps
// as their time comes due after each haptic tick), which is repeatable bit for bit.
//
// Several operators at once (a scene's `devices:`): each device gets its own haptic loop,
// proxy and exchange (its own thread in real time), all over the same haptic model. The
// physics thread adds their impulse sums (running sums add without loss) and hands every
// loop the same body poses.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hapto/device/device.hpp"
#include "hapto/engine/haptics/body_exchange.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/haptics/tick_stats.hpp"
#include "hapto/engine/runtime/physics_world.hpp"
#include "hapto/engine/runtime/soft_world.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {

struct EngineDef {
  HapticLoopDef haptic;                   // the first hand's; see engine_def_for() for a scene's
  std::vector<HapticLoopDef> more_hands;  // the other hands' loops (their bodies are set here)
  PhysicsDef physics;
  bool physics_enabled = true;
  double frame_rate_hz = 30.0;  // frame sink calls per second (0: none)
};

// the scene's settings: haptic rate, workspace, physics step and gravity, frame rate; a
// loop for each of the scene's other hands (its workspace and passivity control)
EngineDef engine_def_for(const SceneModel& scene);

// what the physics/graphics thread hands the frame sink
struct FrameInput {
  std::uint64_t frame = 0;
  double t = 0.0;                                   // physics time [s]
  HapticState haptic;                               // the first hand's
  const std::vector<HapticState>* hands = nullptr;  // every hand's, the first's first
  const BodyPoses* poses = nullptr;
  const PhysicsWorld* physics = nullptr;  // for body names and links (read only)
  const SoftWorld* soft = nullptr;        // the soft bodies now (read only; same thread)
};
using FrameSink = std::function<void(const FrameInput&)>;

struct EngineCounters {
  std::uint64_t physics_steps = 0;
  std::uint64_t physics_dropped_steps = 0;  // steps skipped after a stall
  std::uint64_t frames = 0;
};

class Engine {
 public:
  // the scene model and device outlive the engine: a Cartesian device, or a joint-level
  // one (the delta) run through a KinematicDevice made from def.haptic
  Engine(const SceneModel& scene, device::HapticDevice& device, EngineDef def);
  Engine(const SceneModel& scene, device::Device& joints, EngineDef def);
  // several hands: devices[0] on def.haptic, devices[i] on def.more_hands[i - 1]; throws
  // std::invalid_argument when the counts differ or a device is null
  Engine(const SceneModel& scene, const std::vector<device::HapticDevice*>& devices, EngineDef def);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // called on the physics/graphics thread (or the virtual-time thread) per frame
  void set_frame_sink(FrameSink sink) { sink_ = std::move(sink); }
  // called there when the physics/graphics thread ends (release its GL context)
  void set_frame_thread_end(std::function<void()> end) { frame_thread_end_ = std::move(end); }
  // called with every haptic state the other thread sees: each tick in virtual time, at
  // the physics rate in real time (for traces; it runs off the haptic thread)
  void set_trace_sink(std::function<void(const HapticState&)> sink) { trace_ = std::move(sink); }
  // record the run (ticks, steps) into a file drained by the engine (one hand; with
  // several, std::invalid_argument: give each hand's device name)
  void record(const std::string& path, const std::string& scene_file,
              const std::string& device_name);
  // every hand's stream, hand i's into recording_hand_path(path, i) (recording.hpp), one
  // device name per hand; std::runtime_error naming a file that cannot be created (then
  // none is: an earlier recording at any of the paths stays)
  void record(const std::string& path, const std::string& scene_file,
              const std::vector<std::string>& device_names);

  // virtual time (a device on virtual time): run for `seconds` on this thread
  void run_for(double seconds);
  // real time: start both threads; stop() fades the force out, then joins them
  void start();
  void stop() noexcept;
  // ask for a stop from anywhere (a signal handler may call it: it only stores a flag)
  void request_stop() noexcept {
    for (const auto& h : hands_) h->loop->request_ramp_down();
  }
  bool stopped() const noexcept;  // every hand's force faded out

  // the first hand's loop, and each hand's
  HapticLoop& haptic() noexcept { return *hands_.front()->loop; }
  const HapticLoop& haptic() const noexcept { return *hands_.front()->loop; }
  std::size_t hand_count() const noexcept { return hands_.size(); }
  HapticLoop& haptic(std::size_t hand) noexcept { return *hands_.at(hand)->loop; }
  const HapticLoop& haptic(std::size_t hand) const noexcept { return *hands_.at(hand)->loop; }
  PhysicsWorld* physics() noexcept { return physics_.get(); }
  const PhysicsWorld* physics() const noexcept { return physics_.get(); }
  // the soft bodies (null when the scene has none or physics is off); read after stop()
  const SoftWorld* soft() const noexcept { return soft_.get(); }
  SoftWorld* soft() noexcept { return soft_.get(); }  // (replay steps it)
  // read after stop() (or on the physics thread); physics_steps_now() any time
  const EngineCounters& counters() const noexcept { return counters_; }
  std::uint64_t physics_steps_now() const noexcept { return steps_now_.load(); }
  const DurationHistogram& physics_step_time() const noexcept { return *step_time_; }
  // end the recording while the run goes on (any thread): the physics thread (or run_for)
  // closes the file at its next pass, whole and in place; recording_now() is false after
  void end_recording() noexcept { end_recording_.store(true); }
  bool recording_now() const noexcept { return recording_now_.load(); }
  Recorder* recorder() noexcept { return recorders_.empty() ? nullptr : recorders_[0].get(); }
  // hand i's (null when not recording)
  Recorder* recorder(std::size_t hand) noexcept {
    return hand < recorders_.size() ? recorders_[hand].get() : nullptr;
  }
  // the recording could not be written (disk full...): the run went on without it
  const std::string& recording_error() const noexcept { return recording_error_; }

  // real time: the physics thread stops stepping (bodies hold still, frames go on) until
  // unpaused; the haptic thread runs on. Any thread.
  void set_physics_paused(bool paused) noexcept { physics_paused_.store(paused); }
  bool physics_paused() const noexcept { return physics_paused_.load(); }

  // fault tests: the physics thread stops for this long at its next step [s] (a stop
  // ends the stall); physics_stalled_now() is true while it stands
  void inject_physics_stall(double seconds) noexcept { stall_s_.store(seconds); }
  bool physics_stalled_now() const noexcept { return stalled_.load(); }

 private:
  void physics_step() noexcept;  // one step: impulses in, step, poses out; soft bodies
  bool steps_physics() const noexcept { return physics_ || soft_; }
  void maybe_frame(double t) noexcept;
  void take_haptic_state() noexcept;  // newest state from the mailbox, to the trace
  void physics_thread() noexcept;
  void stall_physics(double seconds) noexcept;  // the injected stall, ended by a stop
  void drain_recording() noexcept;

  // one operator's device and loop, and the mailboxes between it and the physics thread
  struct Hand {
    std::unique_ptr<device::KinematicDevice> owned;  // over a joint-level device
    device::HapticDevice* device = nullptr;
    HapticExchange exchange;
    std::unique_ptr<HapticLoop> loop;
  };

  Engine(const SceneModel& scene, std::unique_ptr<device::KinematicDevice> owned,
         device::HapticDevice* device, EngineDef def);
  void add_hand(device::HapticDevice& device, std::unique_ptr<device::KinematicDevice> owned,
                HapticLoopDef def);
  void build_worlds();  // Bullet and the soft bodies, before any hand

  const SceneModel& scene_;
  EngineDef def_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<SoftWorld> soft_;
  std::vector<std::unique_ptr<Hand>> hands_;  // the first is the scene's device
  std::unique_ptr<DurationHistogram> step_time_;
  std::vector<std::unique_ptr<Recorder>> recorders_;  // one per hand, when recording
  std::string recording_error_;
  FrameSink sink_;
  std::function<void()> frame_thread_end_;
  std::function<void(const HapticState&)> trace_;
  EngineCounters counters_;
  // physics-thread state
  BodyImpulses impulses_;  // every hand's sums added
  BodyImpulses hand_impulses_;
  std::vector<std::uint64_t> impulse_ticks_;  // each hand's tick of the sums the step applied
  BodyPoses poses_;
  HapticState haptic_state_;              // the first hand's newest
  std::vector<HapticState> hand_states_;  // each hand's newest
  double next_frame_t_ = 0.0;
  double t_virtual_ = 0.0;
  double physics_t_ = 0.0;  // physics steps taken times the step [s]
  std::thread thread_;
  std::atomic<bool> stop_physics_{false};
  std::atomic<double> stall_s_{0.0};
  std::atomic<bool> stalled_{false};
  std::atomic<bool> end_recording_{false};
  std::atomic<bool> recording_now_{false};
  std::atomic<bool> physics_paused_{false};
  std::atomic<std::uint64_t> steps_now_{0};
};

}  // namespace hapto::engine
