// soft_contact.hpp: soft bodies resting on static objects (frictionless, unilateral).
//
//   SoftBody body(mesh, def);
//   body.add_obstacle(SoftObstacle::of_primitive(tray));   // a box, plane, sphere, capsule
//   body.add_obstacle(SoftObstacle::of_mesh(bvh, X_WM, reach));  // a closed mesh
//
// Each step (docs/soft.md, Contact), a free node whose position predicted from its
// velocity (x + h v) is inside an obstacle, or that the obstacle pushed at the last step,
// has its velocity along the obstacle's outward normal held at 0 in the implicit solve: it
// slides on the surface and the body rests on it. After the solve each held node's push
// n . (A v - b) / h is the obstacle's reaction on it; a node the obstacle would pull is let
// go at the next step. A node the solve still moved inside is put back on the surface with
// its inward velocity removed (that impulse counts in the reaction too). A node inside an
// obstacle in the body's rest state never touches that obstacle.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/shapes.hpp"

namespace hapto::engine {

struct SoftObstacle {
  bool is_mesh = false;
  PrimitiveDef primitive;                                  // X_WS: where it stands
  std::shared_ptr<const MeshBvh> mesh;                     // closed, in its own frame M
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  // the mesh's pose
  // a mesh's nodes are looked for within this distance of its surface [m]
  double reach_m = 0.01;

  static SoftObstacle of_primitive(const PrimitiveDef& p);
  static SoftObstacle of_mesh(std::shared_ptr<const MeshBvh> bvh, const Eigen::Isometry3d& X_WM,
                              double reach_m);
};

// the obstacle's surface point nearest p_W: signed distance (negative inside) and outward
// normal, world frame; a mesh's point farther than reach_m is reported far outside
SurfacePoint closest_on_obstacle(const SoftObstacle& o, const Eigen::Vector3d& p_W) noexcept;

// the active set of one body (SoftBody owns one)
class SoftContacts {
 public:
  void reset(std::size_t nodes);
  // a new obstacle; the nodes inside it at x (the rest state) are left out of it
  void add(const SoftObstacle& o, const Eigen::VectorXd& x);
  bool empty() const noexcept { return obstacles_.empty(); }

  // the nodes held along a normal this step (fixed nodes never)
  void detect(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double h,
              const std::vector<bool>& fixed) noexcept;
  const std::vector<std::uint32_t>& nodes() const noexcept { return nodes_; }
  const std::vector<Eigen::Vector3d>& normals() const noexcept { return normals_; }

  // after the solve of A v = b: each held node's push, the pulled ones let go next step
  void settle(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
              const Eigen::VectorXd& v, double h) noexcept;
  // no node left inside an obstacle (x moved onto it, the inward velocity removed)
  void project(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& mass, double h,
               const std::vector<bool>& fixed) noexcept;

  // the obstacles' total force on the body at the last step [N], and its nodes touching
  const Eigen::Vector3d& force_n() const noexcept { return force_; }
  std::size_t touching() const noexcept { return touching_; }

 private:
  struct Entry {
    SoftObstacle obstacle;
    std::vector<bool> excluded;  // per node: inside it at rest
    Eigen::AlignedBox3d box_W;   // a mesh's bounds grown by reach_m (the nodes tested)
  };
  // the deepest obstacle point of node n at p (signed distance, normal), if any is near
  bool nearest(std::size_t n, const Eigen::Vector3d& p, SurfacePoint& out) const noexcept;

  std::vector<Entry> obstacles_;
  std::vector<std::uint32_t> nodes_;
  std::vector<Eigen::Vector3d> normals_;
  std::vector<bool> pushed_;  // per node: pushed at the last step
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  std::size_t touching_ = 0;
};

}  // namespace hapto::engine
