// haptic_bodies.cpp: poses in, grasp coupling, impulses out.
#include "hapto/engine/haptics/haptic_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hapto::engine {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// the rotation vector of R (axis * angle)
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

HapticBodies::HapticBodies(std::vector<HapticBodyLink> links, GraspDef grasp,
                           HapticExchange& exchange)
    : links_(std::move(links)),
      grasp_(grasp),
      poses_in_(exchange.body_poses),
      impulses_out_(exchange.body_impulses) {
  if (links_.size() > static_cast<std::size_t>(kMaxHapticBodies)) {
    throw std::invalid_argument("HapticBodies: more than kMaxHapticBodies dynamic bodies");
  }
  poses_.count = count();
  impulses_.count = count();
  for (int b = 0; b < count(); ++b) {
    impulses_.linear[static_cast<std::size_t>(b)].setZero();
    impulses_.angular[static_cast<std::size_t>(b)].setZero();
  }
}

int HapticBodies::body_of(int world_object) const noexcept {
  for (int b = 0; b < count(); ++b) {
    if (links_[static_cast<std::size_t>(b)].world_object == world_object) return b;
  }
  return -1;
}

void HapticBodies::update_poses(HapticWorld& world, ProxyState& proxy, double tol) noexcept {
  if (links_.empty() || !poses_in_.read_fresh(poses_)) return;
  have_poses_ = true;
  for (int b = 0; b < count(); ++b) {
    const HapticBodyLink& link = links_[static_cast<std::size_t>(b)];
    const int o = link.world_object;
    if (o < 0) continue;
    const Eigen::Isometry3d X_old = world.pose(o);
    const Eigen::Isometry3d X_new = poses_.body[static_cast<std::size_t>(b)].X_WB * link.X_BO;
    if (!X_new.matrix().allFinite()) continue;  // a broken body stays where it was last seen
    world.set_pose(o, X_new);
    if (!world.enabled(o)) continue;
    // where the proxy would be had it moved with the body
    const Eigen::Vector3d carried = X_new * (X_old.inverse() * proxy.position);
    bool touching = false;
    for (int i = 0; i < proxy.plane_count; ++i) {
      touching = touching || proxy.planes[static_cast<std::size_t>(i)].object == o;
    }
    if (touching) {
      // the proxy rests on this body: it rides along
      proxy.position = carried;
      continue;
    }
    // relative to the body the proxy went from `carried` to where it is; if that
    // crosses the surface, the body swept into it: push it out to the surface
    const WorldHit h = world.cast_object(o, carried, proxy.position);
    if (h.hit) {
      Eigen::Vector3d n = h.normal;
      if (n.dot(proxy.position - carried) > 0.0) n = -n;
      proxy.position = h.point + tol * n;
    }
  }
}

Eigen::Vector3d HapticBodies::surface_velocity(int world_object,
                                               const Eigen::Vector3d& p_W) const noexcept {
  const int b = body_of(world_object);
  if (b < 0 || !have_poses_) return Eigen::Vector3d::Zero();
  return point_velocity(poses_.body[static_cast<std::size_t>(b)], p_W);
}

