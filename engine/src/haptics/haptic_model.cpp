// haptic_model.cpp: checking the definition, the length scale and the broadphase.
#include "hapto/engine/haptics/haptic_model.hpp"

#include <algorithm>
#include <stdexcept>

#include "../geometry/world_broadphase.hpp"

namespace hapto::engine {

namespace {

// tolerances scale with the smallest thing in the world
double smallest_size(const HapticWorldDef& def) {
  double s = 1e9;
  for (const MeshObjectDef& m : def.meshes) s = std::min(s, m.bvh->mesh().scale());
  for (const PrimitiveDef& p : def.primitives) {
    if (p.kind == ShapeKind::sphere) s = std::min(s, 2.0 * p.radius);
    if (p.kind == ShapeKind::box) s = std::min(s, 2.0 * p.half_extent.norm());
    if (p.kind == ShapeKind::capsule) s = std::min(s, 2.0 * (p.radius + p.half_length));
  }
  return std::max(1e-3, s > 1e8 ? 1.0 : s);
}

// a mesh's box in its own frame
void vertex_box(const TriangleMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(1e300);
  hi = -lo;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    lo = lo.cwiseMin(v.cast<double>());
    hi = hi.cwiseMax(v.cast<double>());
  }
}

}  // namespace

HapticModel::HapticModel(HapticWorldDef def) : def_(std::move(def)) {
  for (const MeshObjectDef& m : def_.meshes) {
    if (!m.bvh) throw std::invalid_argument("HapticWorld: a mesh object has no BVH");
  }
  for (const WallDef& w : def_.walls) {
    if (!(w.normal.norm() > 0.0)) throw std::invalid_argument("HapticWorld: a wall has no normal");
  }
  scale_ = smallest_size(def_);
  in_broadphase_.assign(static_cast<std::size_t>(object_count()), 0);

  // the broadphase: every bounded object's box (meshes: their vertices' box)
  std::vector<BroadphaseObject> boxed;
  for (int i = 0; i < mesh_count(); ++i) {
    Eigen::Vector3d lo, hi;
    vertex_box(mesh(i).bvh->mesh(), lo, hi);
    mesh_reach_.push_back(4.0 * (hi - lo).norm() + 1e-3);
    BroadphaseObject b;
    b.index = i;
    b.X_WB = mesh(i).X_WM * Eigen::Translation3d(0.5 * (lo + hi));
    b.half_extent = 0.5 * (hi - lo);
    boxed.push_back(b);
  }
  for (int i = mesh_count(); i < object_count(); ++i) {
    const PrimitiveDef& p = primitive(i);
    if (p.kind == ShapeKind::plane) continue;  // unbounded: tested by every query
    BroadphaseObject b;
    b.index = i;
    b.X_WB = p.X_WS;
    b.half_extent = p.kind == ShapeKind::box ? p.half_extent
                    : p.kind == ShapeKind::sphere
                        ? Eigen::Vector3d::Constant(p.radius)
                        : Eigen::Vector3d(p.radius, p.radius, p.radius + p.half_length);
    boxed.push_back(b);
  }
  if (static_cast<int>(boxed.size()) >= def_.broadphase_min_objects) {
    broadphase_ = std::make_unique<const WorldBroadphase>(boxed);
    for (const BroadphaseObject& b : boxed) in_broadphase_[static_cast<std::size_t>(b.index)] = 1;
  }
}

HapticModel::~HapticModel() = default;

}  // namespace hapto::engine
