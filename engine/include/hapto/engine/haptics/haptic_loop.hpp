// haptic_loop.hpp: the 1 kHz haptic tick and the thread that runs it.
//
// Each tick is a list of stages on one per-tick record (haptic_loop.cpp):
//   read -> kinematics (device frame D to world W) -> bodies -> contact -> guard ->
//   write -> publish and record
// against a Cartesian device (device/haptic_device.hpp); the paper's delta is one, its
// FK and tau = J^T F + G(alpha) inside (device/kinematic_device.hpp). All safety (faults,
// ramps, clip, runaway, watchdog, non-finite values) is the guard stage's. No heap
// allocation, no locks, no exceptions, bounded work; every fault becomes a counted event
// and zero force. The loop runs on its own thread at absolute deadlines (clock_nanosleep,
// TIMER_ABSTIME), or, when the device runs on virtual time, steps the device's clock
// instead of sleeping.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include "hapto/core/clock.hpp"
#include "hapto/core/triple_buffer.hpp"
#include "hapto/device/device.hpp"
#include "hapto/device/haptic_device.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/engine/haptics/haptic_bodies.hpp"
#include "hapto/engine/haptics/haptic_effects.hpp"
#include "hapto/engine/haptics/haptic_exchange.hpp"
#include "hapto/engine/haptics/haptic_soft.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"
#include "hapto/engine/haptics/passivity_control.hpp"
#include "hapto/engine/haptics/proxy.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/haptics/tick_stats.hpp"
#include "hapto/engine/haptics/workspace_map.hpp"

namespace hapto::engine {

struct HapticLoopDef {
  double rate_hz = 1000.0;  // 500 .. 4000
  WorkspaceMap workspace;
  ProxyDef proxy;
  bool gravity_compensation = true;
  double force_ramp_s = 0.5;          // forces fade in over this after start, and again
                                      // after a fault kept them off [s]
  double fade_in_after_off_s = 0.01;  // off longer than this (a stall, a watchdog hold,
                                      // not one late frame): fade in again [s]
  double force_ramp_down_s = 0.2;     // and out over this when a stop is asked for [s]
  double max_force_n = 20.0;          // clipped before the torques [N]
  int watchdog_missed_deadlines = 5;  // consecutive misses that turn force off
  double compute_budget_s = 0.8e-3;   // a tick computing longer turns force off [s]
                                      // (real time only: virtual-time runs stay repeatable)
  double max_speed_m_per_s = 3.0;     // runaway handle speed that turns force off
  // joint rates beyond this are no hand's, nor any motor's (the delta7's motors would turn
  // at 57,000 rpm): a fault, like an angle beyond the joint limits; a fast hand is the
  // runaway check's
  double max_joint_rate_rad_per_s = 500.0;
  double watchdog_hold_s = 0.2;               // force stays off this long after an event [s]
  WallClock wall_clock = &monotonic_seconds;  // times the period and the compute
  // a joint-level device (the delta) is run through a KinematicDevice with these
  // (gravity_compensation and max_joint_rate_rad_per_s above too)
  double gripper_lever_m = 0.02;  // finger force -> gripper sector torque [m]
  // real-time thread settings, each tried and reported
  bool sched_fifo = true;
  int fifo_priority = 80;
  int cpu = -1;  // pin to this CPU (-1: no pinning)
  bool lock_memory = true;
  // time-domain passivity control on the environment's force (walls, meshes, bodies,
  // the grasp coupling: one port at the handle), off by default
  PassivityControlDef passivity;
  // dynamic bodies felt at the haptic rate, and grasping them with the gripper
  std::vector<HapticBodyLink> bodies;
  GraspDef grasp;
  // soft bodies: the contact force through the tissue's local model between its steps
  // (haptic_soft.hpp); false: the proxy's force on the last step's surface alone (for
  // comparisons: it jumps at every soft step)
  bool soft_local_model = true;
};

struct LoopCounters {
  std::uint64_t ticks = 0;
  std::uint64_t missed_deadlines = 0;
  std::uint64_t watchdog_events = 0;  // force turned off by the watchdog
  std::uint64_t budget_overruns = 0;
  std::uint64_t non_finite = 0;          // NaN/Inf anywhere in the tick
  std::uint64_t runaway = 0;             // speed limit events
  std::uint64_t device_faults = 0;       // read failed or a fault bit
  std::uint64_t kinematic_faults = 0;    // forward kinematics failed (no pose)
  std::uint64_t joint_limit_faults = 0;  // an angle beyond its limits or a rate beyond a hand's
  std::uint64_t served_ticks = 0;        // ticks whose read gave a valid sample
  std::uint64_t started_inside = 0;      // objects the hand was inside when the proxy was placed
};

// what the real-time set-up achieved ("ok" or the reason)
struct RealtimeReport {
  std::string sched_fifo, affinity, memory_lock;
};

class HapticLoop {
 public:
  // on a Cartesian device that outlives the loop; talking through `exchange` (which
  // outlives it too) or, without one, through its own
  HapticLoop(device::HapticDevice& device, const HapticWorld& world, HapticLoopDef def = {},
             HapticExchange* exchange = nullptr);
  // on a joint-level device (the delta), through a KinematicDevice made from def
  HapticLoop(device::Device& joints, const HapticWorld& world, HapticLoopDef def = {},
             HapticExchange* exchange = nullptr);
  ~HapticLoop();
  HapticLoop(const HapticLoop&) = delete;
  HapticLoop& operator=(const HapticLoop&) = delete;

