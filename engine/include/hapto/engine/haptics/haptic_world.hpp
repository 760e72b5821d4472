// haptic_world.hpp: the immutable set of things the hand can touch.
//
// Built once (meshes with their BVHs, primitives, walls, materials). The shapes never
// change; what may change is each object's pose (dynamic bodies) and whether it is felt:
// the haptic thread keeps its own copy for that (copying shares the BVHs) and sets poses
// between queries with set_pose(), which allocates nothing. All coordinates are in the
// world frame W [m].
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/geometry/material.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/shapes.hpp"

namespace hapto::engine {

struct MeshObjectDef {
  std::shared_ptr<const MeshBvh> bvh;
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  // mesh frame in the world
  Material material;
};

struct HapticWorldDef {
  std::vector<MeshObjectDef> meshes;
  std::vector<PrimitiveDef> primitives;
  std::vector<WallDef> walls;
  // FCL's dynamic AABB tree culls the objects a query tests once the world has this many
  // bounded objects (planes are always tested); a large value turns it off
  int broadphase_min_objects = 8;
};

class WorldBroadphase;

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

class HapticWorld {
 public:
  explicit HapticWorld(HapticWorldDef def);

  // the segment from a_W to b_W
  WorldHit cast(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const noexcept;
  // the same against one object only (enabled or not)
  WorldHit cast_object(int object, const Eigen::Vector3d& a_W,
                       const Eigen::Vector3d& b_W) const noexcept;
  // the nearest surface point within radius of p_W
  WorldClosest closest(const Eigen::Vector3d& p_W, double radius) const noexcept;
  WorldClosest closest_object(int object, const Eigen::Vector3d& p_W, double radius) const noexcept;
  const Material& material(int object) const noexcept;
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
  // where an object is (mesh frame or shape frame in the world), and moving it
  const Eigen::Isometry3d& pose(int object) const noexcept;
  void set_pose(int object, const Eigen::Isometry3d& X_WO) noexcept;
  // an object that moves (a dynamic body) is tested by every query instead of through the
  // broadphase; set_pose() on any object does this too (without allocating)
  void set_movable(int object) noexcept;
  // true once set_movable() or set_pose() was called on it: its surfaces may have moved
  // since the last query
  bool movable(int object) const noexcept {
    return object >= 0 && object < object_count() && movable_[static_cast<std::size_t>(object)];
  }
  bool broadphase_active() const noexcept { return broadphase_ != nullptr; }
  // a disabled object is not met by cast() or closest() (e.g. a body held in the hand)
  void set_enabled(int object, bool enabled) noexcept;
  bool enabled(int object) const noexcept {
    return enabled_[static_cast<std::size_t>(object)] != 0;
  }
  const std::vector<WallDef>& walls() const noexcept { return def_.walls; }
  const HapticWorldDef& def() const noexcept { return def_; }
  int object_count() const noexcept {
    return static_cast<int>(def_.meshes.size() + def_.primitives.size());
  }
  // the length scale tolerances follow: the smallest object's size (at least 1 mm)
  double scale() const noexcept { return scale_; }

 private:
  void cast_mesh(std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 WorldHit& best) const noexcept;
  void cast_primitive_object(std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             WorldHit& best) const noexcept;
  void closest_in(std::size_t object, const Eigen::Vector3d& p_W,
                  WorldClosest& best) const noexcept;
  // the objects a query over the box [lo, hi] must test, in index order; false: all of them
  bool candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int* out,
                  int& count) const noexcept;

  HapticWorldDef def_;
  std::vector<Eigen::Isometry3d> X_MW_;  // per mesh: the inverse of its pose (cached)
  std::vector<double> mesh_reach_;       // per mesh: a ray this long leaves it from anywhere [m]
  std::vector<char> enabled_;            // per object
  std::vector<char> movable_;            // per object: set_movable() was called
  std::shared_ptr<const WorldBroadphase> broadphase_;  // static objects (null: off)
  std::vector<char> culled_;                           // per object: found through the broadphase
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
  } always_;
  double scale_ = 1.0;
};

}  // namespace hapto::engine
