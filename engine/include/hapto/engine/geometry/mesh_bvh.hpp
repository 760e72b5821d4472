// mesh_bvh.hpp: the per-tick mesh queries, on Embree 3 (robust mode).
//
// Built once from a TriangleMesh (the mesh is copied into Embree's buffers); queries are
// const, thread-safe, allocation-free and never throw. Embree works in single
// precision; callers keep their own tolerances relative to the mesh scale. A deformable
// BVH (a soft body's surface) keeps its triangles and takes new vertices by refit():
// Embree's refit keeps the tree and recomputes its boxes (not while another thread
// queries it: docs/soft.md, Feeling it, triple-buffers them).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/geometry/triangle_mesh.hpp"

namespace hapto::engine {

struct RayHit {
  bool hit = false;
  double t = 0.0;  // along the segment, in [0, 1]
  std::uint32_t triangle = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit face normal (winding)
  double u = 0.0, v = 0.0;  // barycentric: point = (1-u-v) v0 + u v1 + v v2
};

struct ClosestPoint {
  bool found = false;
  double distance = 0.0;
  std::uint32_t triangle = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

struct MeshBvhDef {
  bool deformable = false;  // built for refit() (a dynamic scene, refit build quality)
};

class MeshBvh {
 public:
  // throws std::runtime_error when Embree cannot be initialised or the mesh is empty
  explicit MeshBvh(const TriangleMesh& mesh, MeshBvhDef def = {});
  ~MeshBvh();
  MeshBvh(const MeshBvh&) = delete;
  MeshBvh& operator=(const MeshBvh&) = delete;

  // first triangle crossed by the segment a -> b
  RayHit cast(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const noexcept;
  // closest point on the mesh within max_distance of p
  ClosestPoint closest(const Eigen::Vector3d& p, double max_distance) const noexcept;

  // a deformable BVH's vertices moved (as many as the mesh's, finite; their vertex normals
  // are recomputed when the mesh had some): false, and nothing changed, otherwise
  bool refit(const std::vector<Eigen::Vector3d>& vertices);
  bool deformable() const noexcept { return def_.deformable; }
  // the vertices' bounding-box diagonal now [m]
  double diagonal_m() const noexcept { return diagonal_m_; }

  const TriangleMesh& mesh() const noexcept { return mesh_; }
  double build_ms() const noexcept { return build_ms_; }
  std::size_t memory_bytes() const noexcept { return memory_bytes_; }
  // the Embree device the BVH was built on: one for every BVH alive in the process
  const void* device() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  TriangleMesh mesh_;
  MeshBvhDef def_;
  double diagonal_m_ = 0.0;
  double build_ms_ = 0.0;
  std::size_t memory_bytes_ = 0;
};

// closest point to p on triangle abc (Ericson, Real-Time Collision Detection 5.1.5)
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept;
// the barycentric coordinates (of a, b, c) of that closest point; false, w untouched, for a
// triangle of zero area
bool closest_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         Eigen::Vector3d& w) noexcept;

}  // namespace hapto::engine
