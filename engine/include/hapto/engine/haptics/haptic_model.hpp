// haptic_model.hpp: what the hand can touch, built once and never changed.
//
// The model (like MuJoCo's mjModel) holds the shapes at their starting poses, the meshes
// with their BVHs, materials, walls, the broadphase over the objects that start static,
// and the length scale tolerances follow. It is shared, read only, by every thread; what
// changes while a run goes on (poses, which objects are felt) is a HapticWorld's state,
// one per thread (haptic_world.hpp). All coordinates are in the world frame W [m].
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/geometry/fixture_def.hpp"
#include "hapto/engine/geometry/material.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/shapes.hpp"

namespace hapto::engine {

struct MeshObjectDef {
  std::shared_ptr<const MeshBvh> bvh;
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  // mesh frame in the world (start)
  Material material;
};

struct HapticWorldDef {
  std::vector<MeshObjectDef> meshes;
  std::vector<PrimitiveDef> primitives;  // X_WS: where each starts
  std::vector<WallDef> walls;
  std::vector<GuidanceDef> guidance;  // virtual fixtures pulling the tool onto a guide
  // FCL's dynamic AABB tree culls the objects a query tests once the world has this many
  // bounded objects (planes are always tested); a large value turns it off
  int broadphase_min_objects = 8;
};

class WorldBroadphase;

class HapticModel {
 public:
  // throws std::invalid_argument on a mesh without a BVH or a wall without a normal
  explicit HapticModel(HapticWorldDef def);
  ~HapticModel();
  HapticModel(const HapticModel&) = delete;
  HapticModel& operator=(const HapticModel&) = delete;

  const HapticWorldDef& def() const noexcept { return def_; }
  // objects are numbered meshes first, then primitives
  int object_count() const noexcept {
    return static_cast<int>(def_.meshes.size() + def_.primitives.size());
  }
  int mesh_count() const noexcept { return static_cast<int>(def_.meshes.size()); }
  bool is_mesh(int object) const noexcept { return object >= 0 && object < mesh_count(); }
  const MeshObjectDef& mesh(int object) const noexcept {
    return def_.meshes[static_cast<std::size_t>(object)];
  }
  const PrimitiveDef& primitive(int object) const noexcept {
    return def_.primitives[static_cast<std::size_t>(object - mesh_count())];
  }
  const Material& material(int object) const noexcept {
    return is_mesh(object) ? mesh(object).material : primitive(object).material;
  }
  // where an object starts (mesh frame or shape frame in the world)
  const Eigen::Isometry3d& start_pose(int object) const noexcept {
    return is_mesh(object) ? mesh(object).X_WM : primitive(object).X_WS;
  }
  const std::vector<WallDef>& walls() const noexcept { return def_.walls; }
  const std::vector<GuidanceDef>& guidance() const noexcept { return def_.guidance; }
  // the length scale tolerances follow: the smallest object's size (at least 1 mm)
  double scale() const noexcept { return scale_; }
  // per mesh: a ray this long leaves it from anywhere inside [m]
  double mesh_reach(int object) const noexcept {
    return mesh_reach_[static_cast<std::size_t>(object)];
  }
  // the broadphase over the bounded objects at their starting poses (null: off)
  const WorldBroadphase* broadphase() const noexcept { return broadphase_.get(); }
  // per object: its box is in the broadphase
  bool in_broadphase(int object) const noexcept {
    return in_broadphase_[static_cast<std::size_t>(object)] != 0;
  }

 private:
  HapticWorldDef def_;
  double scale_ = 1.0;
  std::vector<double> mesh_reach_;
  std::unique_ptr<const WorldBroadphase> broadphase_;
  std::vector<char> in_broadphase_;
};

}  // namespace hapto::engine
