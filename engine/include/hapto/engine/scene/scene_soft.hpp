// scene_soft.hpp: a scene's soft objects compiled into what a SoftBody is made from.
//
// compile_soft_objects() builds, for each object with a `soft:` map (soft_object_def.hpp),
// the tet mesh in the world frame (a lattice clipped to the object's closed surface at
// resolution_m, or the volume_mesh file), the material of each element (inclusions), the
// fixed nodes, and the display surface embedded in the mesh. The result is immutable and
// shared (SceneModel::soft); each run makes its own SoftBody from it (make_soft_body).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "hapto/engine/geometry/triangle_mesh.hpp"
#include "hapto/engine/soft/soft_body.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {

struct SceneModel;

struct SoftObjectModel {
  int scene_object = -1;  // index in SceneDef::objects
  std::string name;
  TetMesh mesh;                            // rest nodes in the world frame [m]
  SoftBodyDef body;                        // material (per element with inclusions), gravity
  std::vector<std::uint32_t> fixed_nodes;  // sorted, each once
  // the scene's static objects (neither dynamic nor soft) it rests on: every primitive, and
  // every mesh in the haptic world (docs/soft.md, Contact)
  std::vector<SoftObstacle> obstacles;
  std::size_t inclusion_elements = 0;  // elements that took an inclusion's material
  // the display surface, in the object's frame at rest, and its vertices embedded in `mesh`
  // (the world frame): embedded_positions on the deformed nodes moves it with the body
  TriangleMesh surface;
  TetEmbedding embedding;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double node_spacing_m = 0.0;     // resolution_m, or a volume mesh's mean corner edge
  double step_s = 1e-3;            // the soft step [s]
  int physics_steps_per_step = 1;  // step_s over the scene's physics step
};

// the soft objects of a compiled scene (model.def, its haptic model); warnings (a body that
// nothing holds, a fixed entry or an inclusion that takes nothing) are added to
// model.warnings. InputError, located at the soft: field, for an open surface, a volume mesh
// that does not read, a `touching` that names no static object, a step_s that is not a
// multiple of the physics step.
std::vector<std::shared_ptr<const SoftObjectModel>> compile_soft_objects(SceneModel& model);

// a body to step, at rest on the model's nodes with its fixed nodes held and its obstacles
std::unique_ptr<SoftBody> make_soft_body(const SoftObjectModel& model);

// the boundary triangles of a tet mesh (faces of one element's corners only), wound
// outwards, on the mesh's node indices
std::vector<std::array<std::uint32_t, 3>> boundary_faces(const TetMesh& mesh);

}  // namespace hapto::engine