CouplingForce HapticBodies::couple(HapticWorld& world, const ToolPose& tool) noexcept {
  CouplingForce out;
  if (links_.empty() || !grasp_.enabled || !have_poses_) {
    last_gripper_ = tool.gripper;
    return out;
  }
  const Eigen::Isometry3d X_WT = Eigen::Translation3d(tool.p_W) * Eigen::Isometry3d(tool.R_W);
  // a released body is felt again once the tool is clear of it
  if (released_ >= 0) {
    const int o = links_[static_cast<std::size_t>(released_)].world_object;
    if (world.closest_object(o, tool.p_W, grasp_.reach_m).found == false) {
      world.set_enabled(o, true);
      released_ = -1;
    }
  }
  // closing past the threshold grasps the nearest body within reach
  // (the first sample only sets the start: a gripper already closed grasps nothing)
  const bool closing =
      last_gripper_ > grasp_.close_rad && tool.gripper <= grasp_.close_rad && last_gripper_ < 1e8;
  last_gripper_ = tool.gripper;
  if (grasped_ < 0 && closing) {
    double best = grasp_.reach_m;
    for (int b = 0; b < count(); ++b) {
      const int o = links_[static_cast<std::size_t>(b)].world_object;
      // (not the one just let go; one the hand is inside is off for the proxy, but is
      // there to be grasped)
      if (o < 0 || b == released_) continue;
      const WorldClosest c = world.closest_object(o, tool.p_W, best);
      if (c.found && c.distance <= best) {
        best = c.distance;
        grasped_ = b;
      }
    }
    if (grasped_ >= 0) {
      X_TB_ = X_WT.inverse() * poses_.body[static_cast<std::size_t>(grasped_)].X_WB;
      if (grasp_.centre_jaws) X_TB_.translation().head<2>().setZero();
      // the held body is moved by the coupling, not pushed by the proxy
      world.set_enabled(links_[static_cast<std::size_t>(grasped_)].world_object, false);
    }
  } else if (grasped_ >= 0 && tool.gripper > grasp_.release_rad) {
    released_ = grasped_;
    grasped_ = -1;
  }
  if (grasped_ < 0) return out;

  // the coupling: a spring-damper from the body to where the grasp holds it
  const HapticBodyLink& link = links_[static_cast<std::size_t>(grasped_)];
  const BodyPose& body = poses_.body[static_cast<std::size_t>(grasped_)];
  const double w = kTwoPi * grasp_.frequency_hz;
  const double k = std::min(link.mass_kg * w * w, grasp_.max_stiffness_n_per_m);
  const double c = 2.0 * grasp_.damping_ratio * std::sqrt(k * link.mass_kg);
  const Eigen::Isometry3d X_WB_goal = X_WT * X_TB_;
  const Eigen::Vector3d f_body =
      k * (X_WB_goal.translation() - body.X_WB.translation()) + c * (tool.v_W - body.v_WB);
  // rotation: per principal axis, the same natural frequency and damping ratio on each
  // (gains from the largest moment would make the damping explicit-unstable on the
  // smallest: c h / I > 2)
  const double wr = kTwoPi * grasp_.rotation_frequency_hz;
  const Eigen::Matrix3d& R_WB = body.X_WB.linear();
  const Eigen::Vector3d err_B =
      R_WB.transpose() * rotation_vector(X_WB_goal.linear() * R_WB.transpose());
  const Eigen::Vector3d w_B = R_WB.transpose() * body.w_WB;
  Eigen::Vector3d tau_B;
  for (int i = 0; i < 3; ++i) {
    const double I = std::max(link.inertia_B[i], 1e-12);
    const double kr = std::min(I * wr * wr, grasp_.max_rotation_stiffness_nm_per_rad);
    const double cr = 2.0 * grasp_.damping_ratio * std::sqrt(kr * I);
    tau_B[i] = kr * err_B[i] - cr * w_B[i];
  }
  out.torque_on_body = R_WB * tau_B;
  if (!f_body.allFinite() || !out.torque_on_body.allFinite()) {
    // a body gone non-finite in the physics thread is let go
    released_ = grasped_;
    grasped_ = -1;
    return CouplingForce{};
  }
  out.force_on_hand = -f_body;
  // the fingers feel the body between them
  out.finger_force_n =
      grasp_.finger_stiffness_n_per_rad * std::max(0.0, grasp_.close_rad - tool.gripper);
  return out;
}

void HapticBodies::accumulate(int contact_object, const Eigen::Vector3d& contact_point_W,
                              const Eigen::Vector3d& contact_force_on_hand,
                              const CouplingForce& coupling, double dt,
                              std::uint64_t tick) noexcept {
  if (links_.empty()) return;
  // the body gets the reaction of the hand's force, at the contact point
  const int b = body_of(contact_object);
  if (b >= 0 && have_poses_) {
    const auto i = static_cast<std::size_t>(b);
    const Eigen::Vector3d f = -contact_force_on_hand;
    impulses_.linear[i] += f * dt;
    impulses_.angular[i] += (contact_point_W - poses_.body[i].X_WB.translation()).cross(f) * dt;
  }
  if (grasped_ >= 0) {
    const auto i = static_cast<std::size_t>(grasped_);
    impulses_.linear[i] += -coupling.force_on_hand * dt;
    impulses_.angular[i] += coupling.torque_on_body * dt;
  }
  // publish the running sums
  impulses_.tick = tick;
  BodyImpulses& out = impulses_out_.back();
  out.tick = tick;
  out.count = impulses_.count;
  for (int k = 0; k < impulses_.count; ++k) {
    out.linear[static_cast<std::size_t>(k)] = impulses_.linear[static_cast<std::size_t>(k)];
    out.angular[static_cast<std::size_t>(k)] = impulses_.angular[static_cast<std::size_t>(k)];
  }
  impulses_out_.publish();
}

}  // namespace hapto::engine
