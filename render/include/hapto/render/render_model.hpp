// render_model.hpp: what the renderer draws, split into a model built once and a
// snapshot copied from the engine every frame.
//
//   RenderModelDef --RenderModel(def)--> RenderModel (immutable: meshes, objects, walls,
//                                        primitives, cameras, lights)
//   engine state   --copy per frame----> RenderSnapshot (poses, tool, proxy, force, contacts)
//
// units are SI: metres, newtons. colours are linear RGBA in [0, 1].
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/render/camera.hpp"

namespace hapto::render {

struct Color {
  float r = 0.8f, g = 0.8f, b = 0.8f, a = 1.0f;
};

// indexed triangles in a mesh's own frame, counter-clockwise seen from outside
struct Geometry {
  std::vector<Eigen::Vector3f> positions{};  // [m]
  std::vector<Eigen::Vector3f> normals{};    // one per position, or empty: flat shading
  std::vector<Eigen::Vector2f> uvs{};        // one per position, or empty: no texture
  std::vector<std::uint32_t> indices{};      // 3 per triangle
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// an 8-bit RGB or RGBA image, rows top first; texture coordinate v = 0 is the bottom row
struct Texture {
  int width = 0, height = 0;
  int channels = 3;  // 3 or 4
  std::vector<std::uint8_t> pixels{};
  bool empty() const { return pixels.empty(); }
};

// a decimated version of a mesh, drawn while the mesh's bounding sphere spans fewer than
// max_screen_pixels pixels vertically on screen
struct MeshLod {
  Geometry geometry{};
  double max_screen_pixels = 64.0;
};

// a rule for max_screen_pixels: the projected diameter below which a level with
// finer_triangles triangles (about half of them facing the eye) gets fewer than
// pixels_per_triangle pixels per visible triangle, so the next coarser level may take over
double lod_switch_pixels(std::size_t finer_triangles, double pixels_per_triangle = 2.0);

struct MeshDef {
  std::string name{};
  Geometry geometry{};
  Color color{};
  bool flat = false;       // face normals even where normals are given
  bool closed = true;      // back faces are culled; open sheets (false) are lit on both sides
  Texture texture{};       // multiplies color where the geometry has uvs
  float specular = 0.25f;  // Blinn-Phong highlight strength
  float shininess = 32.0f;
  std::vector<MeshLod> lods{};  // finer to coarser: max_screen_pixels strictly decreasing
};

// one drawn instance of a mesh; its pose may be overridden by each snapshot
struct ObjectDef {
  std::string name{};
  int mesh = 0;  // index into RenderModelDef::meshes
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // along the mesh axes, > 0
  std::optional<Color> color{};                     // instead of the mesh colour
};

// a static plane, drawn as a square of side 2 half_size centred on point
struct WallDef {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Color color{0.6f, 0.6f, 0.65f, 1.0f};
  double half_size = 2.0;  // [m]
};

enum class PrimitiveShape { sphere, box, capsule, plane };

// a static tessellated shape in the scene (for a moving one, add make_*() as a mesh)
struct PrimitiveDef {
  PrimitiveShape shape = PrimitiveShape::sphere;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double radius = 0.05;       // sphere, capsule [m]
  double half_length = 0.05;  // capsule: half the distance between its cap centres, along z
  Eigen::Vector3d half_extents{0.05, 0.05, 0.05};  // box; a plane uses x, y (normal +z)
  Color color{};
  int segments = 32;  // around the axis (spheres and capsules get segments / 2 stacks)
};

enum class LightKind { directional, point };

struct LightDef {
  LightKind kind = LightKind::directional;
  Eigen::Vector3d direction{-0.3, 0.4, -1.0};  // directional: the way the light travels
  Eigen::Vector3d position{0.0, 0.0, 1.0};     // point [m]; intensity is at 1 m, falls as 1/d^2
  Color color{1.0f, 1.0f, 1.0f, 1.0f};
  double intensity = 1.0;
};

inline constexpr int kMaxLights = 4;

struct RenderModelDef {
  std::vector<MeshDef> meshes{};
  std::vector<ObjectDef> objects{};
  std::vector<WallDef> walls{};
  std::vector<PrimitiveDef> primitives{};
  std::vector<CameraDef> cameras{CameraDef{}};  // at least one; snapshots pick by index
  std::vector<LightDef> lights{LightDef{}};     // at most kMaxLights
  Color background{0.12f, 0.13f, 0.16f, 1.0f};
  Color ambient{0.15f, 0.15f, 0.15f, 1.0f};  // added to every lit surface (times its colour)
};

// a mesh as the renderer uploads it: every level has one normal per position (flat meshes
// are split into three vertices per triangle with the face normal)
struct ModelMesh {
  std::string name{};
  std::vector<Geometry> levels{};           // [0] full detail, then the lods
  std::vector<double> max_screen_pixels{};  // per level; [0] is infinity
  Color color{};
  bool closed = true;
  Texture texture{};
  float specular = 0.25f, shininess = 32.0f;
  Eigen::Vector3d bound_center = Eigen::Vector3d::Zero();  // bounding sphere, mesh frame
  double bound_radius = 0.0;
};

struct ModelObject {
  std::string name{};
  int mesh = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Color color{};
};

class RenderModel {
 public:
  // validates and prepares def; throws std::invalid_argument naming the bad entry
  explicit RenderModel(const RenderModelDef& def);