  // one tick (the thread calls this; tests and virtual-time runs may call it directly)
  void tick() noexcept;

  // fade the force out over force_ramp_down_s (any thread: e.g. on SIGINT); ramped_down()
  // turns true once it is zero
  void request_ramp_down() noexcept { ramp_down_requested_.store(true); }
  bool ramped_down() const noexcept { return ramped_down_.load(); }

  // the thread: start() returns once it runs; stop() ramps force to zero and joins
  void start();
  void stop() noexcept;
  bool running() const noexcept { return running_.load(); }

  // read on the haptic thread, or after stop()
  const LoopCounters& counters() const noexcept { return counters_; }
  const DurationHistogram& compute_time() const noexcept { return compute_; }
  const DurationHistogram& period() const noexcept { return period_; }
  const HapticState& state() const noexcept { return state_; }
  // device time spanned by the ticks whose read was valid (the device time served) [s]
  double served_device_time() const noexcept {
    return t_start_ >= 0.0 ? t_last_served_ - t_start_ : 0.0;
  }
  // per object: the hand was inside it when the proxy was placed (its force stayed off
  // until the hand came out), for the run's warnings
  bool started_inside(int object) const noexcept {
    return object >= 0 && object < static_cast<int>(started_inside_.size()) &&
           started_inside_[static_cast<std::size_t>(object)] != 0;
  }
  // place the proxy at the hand again on the next tick (a reset, or a changed world): an
  // object the hand is then inside is not felt until the hand leaves it
  void reset_proxy() noexcept { proxy_placed_ = false; }
  // the device time of the latest tick, safe to read from any thread while it runs [s]
  double device_time_now() const noexcept { return t_now_.load(std::memory_order_relaxed); }
  // the ticks run so far and those the device failed, safe to read from any thread while
  // it runs (counters() is the loop thread's own)
  std::uint64_t ticks_now() const noexcept { return ticks_now_.load(std::memory_order_relaxed); }
  std::uint64_t device_faults_now() const noexcept {
    return faults_now_.load(std::memory_order_relaxed);
  }
  // the largest force sent to the hand so far (the loop thread's, as counters()) [N]
  double max_force_n() const noexcept { return max_force_n_; }
  // device time of the first tick the device served (-1 before it) [s]
  double first_tick_time() const noexcept { return t_start_; }
  const ProxyState& proxy() const noexcept { return proxy_; }
  const RealtimeReport& realtime() const noexcept { return rt_; }
  // the device the loop speaks to (the KinematicDevice it made over a joint-level one)
  device::HapticDevice& device() noexcept { return device_; }
  const device::HapticDevice& device() const noexcept { return device_; }
  // the command the latest tick sent (zero force, weight_hold 0 after write_zero)
  const device::ToolCommand& last_command() const noexcept { return last_command_; }
  // the haptic thread's own copy of the world (bodies move in it)
  const HapticWorld& world() const noexcept { return world_; }
  HapticBodies& bodies() noexcept { return bodies_; }
  const HapticBodies& bodies() const noexcept { return bodies_; }
  // the mailboxes to and from other threads
  HapticExchange& exchange() noexcept { return exchange_; }

  // record every tick (set before start(); the recorder outlives the loop's run)
  void set_recorder(Recorder* recorder) noexcept {
    recorder_ = recorder;
    soft_.forget_recorded();  // the new recording is told every soft surface held
  }
  // turn force off for watchdog_hold_s as the watchdog does on the wall clock (missed
  // deadlines, an overrun budget), and say so in the recording (replay, fault tests)
  void trip_watchdog() noexcept;

  // inject the time a tick took on top of its real compute (fault tests) [s]
  void inject_compute_delay(double seconds) noexcept { injected_delay_s_ = seconds; }

