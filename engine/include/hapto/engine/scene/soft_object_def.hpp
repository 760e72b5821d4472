// soft_object_def.hpp: what a scene object's `soft:` map says (docs/scenes.md, Soft bodies).
//
// Parsed by scene_soft_io.cpp (every key located and bounded), compiled by scene_soft.cpp
// into a SoftObjectModel (scene_soft.hpp): the tet mesh, the body's material per element,
// the fixed nodes and the surface embedded in the mesh.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/scene/scene_def.hpp"
#include "hapto/engine/soft/soft_material.hpp"

namespace hapto::engine {

// one entry of soft.fixed: the nodes held still (world frame)
struct SoftFixedDef {
  enum class Kind { below_z, box, touching } kind = Kind::below_z;
  double below_z_m = 0.0;
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero(), max_m = Eigen::Vector3d::Zero();
  std::string touching;  // a static object's name
  SourceLocation at;     // the entry's key (below_z_m, box or touching)
};

// one entry of soft.inclusions: the elements whose centroid is inside take this material
struct SoftInclusionDef {
  enum class Shape { sphere, box } shape = Shape::sphere;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();       // world frame
  double radius_m = 0.0;                                    // sphere
  Eigen::Vector3d half_extent_m = Eigen::Vector3d::Zero();  // box, axis-aligned
  double youngs_modulus_pa = 0.0, poisson_ratio = 0.0;
  SourceLocation at;  // the entry
};

// ObjectDef::soft points at one of these when the object has a `soft:` map
struct SoftObjectDef {
  SoftMaterialDef material;   // E, nu, density, Rayleigh alpha and beta (damping maps onto beta)
  double resolution_m = 0.0;  // the lattice's cell edge (0: from volume_mesh)
  std::string volume_mesh;    // a gmsh / TetGen / VTK file under the asset root
  int nodes_per_element = 4;  // element: tet4 (the default) or tet10
  double step_s = 0.0;        // 0: the scene's physics step; else a whole multiple of it
  std::vector<SoftFixedDef> fixed;
  std::vector<SoftInclusionDef> inclusions;
  SourceLocation at, resolution_at, volume_mesh_at, step_at, element_at;
};

}  // namespace hapto::engine

namespace hapto {
class MapReader;
}

namespace hapto::engine {

// the object's `soft:` map into obj.soft (scene_soft_io.cpp); InputError, located, for a bad
// key, a value out of bounds, a dynamic body beside it or a primitive that cannot be soft
void read_soft_object(hapto::MapReader& object_map, ObjectDef& obj);

}  // namespace hapto::engine
