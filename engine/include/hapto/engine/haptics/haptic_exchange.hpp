// haptic_exchange.hpp: every mailbox between the haptic thread and the others.
//
// The haptic thread shares nothing else with the rest of a run. Each mailbox is a
// TripleBuffer (latest value wins: fixed-size values, no allocation, no locks), one
// writer and one reader: the haptic thread never waits, and a stalled reader or writer
// only leaves the other with an older value. The engine owns one exchange and gives it
// to its loop; a loop made on its own has its own.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hapto/core/triple_buffer.hpp"
#include "hapto/engine/haptics/body_exchange.hpp"
#include "hapto/engine/haptics/soft_exchange.hpp"

namespace hapto::engine {

// what other threads send the haptic thread (latest value wins)
struct HapticInput {
  double gripper_force_n = 0.0;  // squeeze the fingers feel (e.g. from a grasp) [N]
};

// what the haptic thread publishes each tick (for the physics/graphics thread)
struct HapticState {
  double t = 0.0;
  std::uint64_t tick = 0;
  Eigen::Vector3d tool_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool_v_W = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d proxy_W = Eigen::Vector3d::Zero();
  double proxy_radius_m = 0.0;                        // 0: a point proxy
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // on the hand [N]
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();      // commanded joint torques [N m]
  double gripper_angle = 0.0;                         // [rad]
  double gripper_tau = 0.0;                           // commanded gripper torque [N m]
  bool in_contact = false;
  int contact_object = -1;                                    // the object touched (-1: none)
  Eigen::Vector3d contact_point_W = Eigen::Vector3d::Zero();  // on its surface [m]
  std::uint32_t contact_triangle = 0;                         // a mesh's triangle there
  std::uint64_t soft_step = 0;  // the soft surface's step the contact used (0: none, rest)
  bool force_enabled = false;
  int grasped_body = -1;            // body held by the gripper (-1: none)
  std::uint64_t poses_step = 0;     // physics step of the body poses this tick used
  double force_scale = 0.0;         // ramps and clipping applied to the force
  double passivity_energy_j = 0.0;  // observed energy into the environment (PC on) [J]
  double passivity_damping = 0.0;   // the damping the controller added this tick [N s/m]
  // for live displays (the counters themselves are the haptic thread's)
  double compute_s = 0.0;              // the last tick's compute time [s]
  std::uint64_t watchdog_events = 0;   // LoopCounters::watchdog_events so far
  std::uint64_t missed_deadlines = 0;  // LoopCounters::missed_deadlines so far
};

struct HapticExchange {
  // to the haptic thread
  TripleBuffer<HapticInput> input;     // any thread: settings the tick takes
  TripleBuffer<BodyPoses> body_poses;  // the physics thread, after each step
  // from the haptic thread, every tick
  TripleBuffer<HapticState> state;           // to the physics/graphics thread and traces
  TripleBuffer<BodyImpulses> body_impulses;  // running impulse sums, to the physics thread
  // the physics thread, after each soft step: one per soft body (set up before the loop
  // is made, never resized while it runs)
  std::vector<std::unique_ptr<SoftSurfaceChannel>> soft;
};

}  // namespace hapto::engine
