// haptic_bodies.hpp: the haptic thread's side of the dynamic bodies.
//
// Each tick: the newest published poses move the bodies' objects in the haptic thread's
// world (the proxy touching a body is carried with it; a body swept into a free proxy
// pushes it out), the gripper grasps or releases a body through a virtual coupling
// (a 6-DOF spring-damper between tool and body: Colgate et al. 1995, Adams & Hannaford
// 1999), and the reaction of every force the hand was given is summed as an impulse on
// the body it came from, for the physics thread to apply. Everything is preallocated.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/core/triple_buffer.hpp"
#include "hapto/engine/haptics/body_exchange.hpp"
#include "hapto/engine/haptics/haptic_exchange.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"
#include "hapto/engine/haptics/proxy.hpp"

namespace hapto::engine {

struct GraspDef {
  bool enabled = true;
  double close_rad = 0.25;    // the gripper closing past this angle grasps
  double release_rad = 0.35;  // opening past this lets go
  double reach_m = 0.008;     // a body this near the tool can be grasped [m]
  // coupling gains from the body's mass: k = m (2 pi f)^2, b = 2 zeta m (2 pi f), capped
  double frequency_hz = 10.0;
  double rotation_frequency_hz = 30.0;  // the wrist feels no torque: the rotation can be stiffer
  double damping_ratio = 0.7;
  bool centre_jaws = true;  // closing jaws centre the body on the tool's axis (its x, y)
  double max_stiffness_n_per_m = 1500.0;
  double max_rotation_stiffness_nm_per_rad = 0.5;
  double finger_stiffness_n_per_rad = 40.0;  // the squeeze the fingers feel [N/rad]
};

// what a tick hands to the bodies, and what it gets back
struct ToolPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double gripper = 0.0;  // [rad]
};

struct CouplingForce {
  Eigen::Vector3d force_on_hand = Eigen::Vector3d::Zero();   // [N]
  Eigen::Vector3d torque_on_body = Eigen::Vector3d::Zero();  // rotational spring [N m]
  double finger_force_n = 0.0;                               // gripper feedback [N]
};

class HapticBodies {
 public:
  // poses come in and impulse sums go out through the exchange (which outlives this)
  HapticBodies(std::vector<HapticBodyLink> links, GraspDef grasp, HapticExchange& exchange);

  int count() const noexcept { return static_cast<int>(links_.size()); }
  // body index of a world object (-1: static)
  int body_of(int world_object) const noexcept;

  // take the newest poses (if any) and move the objects and the proxy
  void update_poses(HapticWorld& world, ProxyState& proxy, double tolerance) noexcept;
  // the velocity of the surface the proxy touches (zero for static objects)
  Eigen::Vector3d surface_velocity(int world_object, const Eigen::Vector3d& p_W) const noexcept;
  // grasp or release, and the coupling's force
  CouplingForce couple(HapticWorld& world, const ToolPose& tool) noexcept;
  // sum the reactions of what the hand got this tick (already scaled as sent) over dt
  void accumulate(int contact_object, const Eigen::Vector3d& contact_point_W,
                  const Eigen::Vector3d& contact_force_on_hand, const CouplingForce& coupling,
                  double dt, std::uint64_t tick) noexcept;

  int grasped() const noexcept { return grasped_; }  // body index, -1 when none
  const BodyPose& pose(int body) const noexcept {
    return poses_.body[static_cast<std::size_t>(body)];
  }
  std::uint64_t poses_step() const noexcept { return poses_.step; }

  const BodyImpulses& impulses() const noexcept { return impulses_; }

 private:
  std::vector<HapticBodyLink> links_;
  GraspDef grasp_;
  BodyPoses poses_;
  BodyImpulses impulses_;
  TripleBuffer<BodyPoses>& poses_in_;
  TripleBuffer<BodyImpulses>& impulses_out_;
  // grasp state
  int grasped_ = -1;
  int released_ = -1;  // released body, felt again once the tool has left it
  Eigen::Isometry3d X_TB_ = Eigen::Isometry3d::Identity();  // body in the tool frame
  double last_gripper_ = 1e9;
  bool have_poses_ = false;
};

}  // namespace hapto::engine