  const std::vector<ModelMesh>& meshes() const { return meshes_; }        // def's, then fixtures'
  const std::vector<ModelObject>& objects() const { return objects_; }    // posable, def order
  const std::vector<ModelObject>& fixtures() const { return fixtures_; }  // walls, primitives
  const std::vector<CameraDef>& cameras() const { return cameras_; }
  int camera_index(const std::string& name) const;  // throws std::out_of_range if unknown
  const std::vector<LightDef>& lights() const { return lights_; }
  Color background() const { return background_; }
  Color ambient() const { return ambient_; }
  std::size_t triangle_count() const;  // full detail, objects and fixtures

 private:
  std::vector<ModelMesh> meshes_;
  std::vector<ModelObject> objects_, fixtures_;
  std::vector<CameraDef> cameras_;
  std::vector<LightDef> lights_;
  Color background_, ambient_;
};

// the per-frame state, copied from the engine (the renderer keeps no reference to it)
// a deforming object's vertices this frame, in its mesh's frame, one per level-0 vertex
struct ObjectVertices {
  int object = 0;  // index into the model's objects
  std::vector<Eigen::Vector3f> positions{}, normals{};
};

// another hand's tool (two devices at once): drawn as the first's is
struct ToolMarks {
  Eigen::Vector3d tool_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d proxy_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

struct RenderSnapshot {
  std::vector<Eigen::Isometry3d> object_poses{};  // empty: the model's; else one per object
  Eigen::Vector3d tool_position = Eigen::Vector3d::Zero();   // device cursor [m]
  Eigen::Vector3d proxy_position = Eigen::Vector3d::Zero();  // proxy (god object) [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();           // on the user [N], drawn at the tool
  std::vector<Eigen::Vector3d> contacts{};                   // contact points [m]
  std::vector<ToolMarks> more_tools{};                       // the other hands' tools
  bool show_cursor = true, show_proxy = true, show_force = true, show_contacts = true;
  bool wireframe = false;  // the scene's objects and fixtures as lines (the overlay stays solid)
  int camera = 0;          // index into the model's cameras
  // a camera of the viewer's own (an orbiting window): drawn from it instead of `camera`
  std::optional<CameraDef> view_camera{};
  // deforming objects (soft bodies): their level 0 redrawn with these vertices; a mesh
  // drawn by several objects changes for all of them
  std::vector<ObjectVertices> object_vertices{};
};

}  // namespace hapto::render
