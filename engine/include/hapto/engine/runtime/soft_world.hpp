// soft_world.hpp: a scene's soft bodies, stepped on the physics thread beside Bullet.
//
// One SoftBody per SceneModel::soft entry, each stepped every physics_steps_per_step
// physics steps at its step_s. Each hand's reaction (minus the force the haptic loop puts
// on the hand, HapticState::force_W, while it is in contact) is spread over the nodes
// within 1.5 cells of the contact point on the body whose rest surface holds the proxy, so
// the hand dents it; the haptic surface stays the rest surface (issue 16 feels the dent).
// A body that blows up is frozen at its last good state and counted (faults()); what
// leaves here (positions, surfaces) is finite. Only the physics thread touches it.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/haptics/haptic_exchange.hpp"
#include "hapto/engine/haptics/tick_stats.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {

class SoftWorld {
 public:
  explicit SoftWorld(const SceneModel& scene);
  ~SoftWorld();
  SoftWorld(const SoftWorld&) = delete;
  SoftWorld& operator=(const SoftWorld&) = delete;

  // one physics step: each hand's reaction held on the body it touches (added where
  // several press one body), the bodies due stepped
  void step(const HapticState* hands, std::size_t count) noexcept;
  void step(const HapticState& hand) noexcept;  // one hand

  std::size_t size() const noexcept { return bodies_.size(); }
  const SoftObjectModel& model(std::size_t i) const noexcept { return *bodies_[i].model; }
  const SoftBody& body(std::size_t i) const noexcept { return *bodies_[i].body; }
  // the body's display surface on its nodes now, world frame (finite: a frozen body's last
  // good state)
  std::vector<Eigen::Vector3d> surface_W(std::size_t i) const;
  // the largest node displacement from rest [m]
  double max_displacement_m(std::size_t i) const noexcept;
  // the force the hands put on body i at its last step [N] (zero out of contact)
  const Eigen::Vector3d& hand_force_n(std::size_t i) const noexcept { return bodies_[i].hand_f; }

  std::uint64_t faults() const noexcept;                   // over all bodies
  int frozen() const noexcept;                             // bodies frozen
  std::uint64_t steps() const noexcept { return steps_; }  // physics steps seen
  // the time of each soft step of one body [s] (0.1 us bins to 10 ms, then the overflow)
  const DurationHistogram& step_time() const noexcept { return *step_time_; }
  double step_ms_max() const noexcept { return step_ms_max_; }

 private:
  struct Body {
    std::shared_ptr<const SoftObjectModel> model;
    std::unique_ptr<SoftBody> body;
    std::vector<std::uint32_t> loaded;                 // nodes holding the hands' force now
    std::vector<Eigen::Vector3d> node_f;               // per node, the hands' force on it [N]
    Eigen::Vector3d hand_f = Eigen::Vector3d::Zero();  // the hands' total on it
  };
  void clear_hands() noexcept;
  void add_hand(const HapticState& hand) noexcept;

  std::vector<Body> bodies_;
  std::unique_ptr<DurationHistogram> step_time_;
  double step_ms_max_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace hapto::engine
