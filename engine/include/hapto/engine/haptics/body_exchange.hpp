// body_exchange.hpp: what the haptic and physics threads tell each other about bodies.
//
// The physics thread publishes every dynamic body's pose and velocity after each step;
// the haptic thread publishes, every tick, the running sums of the impulses its contact
// and coupling forces gave each body. The sums only grow, so the physics thread applies
// the difference since the last sums it read and no impulse is lost however the two
// rates beat (or however long the physics thread stalls). Both travel through
// TripleBuffers: fixed-size values, no allocation, no locks.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hapto::engine {

// dynamic bodies the hand can feel (more may exist for the physics thread alone)
inline constexpr int kMaxHapticBodies = 32;

struct BodyPose {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // body (centre of mass) frame
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();          // centre-of-mass velocity [m/s]
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();          // angular velocity, world [rad/s]
};

struct BodyPoses {
  std::uint64_t step = 0;  // physics steps taken when these were published
  double t = 0.0;          // physics time [s]
  int count = 0;
  std::array<BodyPose, kMaxHapticBodies> body;
};

struct BodyImpulses {
  std::uint64_t tick = 0;  // haptic ticks summed
  int count = 0;
  // running sums since start, world frame: linear [N s]; angular about each body's
  // centre of mass at the time of each tick [N m s]
  std::array<Eigen::Vector3d, kMaxHapticBodies> linear{};
  std::array<Eigen::Vector3d, kMaxHapticBodies> angular{};
};

// the link between a body and the haptic world object that shows it
struct HapticBodyLink {
  int world_object = -1;                                   // index in the HapticWorld
  Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();  // object frame in the body frame
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();  // principal moments [kg m^2]
};

// the velocity of the body's material point at p_W
inline Eigen::Vector3d point_velocity(const BodyPose& b, const Eigen::Vector3d& p_W) {
  return b.v_WB + b.w_WB.cross(p_W - b.X_WB.translation());
}

}  // namespace hapto::engine
