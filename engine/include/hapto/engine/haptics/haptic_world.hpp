// haptic_world.hpp: one thread's world: the shared model and its own state.
//
// The model (haptic_model.hpp) never changes. What does, each object's pose (dynamic
// bodies) and whether it is felt (a body held in the hand), is this world's state, like
// MuJoCo's mjData beside its mjModel. The haptic thread keeps its own HapticWorld; a copy
// shares the model and copies the state, and set_pose() and set_enabled() allocate
// nothing. All coordinates are in the world frame W [m].
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/haptics/haptic_model.hpp"

namespace hapto::engine {

// the first surface a segment meets, over every object
struct WorldHit {
  bool hit = false;
  double t = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();         // outward face normal
  Eigen::Vector3d shaded_normal = Eigen::Vector3d::Zero();  // interpolated (meshes), else = normal
  int object = -1;                                          // index: meshes first, then primitives
  std::uint32_t triangle = 0;                               // meshes: the triangle hit
};

// the nearest surface point within a radius, over every object
struct WorldClosest {
  bool found = false;
  double distance = 0.0;  // from the query point; 0 when inside a primitive
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // from the surface towards the query
  int object = -1;
  std::uint32_t triangle = 0;
};

// what changes while a run goes on, per object (numbered as in the model)
struct HapticWorldState {
  std::vector<Eigen::Isometry3d> X_WO;  // where each object is
  std::vector<Eigen::Isometry3d> X_MW;  // per mesh: the inverse of its pose (cached)
  std::vector<char> enabled;            // felt by cast() and closest()
  std::vector<char> movable;            // set_movable() or set_pose() was called
  std::vector<char> culled;             // found through the broadphase (static, boxed)
  // per object: the deformed surface that stands for it now (a soft body's, world frame;
  // not owned), nullptr for the model's own
  std::vector<const MeshBvh*> deformed;
  // tested by every query (planes, moving objects), in index order; its capacity (every
  // object) survives copies, so set_movable() on a copy never allocates
  struct IndexList {
    std::vector<int> v;
    IndexList() = default;
    IndexList(const IndexList& o) { *this = o; }
    IndexList& operator=(const IndexList& o) {
      if (this != &o) {
        v.reserve(o.v.capacity());
        v.assign(o.v.begin(), o.v.end());
      }
      return *this;
    }
  } always;
  // a number no other state of any world has had: new at construction and with every
  // change of a pose, a surface, a movable or enabled flag; a copy keeps it while it is
  // the same state. Queries are pure functions of it (and of their arguments)
  std::uint64_t revision = 0;

  // every object where the model starts it, felt, static
  explicit HapticWorldState(const HapticModel& model);
};

class HapticWorld {
 public:
  // a new model from the definition
  explicit HapticWorld(HapticWorldDef def);
  // a world over a shared model, every object at its start
  explicit HapticWorld(std::shared_ptr<const HapticModel> model);

  // the segment from a_W to b_W
  WorldHit cast(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const noexcept;
  // the same against one object only (enabled or not)
  WorldHit cast_object(int object, const Eigen::Vector3d& a_W,
                       const Eigen::Vector3d& b_W) const noexcept;
  // the nearest surface point within radius of p_W
  WorldClosest closest(const Eigen::Vector3d& p_W, double radius) const noexcept;
  WorldClosest closest_object(int object, const Eigen::Vector3d& p_W, double radius) const noexcept;
  // true when p_W lies inside the object's solid (enabled or not): a primitive's signed
  // distance below zero; for a mesh, the first face met along each of the six axis
  // directions is met from behind, so only closed (or closed-enough) meshes have an inside
  bool contains(int object, const Eigen::Vector3d& p_W) const noexcept;
  // true when p lies over the mesh triangle (its projection inside it); false for
  // primitives, whose surfaces curve away from any tangent plane
  bool over_triangle(int object, std::uint32_t triangle, const Eigen::Vector3d& p_W) const noexcept;
  // force shading: the vertex normals of a mesh triangle interpolated at the point
  // nearest p_W on it (the face normal for primitives or meshes without normals)
  Eigen::Vector3d shaded_normal(int object, std::uint32_t triangle, const Eigen::Vector3d& p_W,
                                const Eigen::Vector3d& face_normal_W) const noexcept;

  // where an object is now (mesh frame or shape frame in the world), and moving it
  const Eigen::Isometry3d& pose(int object) const noexcept {
    return state_.X_WO[static_cast<std::size_t>(object)];
  }
  void set_pose(int object, const Eigen::Isometry3d& X_WO) noexcept;
  // an object that moves (a dynamic body) is tested by every query instead of through the
  // broadphase; set_pose() on any object does this too (without allocating)
  void set_movable(int object) noexcept;
  // true once set_movable() or set_pose() was called on it: its surfaces may have moved
  // since the last query
  bool movable(int object) const noexcept {
    return object >= 0 && object < object_count() &&
           state_.movable[static_cast<std::size_t>(object)];
  }
  bool broadphase_active() const noexcept { return model_->broadphase() != nullptr; }
  // a soft body's surface now (world frame, owned elsewhere and left alone while this
  // world uses it), standing for the object in every query; nullptr: the model's again.
  // The object is tested by every query from then on (set_movable)
  void set_deformed(int object, const MeshBvh* surface_W) noexcept;
  const MeshBvh* deformed(int object) const noexcept {
    return object >= 0 && object < object_count()
               ? state_.deformed[static_cast<std::size_t>(object)]
               : nullptr;
  }
  // a mesh now: the model's meshes, and any object with a deformed surface
  bool is_mesh_now(int object) const noexcept {
    return model_->is_mesh(object) || deformed(object) != nullptr;
  }
  // a disabled object is not met by cast() or closest() (e.g. a body held in the hand)
  void set_enabled(int object, bool enabled) noexcept;
  bool enabled(int object) const noexcept {
    return state_.enabled[static_cast<std::size_t>(object)] != 0;
  }

  const HapticModel& model() const noexcept { return *model_; }
  const std::shared_ptr<const HapticModel>& shared_model() const noexcept { return model_; }
  const HapticWorldState& state() const noexcept { return state_; }
  std::uint64_t revision() const noexcept { return state_.revision; }
  // the model's, for short
  const Material& material(int object) const noexcept { return model_->material(object); }
  const std::vector<WallDef>& walls() const noexcept { return model_->walls(); }
  const std::vector<GuidanceDef>& guidance() const noexcept { return model_->guidance(); }
  int object_count() const noexcept { return model_->object_count(); }
  double scale() const noexcept { return model_->scale(); }

 private:
  void cast_mesh(int object, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 WorldHit& best) const noexcept;
  void cast_primitive_object(int object, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             WorldHit& best) const noexcept;
  void closest_in(int object, const Eigen::Vector3d& p_W, WorldClosest& best) const noexcept;
  // a mesh object's BVH now, and its mesh frame M (identity for a deformed surface)
  const MeshBvh& bvh_now(int object) const noexcept;
  const Eigen::Isometry3d& X_WM(int object) const noexcept;
  const Eigen::Isometry3d& X_MW(int object) const noexcept;
  // the objects a query over the box [lo, hi] must test, in index order; false: all of them
  bool candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int* out,
                  int& count) const noexcept;

  std::shared_ptr<const HapticModel> model_;
  HapticWorldState state_;
};

}  // namespace hapto::engine