 private:
  // what one tick works on, stage after stage
  struct TickData {
    double wall_start_s = 0.0;
    bool ramp_down = false;     // a stop was asked for
    std::uint32_t flags = 0;    // record flags
    device::ToolSample sample;  // read
    bool zero = false;          // send zero force (a fault, a hold, the end of a stop)
    Eigen::Vector3d p_D = Eigen::Vector3d::Zero(), v_D = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_W = Eigen::Matrix3d::Identity();
    ContactForce contact;
    CouplingForce coupling;
    Eigen::Vector3d field_force = Eigen::Vector3d::Zero();  // magnets and viscosity [N]
    Eigen::Vector3d F_D = Eigen::Vector3d::Zero();  // force on the hand, after the guard [N]
    double scale = 0.0;                             // ramps and clip applied to the force
    double weight_hold = 1.0;                       // the stop's fade of the device's own weight
  };

  // on `device`, or (nullptr) on the owned one
  HapticLoop(std::unique_ptr<device::KinematicDevice> owned, device::HapticDevice* device,
             const HapticWorld& world, HapticLoopDef def, HapticExchange* exchange);

  // the stages of a tick, in order
  void read_stage(TickData& k) noexcept;
  void kinematics_stage(TickData& k) noexcept;
  void bodies_stage(TickData& k) noexcept;
  void contact_stage(TickData& k) noexcept;
  void effects(TickData& k) noexcept;  // inside contact_stage
  void guard_stage(TickData& k) noexcept;
  void write_stage(TickData& k) noexcept;
  void publish_stage(TickData& k) noexcept;
  void record_stage(const TickData& k) noexcept;

  // the guard's rules, each one thing
  double fade_in_factor(double t) noexcept;          // 0 .. 1 after start or a long off
  double ramp_down_factor(bool requested) noexcept;  // 1 .. 0 over force_ramp_down_s
  void check_runaway(const TickData& k) noexcept;    // a handle faster than any hand
  void check_compute_budget(const TickData& k) noexcept;
  // force off for watchdog_hold_s (counted as a watchdog event)
  void hold_force_off() noexcept;
  // a free proxy at the hand, with no constraint planes
  void restart_proxy_at(const Eigen::Vector3d& p_W) noexcept;
  // the proxy at the hand, with every object the hand is inside turned off
  void place_proxy(const Eigen::Vector3d& p_W) noexcept;
  // turns an object the hand started inside back on once the hand is out of it
  void release_objects_left(const Eigen::Vector3d& p_W) noexcept;

  void run() noexcept;
  void setup_realtime();

  std::unique_ptr<device::KinematicDevice> owned_device_;  // over a joint-level device
  device::HapticDevice& device_;
  HapticWorld world_;
  std::unique_ptr<HapticExchange> owned_exchange_;  // when none was given
  HapticExchange& exchange_;
  HapticBodies bodies_;
  HapticSoft soft_;  // the soft bodies' deformed surfaces (the exchange's channels)
  HapticLoopDef def_;
  PassivityController pc_;
  double period_s_;

  // per-thread state, preallocated
  ProxyState proxy_;
  HapticState state_;
  LoopCounters counters_;
  DurationHistogram compute_, period_;
  double last_compute_s_ = 0.0;  // published in HapticState::compute_s
  RealtimeReport rt_;
  HapticInput input_;
  device::ToolCommand last_command_;
  double t_start_ = -1.0;        // device time of the first tick [s]
  double t_last_served_ = -1.0;  // device time of the latest valid sample [s]
  double t_latest_ = 0.0;        // device time of the latest sample read [s]
  Eigen::Vector3d last_p_D_ = Eigen::Vector3d::Zero();  // the last pose the device gave [m]
  double ramp_start_ = -1.0;                // device time the force last began to fade in [s]
  double last_force_t_ = -1.0;              // device time of the last tick that sent force [s]
  std::vector<char> inside_;                // per object: the hand is inside, its force is off
  std::vector<char> started_inside_;        // per object: inside_ was ever set
  int inside_count_ = 0;                    // objects in inside_
  std::vector<int> effect_objects_;         // the objects whose material has an effect
  std::vector<StickSlipState> stick_slip_;  // per object
  double last_tick_wall_ = -1.0;
  double disabled_until_ = -1.0;  // watchdog hold [device time]
  int consecutive_misses_ = 0;
  bool proxy_placed_ = false;
  bool virtual_time_ = false;  // the device steps a simulated clock: no wall-clock checks
  double injected_delay_s_ = 0.0;
  double ramp_down_start_ = -1.0;  // device time the stop ramp began
  Recorder* recorder_ = nullptr;
  std::uint32_t next_flags_ = 0;  // record flags for the next tick
  std::atomic<bool> ramp_down_requested_{false};
  std::atomic<bool> ramped_down_{false};
  std::atomic<double> t_now_{0.0};
  std::atomic<std::uint64_t> ticks_now_{0};
  double max_force_n_ = 0.0;
  std::atomic<std::uint64_t> faults_now_{0};

  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
};

// the KinematicDevice settings of a loop's def (for a joint-level device)
device::KinematicDeviceDef kinematic_def_of(const HapticLoopDef& def);

}  // namespace hapto::engine
