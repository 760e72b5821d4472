// scene_def.hpp: what a scene file says, before anything is loaded (docs/scenes.md).
//
// parse_scene_file() checks every key, type and range and reports FILE:LINE:COLUMN;
// compile_scene() (scene_model.hpp) then loads the assets and builds the immutable model.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/geometry/fixture_def.hpp"
#include "hapto/engine/geometry/material.hpp"
#include "hapto/engine/geometry/shapes.hpp"
#include "hapto/engine/haptics/passivity_control.hpp"
#include "hapto/engine/haptics/workspace_map.hpp"

namespace hapto::engine {

// where in the scene file a value came from, for messages about assets
struct SourceLocation {
  std::string file;
  int line = 0, column = 0;
  std::string field;
};

struct DisplayDef {
  Eigen::Vector3d color{0.8, 0.8, 0.8};  // linear RGB in [0, 1]
  std::string mesh;                      // a lighter display mesh (optional)
  int decimate_to = 0;                   // triangles for the display copy (0: as is)
  std::string texture;                   // a PNG over the mesh's UVs (default: the asset's)
  SourceLocation mesh_at, texture_at;    // where `mesh` and `texture` were written
};

struct BodyDef {
  bool dynamic = false;  // moved by the physics thread
  double mass_kg = 0.0;  // or from the density
  double density_kg_m3 = 0.0;
  std::string shape = "static_mesh";  // static_mesh, convex_hull, compound, box, sphere
  SourceLocation at, shape_at;        // where the `body` map and its `shape` were written
};

// the collision shape of a dynamic mesh body: `compound`, or its convex hull for any
// other shape asked for (a moving triangle soup or primitive fit is not offered)
std::string dynamic_mesh_shape(const BodyDef& body);

// a procedural mesh, so scenes need no large asset files
struct GeneratedMeshDef {
  std::string shape;  // "organ" (a bumpy, flattened sphere) or "icosphere"
  double radius_m = 0.04;
  int subdivisions = 5;                   // 20 * 4^n triangles
  Eigen::Vector3d squash{1.0, 1.0, 0.6};  // axis scales of the organ
  double bumps = 0.08;                    // relative height of the organ's lobes
  int seed = 1;
};

// the triangles a generated mesh will have, from its definition alone: 20 * 4^subdivisions
constexpr std::size_t generated_triangles(const GeneratedMeshDef& def) {
  return std::size_t{20} << (2 * def.subdivisions);
}

// the most triangles a scene may hold, its generated and its mesh files' together
// (docs/scenes.md: about 200 bytes each in `hapto run`, so about 1.2 GB at the budget)
inline constexpr std::size_t kMaxSceneTriangles = 6'000'000;

struct SoftObjectDef;  // soft_object_def.hpp

struct ObjectDef {
  std::string name;
  enum class Source { mesh, generated, primitive } source = Source::primitive;
  std::string mesh;        // a file, relative to the scene's folder
  SourceLocation mesh_at;  // where `mesh` was written
  double scale = 1.0;      // file units -> m
  char up_axis = 'z';      // 'y': rotate y-up files into z-up
  GeneratedMeshDef generated;
  SourceLocation generated_at;  // generated.subdivisions (or the map, when left out)
  PrimitiveDef primitive;       // kind and sizes; its pose is X_WO below
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Material material;
  // a texture effect's height map (haptic.effects.texture.height_map): a PNG under the asset
  // root, decoded by compile_scene into material.effects.texture.height_map
  std::string height_map;
  SourceLocation height_map_at;
  bool haptic = true;  // felt by the hand
  DisplayDef display;
  BodyDef body;
  std::shared_ptr<const SoftObjectDef> soft;  // a deformable body (soft:), or none
};

struct CameraDef {
  std::string name = "main";
  Eigen::Vector3d eye{0.25, -0.25, 0.2}, target{0.0, 0.0, 0.0}, up{0.0, 0.0, 1.0};
  double fov_deg = 45.0;
};

struct LightDef {
  bool directional = true;
  Eigen::Vector3d direction{-0.4, 0.3, -1.0};  // directional
  Eigen::Vector3d position{0.0, 0.0, 0.5};     // point
  Eigen::Vector3d color{1.0, 1.0, 1.0};
  double intensity = 1.0;
};

struct HandWaypoint {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // device frame
  double gripper_force_n = 0.0;                          // finger squeeze (closing > 0) [N]
  SourceLocation at;                                     // where its position_m was written
};

struct RunDef {
  double duration_s = 5.0;
  double haptic_rate_hz = 1000.0;
  double frame_rate_hz = 30.0;
  std::vector<HandWaypoint> hand;  // the scripted hand, linear between waypoints
  double hand_stiffness_n_per_m = 300.0;
  double hand_damping_n_s_per_m = 8.0;
  double gripper_start_rad = 0.5;  // the scripted hand's gripper starts open
};

// the physics thread's settings
struct PhysicsSceneDef {
  bool enabled = true;
  double step_s = 1e-3;
  Eigen::Vector3d gravity_m_s2{0.0, 0.0, -9.81};
};

// a scene's `devices:` beyond the first: another operator's device, where its workspace
// sits in the world, and its scripted hand (the first device is SceneDef's device,
// workspace, passivity and run.hand, whether written as `device:` or `devices[0]`)
inline constexpr std::size_t kMaxHands = 4;
struct SceneHandDef {
  std::string device = "sim";
  SourceLocation device_at;  // where its name was written
  WorkspaceMap workspace;
  PassivityControlDef passivity;
  RunDef run;  // its hand: waypoints, stiffness, damping (the other keys are the scene's)
};

struct SceneDef {
  std::string name;
  std::string file;        // the scene file
  std::string asset_root;  // assets resolve (and must stay) under this folder
  std::vector<ObjectDef> objects;
  std::vector<WallDef> walls;
  std::vector<GuidanceDef> guidance;  // fixtures: guidance
  std::vector<ObjectDef> forbidden;   // fixtures: forbidden regions (felt, never drawn)
  std::string device = "sim";
  SourceLocation device_at;       // where device.name was written (the file, when it was not)
  WorkspaceMap workspace;         // device frame -> world
  PassivityControlDef passivity;  // the haptic loop's passivity control (device.passivity_control)
  std::vector<CameraDef> cameras;
  std::vector<LightDef> lights;
  Eigen::Vector3d background{0.12, 0.13, 0.15};
  PhysicsSceneDef physics;
  RunDef run;
  std::vector<SceneHandDef> more_hands;  // devices[1..]: the other hands
  // what the file says that loads but should be written otherwise (the old spelling
  // `colour`), located like an error: FILE:LINE:COLUMN: field: what. compile_scene starts
  // SceneModel::warnings with these.
  std::vector<std::string> warnings;
};

// throws hapto::InputError (FILE:LINE:COLUMN: field: what)
SceneDef parse_scene_file(const std::string& path);
SceneDef parse_scene_text(const std::string& text, const std::string& file_name);

}  // namespace hapto::engine
