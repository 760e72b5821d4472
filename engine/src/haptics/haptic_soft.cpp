// haptic_soft.cpp: deformed surfaces in the haptic world, and the local contact model.
#include "hapto/engine/haptics/haptic_soft.hpp"

#include <array>

#include <Eigen/LU>

namespace hapto::engine {

namespace {

// barycentric coordinates of p's nearest point on triangle t of a mesh
Eigen::Vector3d barycentric_on(const TriangleMesh& mesh, std::uint32_t t,
                               const Eigen::Vector3d& p) noexcept {
  const auto& tri = mesh.triangles[t];
  const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
  Eigen::Vector3d w(1.0, 0.0, 0.0);  // (a degenerate triangle: its first vertex)
  closest_barycentric(p, a, b, c, w);
  return w;
}

Eigen::Vector3d point_at(const TriangleMesh& mesh, std::uint32_t t,
                         const Eigen::Vector3d& w) noexcept {
  const auto& tri = mesh.triangles[t];
  return w[0] * mesh.vertices[tri[0]].cast<double>() + w[1] * mesh.vertices[tri[1]].cast<double>() +
         w[2] * mesh.vertices[tri[2]].cast<double>();
}

}  // namespace

HapticSoft::HapticSoft(HapticExchange& exchange) {
  current_.reserve(exchange.soft.size());
  for (const auto& ch : exchange.soft) current_.push_back({ch.get(), nullptr});
}

void HapticSoft::push_out(const HapticWorld& world, int object, const Eigen::Vector3d& carried,
                          ProxyState& proxy, double radius, double tol) noexcept {
  // a surface that moved into a proxy not on it (a dent springing back under a lifted
  // hand) pushes it out, as a body swept into it does: relative to the surface the proxy
  // went from `carried` (where its nearest surface point took it) to where it is; a
  // crossing of the surface is a sweep into it. A sphere (on the surface or not) is pushed
  // out of a surface that came within its radius
  if (radius > 0.0) {
    // the proxy's own first query of the tick answers this when the nearest surface it
    // finds is this object's, or there is none (and then none of this object's either)
    if (world.enabled(object)) {
      const WorldClosest t = sphere_touching(world, radius, tol, proxy.position, proxy);
      if (!t.found) return;
      if (t.object == object) {
        if (t.distance < radius) proxy.position = t.point + (radius + tol) * t.normal;
        return;
      }
    }
    const WorldClosest c = world.closest_object(object, proxy.position, radius);
    if (c.found && c.distance < radius) proxy.position = c.point + (radius + tol) * c.normal;
    return;
  }
  const WorldHit h = world.cast_object(object, carried, proxy.position);
  if (!h.hit) return;
  Eigen::Vector3d n = h.normal;
  if (n.dot(proxy.position - carried) > 0.0) n = -n;  // (facing where it came from)
  proxy.position = h.point + tol * n;
}

void HapticSoft::update_surfaces(HapticWorld& world, ProxyState& proxy, double radius,
                                 double tol) noexcept {
  for (Current& c : current_) {
    if (!c.channel->surfaces.fresh()) continue;
    // where the proxy's constraints on the object sit on their triangles, read from the
    // surface held now (before it goes back to the writer)
    const int object = c.channel->world_object;
    const TriangleMesh* before = c.slot && c.slot->bvh ? &c.slot->bvh->mesh() : nullptr;
    std::array<Eigen::Vector3d, 3> w, p_before;
    std::array<bool, 3> on{};
    for (int i = 0; before && i < proxy.plane_count; ++i) {
      const ConstraintPlane& plane = proxy.planes[static_cast<std::size_t>(i)];
      if (plane.object != object || plane.triangle >= before->triangles.size()) continue;
      const auto j = static_cast<std::size_t>(i);
      w[j] = barycentric_on(*before, plane.triangle, proxy.position);
      p_before[j] = point_at(*before, plane.triangle, w[j]);
      on[j] = true;
    }
    // a free proxy: its nearest point on the surface held (for a surface swept into it)
    ClosestPoint nearest;
    Eigen::Vector3d w_near = Eigen::Vector3d::Zero();
    if (before && !on[0] && !on[1] && !on[2]) {
      nearest = c.slot->bvh->closest(proxy.position, c.slot->bvh->diagonal_m());
      if (nearest.found) w_near = barycentric_on(*before, nearest.triangle, proxy.position);
    }
    const SoftSurfaceSlot* next = c.channel->surfaces.take_fresh();
    if (!next || !next->bvh) continue;  // (a channel always publishes a surface)
    c.slot = next;
    world.set_deformed(object, next->bvh.get());
    // each constraint moves with its point (the same triangles, new vertices) and turns
    // with its face, at the same offset from it (the proxy's tolerance, or the sphere's
    // radius); the proxy goes with the first one's
    const TriangleMesh& after = next->bvh->mesh();
    bool moved = false;
    for (int i = 0; i < proxy.plane_count; ++i) {
      const auto j = static_cast<std::size_t>(i);
      if (!on[j] || proxy.planes[j].triangle >= after.triangles.size()) continue;
      ConstraintPlane& plane = proxy.planes[j];
      Eigen::Vector3d n = after.face_normal(plane.triangle);
      if (n.dot(plane.normal) < 0.0) n = -n;  // (its side kept)
      if (!n.allFinite() || n.squaredNorm() < 0.5) continue;
      const double offset = (plane.point - p_before[j]).dot(plane.normal);
      const Eigen::Vector3d point = point_at(after, plane.triangle, w[j]) + offset * n;
      if (!point.allFinite()) continue;
      if (!moved) proxy.position += point - plane.point;
      moved = true;
      plane.normal = n;
      plane.point = point;
    }
    if (radius > 0.0) {
      push_out(world, object, proxy.position, proxy, radius, tol);  // (closest point)
    } else if (moved) {
      reseat(world, object, proxy, tol);
    } else if (nearest.found && nearest.triangle < after.triangles.size()) {
      const Eigen::Vector3d carried =
          proxy.position + point_at(after, nearest.triangle, w_near) - nearest.point;
      push_out(world, object, carried, proxy, radius, tol);
    }
  }
}

void HapticSoft::reseat(const HapticWorld& world, int object, ProxyState& proxy,
                        double tol) noexcept {
  // carried with one face, the proxy may sit under a neighbour that rose more (a concave
  // corner of the dent): from a little above along that face's normal, the first surface
  // down is where it rests (the god-object's invariant: the proxy is outside)
  const Eigen::Vector3d n = proxy.planes[0].normal;
  const Eigen::Vector3d above = proxy.position + 1e4 * tol * n;
  const WorldHit h = world.cast_object(object, above, proxy.position);
  if (!h.hit) return;
  Eigen::Vector3d up = h.normal;
  if (up.dot(n) < 0.0) up = -up;
  proxy.position = h.point + tol * up;
}

void HapticSoft::soften(const HapticWorld& world, ContactForce& contact) const noexcept {
  if (contact.object < 0) return;
  for (const Current& c : current_) {
    if (c.channel->world_object != contact.object || !c.slot || !c.slot->contact.valid) continue;
    const SoftContactModel& m = c.slot->contact;
    const double k = world.material(contact.object).stiffness_n_per_m;
    const Eigen::Vector3d F_r = contact.force - contact.wall_force;
    const Eigen::Matrix3d kc = k * m.compliance_m_per_n;
    const Eigen::Vector3d F =
        (Eigen::Matrix3d::Identity() + kc).partialPivLu().solve(F_r + kc * m.force_on_hand_n);
    if (F.allFinite()) contact.force = F + contact.wall_force;
    return;
  }
}

std::uint64_t HapticSoft::surface_step(int world_object) const noexcept {
  for (const Current& c : current_)
    if (c.channel->world_object == world_object && c.slot) return c.slot->step;
  return 0;
}

}  // namespace hapto::engine
