// shapes.cpp: entering casts against spheres, boxes, capsules and planes.
#include "hapto/engine/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hapto::engine {

namespace {

// first t in [0, 1] where |o + t d - c| = r while entering
bool enter_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                  double r, double& t) {
  const Eigen::Vector3d m = o - c;
  const double a = d.squaredNorm(), b = m.dot(d), k = m.squaredNorm() - r * r;
  if (k < 0.0 || b > 0.0) return false;  // starts inside, or moves away
  const double disc = b * b - a * k;
  if (disc < 0.0) return false;
  t = (-b - std::sqrt(disc)) / a;
  return t >= 0.0 && t <= 1.0;
}

SurfaceHit sphere(const Eigen::Vector3d& a, const Eigen::Vector3d& d, double r) {
  SurfaceHit h;
  double t = 0.0;
  if (enter_sphere(a, d, Eigen::Vector3d::Zero(), r, t)) {
    h.hit = true;
    h.t = t;
    h.normal = (a + t * d).normalized();
  }
  return h;
}

SurfaceHit box(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& he) {
  // slabs: the latest entry before the earliest exit
  SurfaceHit h;
  double t_in = -std::numeric_limits<double>::infinity(),
         t_out = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (a[k] < -he[k] || a[k] > he[k]) return h;
      continue;
    }
    double t0 = (-he[k] - a[k]) / d[k], t1 = (he[k] - a[k]) / d[k];
    double s = -1.0;
    if (t0 > t1) {
      std::swap(t0, t1);
      s = 1.0;
    }
    if (t0 > t_in) {
      t_in = t0;
      axis = k;
      sign = s;
    }
    t_out = std::min(t_out, t1);
  }
  if (axis < 0 || t_in > t_out || t_in < 0.0 || t_in > 1.0) return h;
  h.hit = true;
  h.t = t_in;
  h.normal = Eigen::Vector3d::Zero();
  h.normal[axis] = sign;
  return h;
}

SurfaceHit capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& d, double r, double hl) {
  // the side (an infinite cylinder about z, clipped to |z| <= hl) and the two end spheres
  SurfaceHit h;
  double best = std::numeric_limits<double>::infinity();
  const double A = d.x() * d.x() + d.y() * d.y();
  const double B = a.x() * d.x() + a.y() * d.y();
  const double C = a.x() * a.x() + a.y() * a.y() - r * r;
  if (A > 1e-300 && C >= 0.0 && B < 0.0) {
    const double disc = B * B - A * C;
    if (disc >= 0.0) {
      const double t = (-B - std::sqrt(disc)) / A;
      const double z = a.z() + t * d.z();
      if (t >= 0.0 && t <= 1.0 && std::abs(z) <= hl) {
        best = t;
        const Eigen::Vector3d p = a + t * d;
        h.normal = Eigen::Vector3d(p.x(), p.y(), 0.0).normalized();
      }
    }
  }
  for (const double zc : {-hl, hl}) {
    double t = 0.0;
    const Eigen::Vector3d c(0.0, 0.0, zc);
    if (enter_sphere(a, d, c, r, t) && t < best) {
      const Eigen::Vector3d p = a + t * d;
      // only the cap beyond the cylinder's end counts
      if ((zc > 0 && p.z() >= hl) || (zc < 0 && p.z() <= -hl)) {
        best = t;
        h.normal = (p - c).normalized();
      }
    }
  }
  if (best <= 1.0) {
    h.hit = true;
    h.t = best;
  }
  return h;
}

SurfaceHit plane(const Eigen::Vector3d& a, const Eigen::Vector3d& d) {
  SurfaceHit h;
  if (a.z() >= 0.0 && a.z() + d.z() < 0.0) {
    h.hit = true;
    h.t = a.z() / -d.z();
    h.normal = Eigen::Vector3d::UnitZ();
  }
  return h;
}

}  // namespace

SurfacePoint closest_on_primitive(const PrimitiveDef& s, const Eigen::Vector3d& p_W) noexcept {
  return closest_on_primitive(s, s.X_WS, p_W);
}

SurfacePoint closest_on_primitive(const PrimitiveDef& s, const Eigen::Isometry3d& X_WS,
                                  const Eigen::Vector3d& p_W) noexcept {
  // in the shape frame: signed distance, gradient, surface point
  const Eigen::Vector3d p = X_WS.inverse() * p_W;
  SurfacePoint out;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  switch (s.kind) {
    case ShapeKind::sphere: {
      const double r = p.norm();
      n = r > 0.0 ? Eigen::Vector3d(p / r) : Eigen::Vector3d::UnitZ();
      d = r - s.radius;
      break;
    }
    case ShapeKind::capsule: {
      const Eigen::Vector3d axis(0.0, 0.0, std::clamp(p.z(), -s.half_length, s.half_length));
      const Eigen::Vector3d v = p - axis;
      const double r = v.norm();
      n = r > 0.0 ? Eigen::Vector3d(v / r) : Eigen::Vector3d::UnitX();
      d = r - s.radius;
      break;
    }
    case ShapeKind::plane:
      n = Eigen::Vector3d::UnitZ();
      d = p.z();
      break;
    case ShapeKind::box: {
      const Eigen::Vector3d q = p.cwiseAbs() - s.half_extent;
      if (q.maxCoeff() > 0.0) {
        // outside: to the nearest point of the box
        const Eigen::Vector3d c = p.cwiseMax(-s.half_extent).cwiseMin(s.half_extent);
        const Eigen::Vector3d v = p - c;
        d = v.norm();
        n = d > 0.0 ? Eigen::Vector3d(v / d) : Eigen::Vector3d::UnitZ();
      } else {
        // inside: out through the nearest face
        int k = 0;
        q.maxCoeff(&k);
        d = q[k];
        n = Eigen::Vector3d::Zero();
        n[k] = p[k] >= 0.0 ? 1.0 : -1.0;
      }
      break;
    }
  }
  out.signed_distance = d;
  out.normal = X_WS.linear() * n;
  out.point = p_W - d * out.normal;
  return out;
}

SurfaceHit cast_primitive(const PrimitiveDef& s, const Eigen::Vector3d& a_W,
                          const Eigen::Vector3d& b_W) noexcept {
  return cast_primitive(s, s.X_WS, a_W, b_W);
}

SurfaceHit cast_primitive(const PrimitiveDef& s, const Eigen::Isometry3d& X_WS,
                          const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) noexcept {
  // into the shape frame, cast, normal back to the world
  const Eigen::Vector3d a = X_WS.inverse() * a_W;
  const Eigen::Vector3d d = X_WS.linear().transpose() * (b_W - a_W);
  SurfaceHit h;
  switch (s.kind) {
    case ShapeKind::sphere:
      h = sphere(a, d, s.radius);
      break;
    case ShapeKind::box:
      h = box(a, d, s.half_extent);
      break;
    case ShapeKind::capsule:
      h = capsule(a, d, s.radius, s.half_length);
      break;
    case ShapeKind::plane:
      h = plane(a, d);
      break;
  }
  if (h.hit) h.normal = X_WS.linear() * h.normal;
  return h;
}

}  // namespace hapto::engine
