// soft_world.hpp: a scene's soft bodies, stepped on the physics thread beside Bullet.
//
// One SoftBody per SceneModel::soft entry, each stepped every physics_steps_per_step
// physics steps at its step_s. Each hand's reaction (minus the force the haptic loop puts
// on the hand, HapticState::force_W, while it touches the body's object) is spread over
// the free nodes within 1.5 cells of the contact point, so the hand dents it. After each
// step of a body, publish() gives every hand the deformed surface (a refitted BVH) and
// the local model of its contact: the compliance of its loaded patch over the next step,
// h^2 w^T A^-1 w from three solves with the step's own matrix (docs/soft.md, Feeling it).
// A body that blows up is frozen at its last good state and counted (faults()); what
// leaves here (positions, surfaces) is finite. Only the physics thread touches it.
#pragma once

#include <array>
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

  // a channel per body in a hand's exchange (before its loop is made), its surface at rest
  // published
  void add_channels(HapticExchange& exchange) const;
  // after step(): every body that stepped refits and publishes the hand's channel, with the
  // model of that hand's contact
  void publish(HapticExchange& exchange, std::size_t hand) noexcept;
  // the last step's model of hand `hand`'s contact with body i (valid: it loaded the body)
  const SoftContactModel& contact_model(std::size_t i, std::size_t hand) const noexcept {
    return bodies_[i].hands[hand].model;
  }
  int world_object(std::size_t i) const noexcept { return bodies_[i].world_object; }
  // body i stepped in the last physics step (publish() gives its surface then)
  bool stepped(std::size_t i) const noexcept { return bodies_[i].stepped; }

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
  // one hand's load on a body: its nodes and weights (summing to 1), the contact point's
  // own weights on the nodes (its surface triangle's embedding), and its model
  struct HandLoad {
    std::vector<std::uint32_t> nodes;
    std::vector<double> weights;
    std::vector<std::uint32_t> point_nodes;
    std::vector<double> point_weights;
    Eigen::Vector3d force_on_hand = Eigen::Vector3d::Zero();  // [N]
    std::array<Eigen::VectorXd, 3> response;  // A^-1 of each unit load (warm starts)
    SoftContactModel model;
  };
  struct Body {
    std::shared_ptr<const SoftObjectModel> model;
    std::unique_ptr<SoftBody> body;
    int world_object = -1;                             // its object in the haptic world
    std::vector<std::uint32_t> loaded;                 // nodes holding the hands' force now
    std::vector<Eigen::Vector3d> node_f;               // per node, the hands' force on it [N]
    Eigen::Vector3d hand_f = Eigen::Vector3d::Zero();  // the hands' total on it
    std::array<HandLoad, kMaxHands> hands;
    bool stepped = false;                  // in the last physics step
    std::vector<Eigen::Vector3d> surface;  // surface_W after the last step
    std::unique_ptr<MeshBvh> near;         // of it: the point a hand near the body would touch
    std::array<Eigen::VectorXd, 3> loads;  // the three solves' right-hand sides (work)
  };
  void clear_hands() noexcept;
  void add_hand(std::size_t index, const HapticState& hand) noexcept;
  void update_contact_models(Body& b) noexcept;
  // the load patch about p_W on the body's surface triangle (false: no free node near)
  static bool set_patch(const Body& b, const Eigen::Vector3d& p_W, std::uint32_t triangle,
                        HandLoad& load) noexcept;
  // where the point is on the body's nodes (HandLoad::point_*)
  static void locate_point(const Body& b, const Eigen::Vector3d& p_W, std::uint32_t triangle,
                           HandLoad& load) noexcept;
  static TriangleMesh surface_mesh(const Body& b);  // its surface now, world frame

  std::vector<Body> bodies_;
  std::unique_ptr<DurationHistogram> step_time_;
  double step_ms_max_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace hapto::engine
