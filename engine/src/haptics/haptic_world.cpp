// haptic_world.cpp: one thread's world state, and the queries over the model at it.
#include "hapto/engine/haptics/haptic_world.hpp"

#include <algorithm>
#include <atomic>

#include "../geometry/world_broadphase.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

namespace hapto::engine {

namespace {

// revisions are numbered across every world of the process, so no two states share one
std::atomic<std::uint64_t> next_revision{1};

std::uint64_t fresh_revision() noexcept {
  return next_revision.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

HapticWorldState::HapticWorldState(const HapticModel& model) : revision(fresh_revision()) {
  const auto n = static_cast<std::size_t>(model.object_count());
  X_WO.reserve(n);
  for (int i = 0; i < model.object_count(); ++i) X_WO.push_back(model.start_pose(i));
  for (int i = 0; i < model.mesh_count(); ++i) X_MW.push_back(model.start_pose(i).inverse());
  enabled.assign(n, 1);
  movable.assign(n, 0);
  culled.assign(n, 0);
  deformed.assign(n, nullptr);
  always.v.reserve(n);
  for (int i = 0; i < model.object_count(); ++i) {
    if (model.in_broadphase(i)) {
      culled[static_cast<std::size_t>(i)] = 1;
    } else if (!model.is_mesh(i) && model.primitive(i).kind == ShapeKind::plane) {
      always.v.push_back(i);  // unbounded
    }
  }
}

HapticWorld::HapticWorld(HapticWorldDef def)
    : HapticWorld(std::make_shared<const HapticModel>(std::move(def))) {}

HapticWorld::HapticWorld(std::shared_ptr<const HapticModel> model)
    : model_(model ? std::move(model) : throw std::invalid_argument("HapticWorld: no model")),
      state_(*model_) {}

void HapticWorld::set_movable(int object) noexcept {
  if (object < 0 || object >= object_count()) return;
  const auto i = static_cast<std::size_t>(object);
  if (!state_.movable[i]) state_.revision = fresh_revision();
  state_.movable[i] = 1;
  if (!state_.culled[i]) return;
  state_.culled[i] = 0;
  // (reserved for every object at construction: this never allocates)
  auto& v = state_.always.v;
  v.insert(std::upper_bound(v.begin(), v.end(), object), object);
}

bool HapticWorld::candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int* out,
                             int& count) const noexcept {
  count = 0;
  const WorldBroadphase* broadphase = model_->broadphase();
  if (!broadphase) return false;
  constexpr int kCapacity = 64;
  int found = 0;
  if (!broadphase->overlapping(lo, hi, out, kCapacity, found)) return false;
  // keep the static objects the tree found (a moved one is in always), add always, sort
  for (int k = 0; k < found; ++k) {
    if (state_.culled[static_cast<std::size_t>(out[k])]) out[count++] = out[k];
  }
  for (int a : state_.always.v) {
    if (count == 2 * kCapacity) return false;
    out[count++] = a;
  }
  std::sort(out, out + count);
  return true;
}

void HapticWorld::set_pose(int object, const Eigen::Isometry3d& X_WO) noexcept {
  if (object < 0 || object >= object_count()) return;
  set_movable(object);  // its box in the broadphase no longer holds
  state_.revision = fresh_revision();
  const auto i = static_cast<std::size_t>(object);
  state_.X_WO[i] = X_WO;
  if (model_->is_mesh(object)) state_.X_MW[i] = X_WO.inverse();
}

void HapticWorld::set_deformed(int object, const MeshBvh* surface_W) noexcept {
  if (object < 0 || object >= object_count()) return;
  set_movable(object);
  state_.revision = fresh_revision();  // (a surface held again may have been refitted)
  state_.deformed[static_cast<std::size_t>(object)] = surface_W;
}

const MeshBvh& HapticWorld::bvh_now(int object) const noexcept {
  const MeshBvh* d = state_.deformed[static_cast<std::size_t>(object)];
  return d ? *d : *model_->mesh(object).bvh;
}

const Eigen::Isometry3d& HapticWorld::X_WM(int object) const noexcept {
  static const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const auto i = static_cast<std::size_t>(object);
  return state_.deformed[i] ? identity : state_.X_WO[i];
}

const Eigen::Isometry3d& HapticWorld::X_MW(int object) const noexcept {
  static const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const auto i = static_cast<std::size_t>(object);
  return state_.deformed[i] ? identity : state_.X_MW[i];
}

void HapticWorld::set_enabled(int object, bool enabled) noexcept {
  if (object < 0 || object >= object_count()) return;
  const char now = enabled ? 1 : 0;
  if (state_.enabled[static_cast<std::size_t>(object)] == now) return;
  state_.revision = fresh_revision();
  state_.enabled[static_cast<std::size_t>(object)] = now;
}

bool HapticWorld::contains(int object, const Eigen::Vector3d& p_W) const noexcept {
  if (object < 0 || object >= object_count() || !p_W.allFinite()) return false;
  const auto i = static_cast<std::size_t>(object);
  if (!is_mesh_now(object)) {
    return closest_on_primitive(model_->primitive(object), state_.X_WO[i], p_W).signed_distance <
           0.0;
  }
  // from inside a closed mesh every ray leaves through the back of a face
  const MeshBvh& bvh = bvh_now(object);
  const Eigen::Vector3d p_M = X_MW(object) * p_W;
  const MeshBvh* deformed_W = state_.deformed[i];
  const double reach =
      deformed_W ? 4.0 * deformed_W->diagonal_m() + 1e-3 : model_->mesh_reach(object);
  for (int axis = 0; axis < 6; ++axis) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[axis / 2] = axis % 2 == 0 ? reach : -reach;
    const RayHit h = bvh.cast(p_M, p_M + d);
    if (!h.hit || !(h.normal.dot(d) > 0.0)) return false;
  }
  return true;
}

void HapticWorld::cast_mesh(int object, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            WorldHit& best) const noexcept {
  // in the mesh's own frame
  const MeshBvh& bvh = bvh_now(object);
  const bool two_sided = model_->material(object).two_sided;
  const Eigen::Vector3d a_M = X_MW(object) * a, b_M = X_MW(object) * b;
  RayHit h = bvh.cast(a_M, b_M);
  // one-sided meshes: a back face is passed through; cast on from just beyond it
  for (int pass = 0; pass < 8 && !two_sided && h.hit && h.normal.dot(b_M - a_M) > 0.0; ++pass) {
    const double t0 = h.t + 1e-9;
    h = bvh.cast(a_M + t0 * (b_M - a_M), b_M);
    if (h.hit) h.t = t0 + h.t * (1.0 - t0);
  }
  if (!h.hit || h.t >= best.t || (!two_sided && h.normal.dot(b_M - a_M) > 0.0)) return;
  best.hit = true;
  best.t = h.t;
  best.object = object;
  best.normal = X_WM(object).linear() * h.normal;
  best.shaded_normal = best.normal;
  best.triangle = h.triangle;
}

void HapticWorld::cast_primitive_object(int object, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, WorldHit& best) const noexcept {
  const SurfaceHit h = cast_primitive(model_->primitive(object),
                                      state_.X_WO[static_cast<std::size_t>(object)], a, b);
  if (!h.hit || h.t >= best.t) return;
  best.hit = true;
  best.t = h.t;
  best.object = object;
  best.normal = h.normal;
  best.shaded_normal = h.normal;
}

WorldHit HapticWorld::cast(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const noexcept {
  WorldHit best;
  best.t = 2.0;
  // the objects the segment's box can reach (all, without a broadphase), in index order:
  // meshes, then primitives; the nearest hit wins
  auto test = [&](int i) {
    if (!state_.enabled[static_cast<std::size_t>(i)]) return;
    if (is_mesh_now(i)) {
      cast_mesh(i, a_W, b_W, best);
    } else {
      cast_primitive_object(i, a_W, b_W, best);
    }
  };
  int cand[128];
  int n = 0;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-9 + 1e-6 * scale());
  if (candidates(a_W.cwiseMin(b_W) - pad, a_W.cwiseMax(b_W) + pad, cand, n)) {
    for (int k = 0; k < n; ++k) test(cand[k]);
  } else {
    for (int i = 0; i < object_count(); ++i) test(i);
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
  if (is_mesh_now(object)) {
    cast_mesh(object, a_W, b_W, best);
  } else {
    cast_primitive_object(object, a_W, b_W, best);
  }
  if (best.hit) {
    best.point = a_W + best.t * (b_W - a_W);
    best.shaded_normal = shaded_normal(best.object, best.triangle, best.point, best.normal);
  }
  return best;
}

void HapticWorld::closest_in(int object, const Eigen::Vector3d& p_W,
                             WorldClosest& best) const noexcept {
  const auto i = static_cast<std::size_t>(object);
  if (is_mesh_now(object)) {
    // meshes: Embree's point query in the mesh frame
    const MeshBvh& bvh = bvh_now(object);
    const Eigen::Isometry3d& X_WM_ = X_WM(object);
    const Eigen::Vector3d p_M = X_MW(object) * p_W;
    const ClosestPoint c = bvh.closest(p_M, best.distance);
    if (!c.found || c.distance >= best.distance) return;
    // one-sided meshes: a face seen from behind is not there (the sphere proxy leaves a
    // one-sided mesh from inside); the nearest triangle decides, a farther front face
    // behind a nearer back face waits for the next query
    if (!model_->material(object).two_sided && c.distance > 0.0 &&
        (p_M - c.point).dot(bvh.mesh().face_normal(c.triangle)) < 0.0) {
      return;
    }
    best.found = true;
    best.distance = c.distance;
    best.point = X_WM_ * c.point;
    best.normal = c.distance > 0.0 ? Eigen::Vector3d((p_W - best.point) / c.distance)
                                   : X_WM_.linear() * bvh.mesh().face_normal(c.triangle);
    best.object = object;
    best.triangle = c.triangle;
    return;
  }
  // primitives: their distance functions
  const SurfacePoint c = closest_on_primitive(model_->primitive(object), state_.X_WO[i], p_W);
  const double d = std::max(0.0, c.signed_distance);
  if (d >= best.distance) return;
  best.found = true;
  best.distance = d;
  best.point = c.point;
  best.normal = c.normal;
  best.object = object;
}

WorldClosest HapticWorld::closest(const Eigen::Vector3d& p_W, double radius) const noexcept {
  WorldClosest best;
  best.distance = radius;
  int cand[128];
  int n = 0;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius + 1e-9 + 1e-6 * scale());
  if (candidates(p_W - r, p_W + r, cand, n)) {
    for (int k = 0; k < n; ++k) {
      if (enabled(cand[k])) closest_in(cand[k], p_W, best);
    }
  } else {
    for (int i = 0; i < object_count(); ++i) {
      if (enabled(i)) closest_in(i, p_W, best);
    }
  }
  return best;
}

WorldClosest HapticWorld::closest_object(int object, const Eigen::Vector3d& p_W,
                                         double radius) const noexcept {
  WorldClosest best;
  best.distance = radius;
  if (object >= 0 && object < object_count()) closest_in(object, p_W, best);
  return best;
}

bool HapticWorld::over_triangle(int object, std::uint32_t triangle,
                                const Eigen::Vector3d& p_W) const noexcept {
  if (!is_mesh_now(object)) return false;
  const TriangleMesh& mesh = bvh_now(object).mesh();
  const auto& tri = mesh.triangles[triangle];
  const Eigen::Vector3d p = X_MW(object) * p_W;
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
  if (!is_mesh_now(object)) return face_normal_W;
  const TriangleMesh& mesh = bvh_now(object).mesh();
  if (!model_->material(object).force_shading || mesh.vertex_normals.empty()) return face_normal_W;
  // barycentric coordinates of the nearest point on the triangle
  const auto& tri = mesh.triangles[triangle];
  const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
  Eigen::Vector3d w;
  if (!closest_barycentric(X_MW(object) * p_W, a, b, c, w)) return face_normal_W;
  const Eigen::Vector3d s = w[0] * mesh.vertex_normals[tri[0]].cast<double>() +
                            w[1] * mesh.vertex_normals[tri[1]].cast<double>() +
                            w[2] * mesh.vertex_normals[tri[2]].cast<double>();
  if (!(s.norm() > 0.0)) return face_normal_W;
  Eigen::Vector3d out = X_WM(object).linear() * s.normalized();
  // the proxy may touch the back of an open shell: shade on the side it touches
  if (out.dot(face_normal_W) < 0.0) out = -out;
  return out;
}

}  // namespace hapto::engine
