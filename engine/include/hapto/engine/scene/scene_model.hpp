// scene_model.hpp: a scene compiled into the immutable model the threads share.
//
// compile_scene() loads every asset (refusing a missing or unreadable file, one assimp
// cannot import, a path that leaves the asset root, an empty mesh, a scene beyond
// kMaxSceneTriangles, a dynamic body without volume, a hand start the simulated device
// cannot reach), cleans the meshes, builds their BVHs and the haptic world; nothing
// half-loaded ever comes back. What `hapto run` would refuse, it refuses, located.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hapto/device/model/model.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "hapto/engine/scene/scene_def.hpp"
#include "hapto/engine/scene/scene_soft.hpp"

namespace hapto::engine {

struct SceneObjectInfo {
  std::string name;
  std::size_t triangles = 0;  // of the haptic mesh (0 for primitives)
  double bvh_build_ms = 0.0;
  MeshCleanReport clean;
  int world_index = -1;  // index in the haptic world (-1: not haptic)
};

struct SceneModel {
  SceneDef def;
  std::shared_ptr<const HapticModel> haptic_model;
  std::vector<SceneObjectInfo> objects;                      // as in def.objects
  std::vector<std::string> warnings;                         // FILE:LINE:COLUMN: message
  std::vector<std::shared_ptr<const SoftObjectModel>> soft;  // the soft objects (scene_soft.hpp)
};

// the mesh of an object that is a file or generated, in its own frame [m]
TriangleMesh object_mesh(const SceneDef& scene, const ObjectDef& obj, MeshCleanReport* report);

// an object's separate display mesh (display.mesh), in its mesh's units and up axis [m]
TriangleMesh display_mesh(const SceneDef& scene, const ObjectDef& obj);

// the model of the simulated device a scene names: `sim` (the default model) or
// `sim:MODEL.yaml` (loaded); nullopt for any other device
std::optional<device::DeviceModel> simulated_device_model(const std::string& device);

// resolve an asset path under the scene's asset root; InputError when it leaves it
std::string resolve_asset(const SceneDef& scene, const std::string& path, const SourceLocation& at);

// a bumpy flattened sphere, organ-like (seeded, deterministic)
TriangleMesh make_organ(const GeneratedMeshDef& def);

SceneModel compile_scene(const SceneDef& def);
SceneModel load_scene(const std::string& path);  // parse + compile

}  // namespace hapto::engine
