// mass_properties.hpp: mass, centre of mass and principal inertia of solids.
//
// Closed triangle meshes by the signed-tetrahedron (divergence theorem) integrals;
// primitives analytically. The body frame B sits at the centre of mass on the principal
// axes; X_OB is that frame in the object's own frame O.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/geometry/shapes.hpp"
#include "hapto/engine/geometry/triangle_mesh.hpp"

namespace hapto::engine {

struct MassProperties {
  double volume_m3 = 0.0;
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();     // principal moments [kg m^2]
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();  // body frame in the object frame
};

// density = mass / volume: give one of mass_kg, density_kg_m3 (> 0)
MassProperties mesh_mass_properties(const TriangleMesh& mesh, double mass_kg, double density_kg_m3);
MassProperties primitive_mass_properties(const PrimitiveDef& shape, double mass_kg,
                                         double density_kg_m3);

}  // namespace hapto::engine
