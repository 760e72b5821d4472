// haptic_world.cpp: casting a segment against every object.
#include "hapto/engine/haptic_world.hpp"

#include <algorithm>

#include <Eigen/Geometry>
#include <stdexcept>

namespace hapto::engine {

HapticWorld::HapticWorld(HapticWorldDef def) : def_(std::move(def)) {
  // tolerances scale with the smallest thing in the world
  double s = 1e9;
  for (const MeshObjectDef& m : def_.meshes) {
    if (!m.bvh) throw std::invalid_argument("HapticWorld: a mesh object has no BVH");
    s = std::min(s, m.bvh->mesh().scale());
  }
  for (const PrimitiveDef& p : def_.primitives) {
    if (p.kind == ShapeKind::sphere) s = std::min(s, 2.0 * p.radius);
    if (p.kind == ShapeKind::box) s = std::min(s, 2.0 * p.half_extent.norm());
    if (p.kind == ShapeKind::capsule) s = std::min(s, 2.0 * (p.radius + p.half_length));
  }
  for (const WallDef& w : def_.walls) {
    if (!(w.normal.norm() > 0.0)) throw std::invalid_argument("HapticWorld: a wall has no normal");
  }
  scale_ = std::max(1e-3, s > 1e8 ? 1.0 : s);
  for (const MeshObjectDef& m : def_.meshes) X_MW_.push_back(m.X_WM.inverse());
  enabled_.assign(static_cast<std::size_t>(object_count()), 1);
}

const Eigen::Isometry3d& HapticWorld::pose(int object) const noexcept {
  const auto n_mesh = static_cast<int>(def_.meshes.size());
  if (object < n_mesh) return def_.meshes[static_cast<std::size_t>(object)].X_WM;
  return def_.primitives[static_cast<std::size_t>(object - n_mesh)].X_WS;
}

void HapticWorld::set_pose(int object, const Eigen::Isometry3d& X_WO) noexcept {
  if (object < 0 || object >= object_count()) return;
  const auto n_mesh = static_cast<int>(def_.meshes.size());
  if (object < n_mesh) {
    const auto i = static_cast<std::size_t>(object);
    def_.meshes[i].X_WM = X_WO;
    X_MW_[i] = X_WO.inverse();
  } else {
    def_.primitives[static_cast<std::size_t>(object - n_mesh)].X_WS = X_WO;
  }
}

void HapticWorld::set_enabled(int object, bool enabled) noexcept {
  if (object < 0 || object >= object_count()) return;
  enabled_[static_cast<std::size_t>(object)] = enabled ? 1 : 0;
}

const Material& HapticWorld::material(int object) const noexcept {
  const auto n_mesh = static_cast<int>(def_.meshes.size());
  if (object < n_mesh) return def_.meshes[static_cast<std::size_t>(object)].material;
  return def_.primitives[static_cast<std::size_t>(object - n_mesh)].material;
}

void HapticWorld::cast_mesh(std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            WorldHit& best) const noexcept {
  // in the mesh's own frame
  const MeshObjectDef& m = def_.meshes[i];
  const Eigen::Vector3d a_M = X_MW_[i] * a, b_M = X_MW_[i] * b;
  RayHit h = m.bvh->cast(a_M, b_M);
  // one-sided meshes: a back face is passed through; cast on from just beyond it
  for (int pass = 0; pass < 8 && !m.material.two_sided && h.hit && h.normal.dot(b_M - a_M) > 0.0;
       ++pass) {
    const double t0 = h.t + 1e-9;
    h = m.bvh->cast(a_M + t0 * (b_M - a_M), b_M);
    if (h.hit) h.t = t0 + h.t * (1.0 - t0);
  }
  if (!h.hit || h.t >= best.t || (!m.material.two_sided && h.normal.dot(b_M - a_M) > 0.0)) return;
  best.hit = true;
  best.t = h.t;
  best.object = static_cast<int>(i);
  best.normal = m.X_WM.linear() * h.normal;
  best.shaded_normal = best.normal;
  best.triangle = h.triangle;
}

void HapticWorld::cast_primitive_object(std::size_t i, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, WorldHit& best) const noexcept {
  const SurfaceHit h = cast_primitive(def_.primitives[i], a, b);
  if (!h.hit || h.t >= best.t) return;
  best.hit = true;
  best.t = h.t;
  best.object = static_cast<int>(def_.meshes.size() + i);
  best.normal = h.normal;
  best.shaded_normal = h.normal;
}

WorldHit HapticWorld::cast(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const noexcept {
  WorldHit best;
  best.t = 2.0;
  // meshes, then primitives; the nearest hit wins
  for (std::size_t i = 0; i < def_.meshes.size(); ++i) {
    if (enabled_[i]) cast_mesh(i, a, b, best);
  }
  const std::size_t n_mesh = def_.meshes.size();
  for (std::size_t i = 0; i < def_.primitives.size(); ++i) {
    if (enabled_[n_mesh + i]) cast_primitive_object(i, a, b, best);
  }
  if (best.hit) {
    best.point = a + best.t * (b - a);
    best.shaded_normal = shaded_normal(best.object, best.triangle, best.point, best.normal);
  }
  return best;
}

WorldHit HapticWorld::cast_object(int object, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b) const noexcept {
  WorldHit best;
  best.t = 2.0;
  if (object < 0 || object >= object_count()) return best;
  const auto i = static_cast<std::size_t>(object);
  const std::size_t n_mesh = def_.meshes.size();
  if (i < n_mesh) {
    cast_mesh(i, a, b, best);
  } else {
    cast_primitive_object(i - n_mesh, a, b, best);
  }
  if (best.hit) {
    best.point = a + best.t * (b - a);
    best.shaded_normal = shaded_normal(best.object, best.triangle, best.point, best.normal);
  }
  return best;
}

void HapticWorld::closest_in(std::size_t object, const Eigen::Vector3d& p,
                             WorldClosest& best) const noexcept {
  const std::size_t n_mesh = def_.meshes.size();
  if (object < n_mesh) {
    // meshes: Embree's point query in the mesh frame
    const MeshObjectDef& m = def_.meshes[object];
    const ClosestPoint c = m.bvh->closest(X_MW_[object] * p, best.distance);
    if (!c.found || c.distance >= best.distance) return;
    best.found = true;
    best.distance = c.distance;
    best.point = m.X_WM * c.point;
    best.normal = c.distance > 0.0 ? Eigen::Vector3d((p - best.point) / c.distance)
                                   : m.X_WM.linear() * m.bvh->mesh().face_normal(c.triangle);
    best.object = static_cast<int>(object);
    best.triangle = c.triangle;
    return;
  }
  // primitives: their distance functions
  const SurfacePoint c = closest_on_primitive(def_.primitives[object - n_mesh], p);
  const double d = std::max(0.0, c.signed_distance);
  if (d >= best.distance) return;
  best.found = true;
  best.distance = d;
  best.point = c.point;
  best.normal = c.normal;
  best.object = static_cast<int>(object);
}

WorldClosest HapticWorld::closest(const Eigen::Vector3d& p, double radius) const noexcept {
  WorldClosest best;
  best.distance = radius;
  for (std::size_t i = 0; i < enabled_.size(); ++i) {
    if (enabled_[i]) closest_in(i, p, best);
  }
  return best;
}

WorldClosest HapticWorld::closest_object(int object, const Eigen::Vector3d& p,
                                         double radius) const noexcept {
  WorldClosest best;
  best.distance = radius;
  if (object >= 0 && object < object_count()) closest_in(static_cast<std::size_t>(object), p, best);
  return best;
}

bool HapticWorld::over_triangle(int object, std::uint32_t triangle,
                                const Eigen::Vector3d& p_W) const noexcept {
  if (object < 0 || object >= static_cast<int>(def_.meshes.size())) return false;
  const MeshObjectDef& m = def_.meshes[static_cast<std::size_t>(object)];
  const TriangleMesh& mesh = m.bvh->mesh();
  const auto& tri = mesh.triangles[triangle];
  const Eigen::Vector3d p = X_MW_[static_cast<std::size_t>(object)] * p_W;
  const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
  // the projection is inside when it is on the inner side of all three edges
  const Eigen::Vector3d n = (b - a).cross(c - a);
  return (b - a).cross(p - a).dot(n) >= 0.0 && (c - b).cross(p - b).dot(n) >= 0.0 &&
         (a - c).cross(p - c).dot(n) >= 0.0;
}

Eigen::Vector3d HapticWorld::shaded_normal(int object, std::uint32_t triangle,
                                           const Eigen::Vector3d& p_W,
                                           const Eigen::Vector3d& face_normal_W) const noexcept {
  if (object < 0 || object >= static_cast<int>(def_.meshes.size())) return face_normal_W;
  const MeshObjectDef& m = def_.meshes[static_cast<std::size_t>(object)];
  const TriangleMesh& mesh = m.bvh->mesh();
  if (!m.material.force_shading || mesh.vertex_normals.empty()) return face_normal_W;
  // barycentric coordinates of the nearest point on the triangle
  const auto& tri = mesh.triangles[triangle];
  const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
  const Eigen::Vector3d q =
      closest_on_triangle(X_MW_[static_cast<std::size_t>(object)] * p_W, a, b, c);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area = n.squaredNorm();
  if (!(area > 0.0)) return face_normal_W;
  const double wb = (q - a).cross(c - a).dot(n) / area;
  const double wc = (b - a).cross(q - a).dot(n) / area;
  const Eigen::Vector3d s = (1.0 - wb - wc) * mesh.vertex_normals[tri[0]].cast<double>() +
                            wb * mesh.vertex_normals[tri[1]].cast<double>() +
                            wc * mesh.vertex_normals[tri[2]].cast<double>();
  if (!(s.norm() > 0.0)) return face_normal_W;
  Eigen::Vector3d out = m.X_WM.linear() * s.normalized();
  // the proxy may touch the back of an open shell: shade on the side it touches
  if (out.dot(face_normal_W) < 0.0) out = -out;
  return out;
}

}  // namespace hapto::engine
