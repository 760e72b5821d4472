// virtual_fixtures.cpp: guidance fixtures' nearest points and forces.
#include "hapto/engine/haptics/virtual_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hapto::engine {

namespace {

// the nearest point of segment [a, b] to p, and the segment's unit direction
GuideNearest nearest_on_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& p) noexcept {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  GuideNearest n;
  n.point_W = a + t * ab;
  n.axis_W = len2 > 0.0 ? Eigen::Vector3d(ab / std::sqrt(len2)) : Eigen::Vector3d::UnitZ();
  return n;
}

}  // namespace

GuideNearest nearest_on_guide(const GuidanceDef& guide, const Eigen::Vector3d& p_W) noexcept {
  GuideNearest n;
  const Eigen::Vector3d& o = guide.points_W.front();
  switch (guide.shape) {
    case GuideShape::line:
      n.axis_W = guide.direction_W;
      n.point_W = o + (p_W - o).dot(n.axis_W) * n.axis_W;
      return n;
    case GuideShape::plane:
      n.axis_W = guide.direction_W;
      n.point_W = p_W - (p_W - o).dot(n.axis_W) * n.axis_W;
      return n;
    case GuideShape::polyline: {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i + 1 < guide.points_W.size(); ++i) {
        const GuideNearest s = nearest_on_segment(guide.points_W[i], guide.points_W[i + 1], p_W);
        const double d2 = (p_W - s.point_W).squaredNorm();
        if (d2 < best) best = d2, n = s;
      }
      return n;
    }
  }
  return n;
}

double guidance_spring_n(const GuidanceDef& guide, double distance_m) noexcept {
  const double k = guide.stiffness_n_per_m, r = guide.range_m;
  if (!(r > 0.0)) return k * distance_m;
  if (distance_m >= r) return 0.0;
  return k * std::min(distance_m, r - distance_m);
}

Eigen::Vector3d guidance_force(const GuidanceDef& guide, const Eigen::Vector3d& p_W,
                               const Eigen::Vector3d& v_W) noexcept {
  const GuideNearest n = nearest_on_guide(guide, p_W);
  const Eigen::Vector3d d = p_W - n.point_W;
  const double dist = d.norm();
  if (guide.range_m > 0.0 && dist >= guide.range_m) return Eigen::Vector3d::Zero();
  // the velocity across the guide: off the line, or along the plane's normal
  const Eigen::Vector3d v_across = guide.shape == GuideShape::plane
                                       ? Eigen::Vector3d(v_W.dot(n.axis_W) * n.axis_W)
                                       : Eigen::Vector3d(v_W - v_W.dot(n.axis_W) * n.axis_W);
  Eigen::Vector3d f = -guide.damping_n_s_per_m * v_across;
  if (dist > 0.0) f -= guidance_spring_n(guide, dist) * d / dist;
  const double norm = f.norm();
  if (norm > guide.max_force_n) f *= guide.max_force_n / norm;
  return f;
}

}  // namespace hapto::engine
