// haptic_world.cpp: casting a segment against every object.
#include "hapto/engine/haptics/haptic_world.hpp"

#include <algorithm>

#include "../geometry/world_broadphase.hpp"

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
  const auto n = static_cast<std::size_t>(object_count());
  enabled_.assign(n, 1);
  movable_.assign(n, 0);
  culled_.assign(n, 0);
  always_.v.reserve(n);

  // the broadphase: every bounded object's box (meshes: their vertices' box)
  std::vector<BroadphaseObject> boxed;
  for (std::size_t i = 0; i < def_.meshes.size(); ++i) {
    const TriangleMesh& mesh = def_.meshes[i].bvh->mesh();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const Eigen::Vector3f& v : mesh.vertices) {
      lo = lo.cwiseMin(v.cast<double>());
      hi = hi.cwiseMax(v.cast<double>());
    }
    mesh_reach_.push_back(4.0 * (hi - lo).norm() + 1e-3);
    BroadphaseObject b;
    b.index = static_cast<int>(i);
    b.X_WB = def_.meshes[i].X_WM * Eigen::Translation3d(0.5 * (lo + hi));
    b.half_extent = 0.5 * (hi - lo);
    boxed.push_back(b);
  }
  for (std::size_t i = 0; i < def_.primitives.size(); ++i) {
    const PrimitiveDef& p = def_.primitives[i];
    const int index = static_cast<int>(def_.meshes.size() + i);
    if (p.kind == ShapeKind::plane) {
      always_.v.push_back(index);
      continue;
    }
    BroadphaseObject b;
    b.index = index;
    b.X_WB = p.X_WS;
    b.half_extent = p.kind == ShapeKind::box ? p.half_extent
                    : p.kind == ShapeKind::sphere
                        ? Eigen::Vector3d::Constant(p.radius)
                        : Eigen::Vector3d(p.radius, p.radius, p.radius + p.half_length);
    boxed.push_back(b);
  }
  if (static_cast<int>(boxed.size()) >= def_.broadphase_min_objects) {
    broadphase_ = std::make_shared<const WorldBroadphase>(boxed);
    for (const BroadphaseObject& b : boxed) culled_[static_cast<std::size_t>(b.index)] = 1;
  }
}

void HapticWorld::set_movable(int object) noexcept {
  if (object < 0 || object >= object_count()) return;
  movable_[static_cast<std::size_t>(object)] = 1;
  auto& c = culled_[static_cast<std::size_t>(object)];
  if (!c) return;
  c = 0;
  // (reserved for every object at construction: this never allocates)
  always_.v.insert(std::upper_bound(always_.v.begin(), always_.v.end(), object), object);
}

bool HapticWorld::candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int* out,
                             int& count) const noexcept {
  count = 0;
  if (!broadphase_) return false;
  constexpr int kCapacity = 64;
  int found = 0;
  if (!broadphase_->overlapping(lo, hi, out, kCapacity, found)) return false;
  // keep the static objects the tree found (a moved one is in always_), add always_, sort
  for (int k = 0; k < found; ++k) {
    if (culled_[static_cast<std::size_t>(out[k])]) out[count++] = out[k];
  }
  for (int a : always_.v) {
    if (count == 2 * kCapacity) return false;
    out[count++] = a;
  }
  std::sort(out, out + count);
  return true;
}

const Eigen::Isometry3d& HapticWorld::pose(int object) const noexcept {
  const auto n_mesh = static_cast<int>(def_.meshes.size());
  if (object < n_mesh) return def_.meshes[static_cast<std::size_t>(object)].X_WM;
  return def_.primitives[static_cast<std::size_t>(object - n_mesh)].X_WS;
}

