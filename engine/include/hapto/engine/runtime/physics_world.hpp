// physics_world.hpp: the scene's rigid bodies in Bullet, stepped at a fixed rate.
//
// Bullet is used in double precision (Debian's libbullet-dev ships both; the float64
// build, BT_USE_DOUBLE_PRECISION): the haptic side works in double at millimetre scale
// and single precision would quantise contacts at 1e-7 relative. Static scene objects
// and walls become static colliders; dynamic bodies get their mass, centre of mass and
// principal inertia from their shape. Each step first applies the impulses the haptic
// thread summed since the previous step. Bullet stays behind this header (pimpl).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/haptics/body_exchange.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {

struct PhysicsDef {
  double step_s = 1e-3;  // fixed step [s]
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  double friction = 0.3;  // Coulomb, every pair (Bullet multiplies the two bodies')
  double restitution = 0.0;
  double linear_damping = 0.0;  // Bullet's per-body damping (0: momentum is kept)
  double angular_damping = 0.0;
  int solver_iterations = 20;
};

struct PhysicsBodyInfo {
  std::string name;
  int scene_object = -1;  // index in SceneDef::objects
  int world_object = -1;  // index in the HapticWorld (-1: not felt)
  std::string shape;      // the collision shape used
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();  // object frame in the body frame
};

class PhysicsWorld {
 public:
  PhysicsWorld(const SceneModel& scene, PhysicsDef def = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // one fixed step, after applying what the impulse sums gained since the last step
  void step(const BodyImpulses* impulses = nullptr) noexcept;
  void write_poses(BodyPoses& out) const noexcept;

  const std::vector<PhysicsBodyInfo>& bodies() const noexcept { return bodies_; }
  // the links the haptic loop needs (the first kMaxHapticBodies felt bodies)
  std::vector<HapticBodyLink> haptic_links() const;

  BodyPose pose(int body) const noexcept;
  double time() const noexcept { return t_; }
  std::uint64_t steps() const noexcept { return steps_; }
  const PhysicsDef& def() const noexcept { return def_; }
  // kinetic + gravitational potential energy of a body [J]
  double energy(int body) const noexcept;
  // tests: set a body's velocity
  void set_velocity(int body, const Eigen::Vector3d& v_W, const Eigen::Vector3d& w_W) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PhysicsDef def_;
  std::vector<PhysicsBodyInfo> bodies_;
  double t_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace hapto::engine
