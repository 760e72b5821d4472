// soft_contact.cpp: the obstacles' nearest points and the contact active set.
#include "hapto/engine/soft/soft_contact.hpp"

#include <algorithm>
#include <limits>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

namespace {

constexpr double kFar = std::numeric_limits<double>::infinity();

SurfacePoint closest_on_mesh(const SoftObstacle& o, const Eigen::Vector3d& p_W) noexcept {
  SurfacePoint out;
  out.signed_distance = kFar;
  const Eigen::Vector3d q = o.X_WM.inverse() * p_W;
  const ClosestPoint c = o.mesh->closest(q, o.reach_m);
  if (!c.found) return out;
  // the side from the closest triangle's face normal (its winding: outward on a closed,
  // consistently wound surface)
  const TriangleMesh& m = o.mesh->mesh();
  const auto& t = m.triangles[c.triangle];
  const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                        d = m.vertices[t[2]].cast<double>();
  Eigen::Vector3d face = (b - a).cross(d - a);
  if (!(face.norm() > 0.0)) return out;
  face.normalize();
  const Eigen::Vector3d away = q - c.point;
  const bool inside = away.dot(face) < 0.0;
  Eigen::Vector3d n = face;
  if (c.distance > 1e-12) n = (inside ? -away : away) / c.distance;
  out.signed_distance = inside ? -c.distance : c.distance;
  out.point = o.X_WM * c.point;
  out.normal = o.X_WM.linear() * n;
  return out;
}

}  // namespace

SoftObstacle SoftObstacle::of_primitive(const PrimitiveDef& p) {
  SoftObstacle o;
  o.primitive = p;
  return o;
}

SoftObstacle SoftObstacle::of_mesh(std::shared_ptr<const MeshBvh> bvh,
                                   const Eigen::Isometry3d& X_WM, double reach_m) {
  HAPTO_ASSERT(bvh != nullptr && reach_m > 0.0, "a mesh obstacle has a BVH and a reach");
  SoftObstacle o;
  o.is_mesh = true;
  o.mesh = std::move(bvh);
  o.X_WM = X_WM;
  o.reach_m = reach_m;
  return o;
}

SurfacePoint closest_on_obstacle(const SoftObstacle& o, const Eigen::Vector3d& p_W) noexcept {
  return o.is_mesh ? closest_on_mesh(o, p_W) : closest_on_primitive(o.primitive, p_W);
}

void SoftContacts::reset(std::size_t nodes) {
  obstacles_.clear();
  nodes_.clear();
  normals_.clear();
  nodes_.reserve(nodes);
  normals_.reserve(nodes);
  pushed_.assign(nodes, false);
  force_.setZero();
  touching_ = 0;
}

void SoftContacts::add(const SoftObstacle& o, const Eigen::VectorXd& x) {
  Entry e;
  e.obstacle = o;
  e.excluded.assign(pushed_.size(), false);
  if (o.is_mesh) {
    for (const Eigen::Vector3f& v : o.mesh->mesh().vertices)
      e.box_W.extend(o.X_WM * v.cast<double>());
    e.box_W.min().array() -= o.reach_m;
    e.box_W.max().array() += o.reach_m;
  } else {
    e.box_W.setEmpty();  // primitives: every node
  }
  for (std::size_t n = 0; n < pushed_.size(); ++n)
    e.excluded[n] =
        closest_on_obstacle(o, x.segment<3>(3 * static_cast<Eigen::Index>(n))).signed_distance <
        0.0;
  obstacles_.push_back(std::move(e));
}

bool SoftContacts::nearest(std::size_t n, const Eigen::Vector3d& p,
                           SurfacePoint& out) const noexcept {
  bool any = false;
  for (const Entry& e : obstacles_) {
    if (e.excluded[n]) continue;
    if (e.obstacle.is_mesh && !e.box_W.contains(p)) continue;
    const SurfacePoint s = closest_on_obstacle(e.obstacle, p);
    if (!(s.signed_distance < kFar) || !s.normal.allFinite()) continue;
    if (!any || s.signed_distance < out.signed_distance) out = s;
    any = true;
  }
  return any;
}

void SoftContacts::detect(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double h,
                          const std::vector<bool>& fixed) noexcept {
  nodes_.clear();
  normals_.clear();
  if (obstacles_.empty()) return;
  SurfacePoint s;
  for (std::size_t n = 0; n < pushed_.size(); ++n) {
    if (fixed[3 * n]) continue;
    const Eigen::Index i = 3 * static_cast<Eigen::Index>(n);
    const Eigen::Vector3d predicted = x.segment<3>(i) + h * v.segment<3>(i);
    if (!nearest(n, predicted, s)) continue;
    // predicted inside, or pushed at the last step and still on the surface (1 nm)
    if (s.signed_distance < 0.0 || (pushed_[n] && s.signed_distance <= 1e-9)) {
      nodes_.push_back(static_cast<std::uint32_t>(n));
      normals_.push_back(s.normal.normalized());
    }
  }
}

void SoftContacts::settle(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                          const Eigen::VectorXd& v, double h) noexcept {
  std::fill(pushed_.begin(), pushed_.end(), false);
  force_.setZero();
  touching_ = 0;
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    // row i of A v - b is column i's (A is symmetric)
    Eigen::Vector3d g;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index col = 3 * static_cast<Eigen::Index>(nodes_[k]) + c;
      double sum = -b[col];
      for (int i = outer[col]; i < outer[col + 1]; ++i) sum += values[i] * v[inner[i]];
      g[c] = sum;
    }
    const double push = normals_[k].dot(g) / h;  // [N]
    if (!(push > 0.0)) continue;                 // the obstacle would pull: let go
    pushed_[nodes_[k]] = true;
    force_ += push * normals_[k];
    ++touching_;
  }
}

void SoftContacts::project(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& mass,
                           double h, const std::vector<bool>& fixed) noexcept {
  if (obstacles_.empty()) return;
  SurfacePoint s;
  for (std::size_t n = 0; n < pushed_.size(); ++n) {
    if (fixed[3 * n]) continue;
    const Eigen::Index i = 3 * static_cast<Eigen::Index>(n);
    if (!nearest(n, x.segment<3>(i), s) || !(s.signed_distance < 0.0)) continue;
    const Eigen::Vector3d normal = s.normal.normalized();
    x.segment<3>(i) -= s.signed_distance * normal;
    const double inward = normal.dot(v.segment<3>(i));
    if (inward < 0.0) {
      v.segment<3>(i) -= inward * normal;
      force_ -= mass[i] * inward / h * normal;
    }
    if (!pushed_[n]) ++touching_;
    pushed_[n] = true;
  }
}

}  // namespace hapto::engine