void HapticWorld::set_pose(int object, const Eigen::Isometry3d& X_WO) noexcept {
  if (object < 0 || object >= object_count()) return;
  set_movable(object);  // its box in the broadphase no longer holds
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

bool HapticWorld::contains(int object, const Eigen::Vector3d& p_W) const noexcept {
  if (object < 0 || object >= object_count() || !p_W.allFinite()) return false;
  const std::size_t n_mesh = def_.meshes.size();
  const auto i = static_cast<std::size_t>(object);
  if (i >= n_mesh)
    return closest_on_primitive(def_.primitives[i - n_mesh], p_W).signed_distance < 0.0;
  // from inside a closed mesh every ray leaves through the back of a face
  const MeshObjectDef& m = def_.meshes[i];
  const Eigen::Vector3d p_M = X_MW_[i] * p_W;
  const double reach = mesh_reach_[i];
  for (int axis = 0; axis < 6; ++axis) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[axis / 2] = axis % 2 == 0 ? reach : -reach;
    const RayHit h = m.bvh->cast(p_M, p_M + d);
    if (!h.hit || !(h.normal.dot(d) > 0.0)) return false;
  }
  return true;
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

WorldHit HapticWorld::cast(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const noexcept {
  WorldHit best;
  best.t = 2.0;
  // the objects the segment's box can reach (all, without a broadphase), in index order:
  // meshes, then primitives; the nearest hit wins
  const std::size_t n_mesh = def_.meshes.size();
  auto test = [&](std::size_t i) {
    if (!enabled_[i]) return;
    if (i < n_mesh) {
      cast_mesh(i, a_W, b_W, best);
    } else {
      cast_primitive_object(i - n_mesh, a_W, b_W, best);
    }
  };
  int cand[128];
  int n = 0;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-9 + 1e-6 * scale_);
  if (candidates(a_W.cwiseMin(b_W) - pad, a_W.cwiseMax(b_W) + pad, cand, n)) {
    for (int k = 0; k < n; ++k) test(static_cast<std::size_t>(cand[k]));
  } else {
    for (std::size_t i = 0; i < enabled_.size(); ++i) test(i);
  }
  if (best.hit) {
    best.point = a_W + best.t * (b_W - a_W);
    best.shaded_normal = shaded_normal(best.object, best.triangle, best.point, best.normal);
  }
  return best;
}

WorldHit HapticWorld::cast_object(int object, const Eigen::Vector3d& a_W,
                                  const Eigen::Vector3d& b_W) const noexcept {
  WorldHit best;
  best.t = 2.0;
  if (object < 0 || object >= object_count()) return best;
  const auto i = static_cast<std::size_t>(object);
  const std::size_t n_mesh = def_.meshes.size();
  if (i < n_mesh) {
    cast_mesh(i, a_W, b_W, best);
  } else {
    cast_primitive_object(i - n_mesh, a_W, b_W, best);
  }
  if (best.hit) {
    best.point = a_W + best.t * (b_W - a_W);
    best.shaded_normal = shaded_normal(best.object, best.triangle, best.point, best.normal);
  }
  return best;
}

void HapticWorld::closest_in(std::size_t object, const Eigen::Vector3d& p_W,
                             WorldClosest& best) const noexcept {
  const std::size_t n_mesh = def_.meshes.size();
  if (object < n_mesh) {
    // meshes: Embree's point query in the mesh frame
    const MeshObjectDef& m = def_.meshes[object];
    const Eigen::Vector3d p_M = X_MW_[object] * p_W;
    const ClosestPoint c = m.bvh->closest(p_M, best.distance);
    if (!c.found || c.distance >= best.distance) return;
    // one-sided meshes: a face seen from behind is not there (the sphere proxy leaves a
    // one-sided mesh from inside); the nearest triangle decides, a farther front face
    // behind a nearer back face waits for the next query
    if (!m.material.two_sided && c.distance > 0.0 &&
        (p_M - c.point).dot(m.bvh->mesh().face_normal(c.triangle)) < 0.0) {
      return;
    }
    best.found = true;
    best.distance = c.distance;
    best.point = m.X_WM * c.point;
    best.normal = c.distance > 0.0 ? Eigen::Vector3d((p_W - best.point) / c.distance)
                                   : m.X_WM.linear() * m.bvh->mesh().face_normal(c.triangle);
    best.object = static_cast<int>(object);
    best.triangle = c.triangle;
    return;
  }
  // primitives: their distance functions
  const SurfacePoint c = closest_on_primitive(def_.primitives[object - n_mesh], p_W);
  const double d = std::max(0.0, c.signed_distance);
  if (d >= best.distance) return;
  best.found = true;
  best.distance = d;
  best.point = c.point;
  best.normal = c.normal;
  best.object = static_cast<int>(object);
}

WorldClosest HapticWorld::closest(const Eigen::Vector3d& p_W, double radius) const noexcept {
  WorldClosest best;
  best.distance = radius;
  int cand[128];
  int n = 0;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius + 1e-9 + 1e-6 * scale_);
  if (candidates(p_W - r, p_W + r, cand, n)) {
    for (int k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(cand[k]);
      if (enabled_[i]) closest_in(i, p_W, best);
    }
  } else {
    for (std::size_t i = 0; i < enabled_.size(); ++i) {
      if (enabled_[i]) closest_in(i, p_W, best);
    }
  }
  return best;
}

WorldClosest HapticWorld::closest_object(int object, const Eigen::Vector3d& p_W,
                                         double radius) const noexcept {
  WorldClosest best;
  best.distance = radius;
  if (object >= 0 && object < object_count())
    closest_in(static_cast<std::size_t>(object), p_W, best);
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
