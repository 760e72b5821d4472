// shapes.hpp: the analytic shapes of a haptic world and their segment casts.
//
// Primitives are solid; a cast reports where a segment first enters one, with the
// outward surface normal there. Walls are half-spaces rendered by penalty (F = -K d - B v_n),
// not by the proxy, as the passivity bench needs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/geometry/material.hpp"

namespace hapto::engine {

enum class ShapeKind { sphere, box, capsule, plane };

struct PrimitiveDef {
  ShapeKind kind = ShapeKind::sphere;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // shape frame in the world
  double radius = 0.01;                                    // sphere, capsule [m]
  Eigen::Vector3d half_extent{0.01, 0.01, 0.01};           // box [m]
  double half_length = 0.01;                               // capsule, along its z [m]
  // plane: the solid is z <= 0 of the shape frame
  Material material;
};

struct WallDef {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // on the wall [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // out of the wall (free side)
  Material material;
};

struct SurfaceHit {
  bool hit = false;
  double t = 0.0;                                    // along the segment, [0, 1]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward, unit
};

// the point of the primitive's surface nearest p (outside or inside), with the signed
// distance (negative inside) and the outward normal there
struct SurfacePoint {
  double signed_distance = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};
SurfacePoint closest_on_primitive(const PrimitiveDef& s, const Eigen::Vector3d& p_W) noexcept;
// the same with the shape placed at X_WS instead of s.X_WS
SurfacePoint closest_on_primitive(const PrimitiveDef& s, const Eigen::Isometry3d& X_WS,
                                  const Eigen::Vector3d& p_W) noexcept;

// where a -> b first enters the primitive (a outside)
SurfaceHit cast_primitive(const PrimitiveDef& s, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b) noexcept;
SurfaceHit cast_primitive(const PrimitiveDef& s, const Eigen::Isometry3d& X_WS,
                          const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept;

}  // namespace hapto::engine
