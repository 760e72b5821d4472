// scene_model.cpp: assets -> meshes -> BVHs -> the haptic world.
#include "hapto/engine/scene/scene_model.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/geometry/mass_properties.hpp"
#include "hapto/engine/haptics/body_exchange.hpp"
#include "hapto/engine/scene/texture_check.hpp"
#include "scene_located.hpp"

namespace hapto::engine {

namespace {

using detail::located;
using detail::warn;

// total + n triangles, or InputError at `at` when that leaves the scene's budget
std::size_t charge_triangles(std::size_t total, std::size_t n, const ObjectDef& obj,
                             const SourceLocation& at) {
  if (n > kMaxSceneTriangles - total) {
    throw located(at, obj.name + ": " + std::to_string(n) + " triangles bring the scene to " +
                          std::to_string(total + n) + ", beyond its budget of " +
                          std::to_string(kMaxSceneTriangles) + " triangles");
  }
  return total + n;
}

// the generated meshes' triangles, counted from their definitions before anything is built
std::size_t scene_generated_triangles(const SceneDef& def) {
  std::size_t total = 0;
  for (const ObjectDef& obj : def.objects) {
    if (obj.source != ObjectDef::Source::generated) continue;
    total = charge_triangles(total, generated_triangles(obj.generated), obj, obj.generated_at);
  }
  return total;
}

// the triangles a binary STL file's header declares (its size must match: 80 bytes of
// header, a 4-byte count, 50 bytes a triangle); 0 for any other file
std::size_t stl_header_triangles(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || !is_binary_stl(path)) return 0;
  return static_cast<std::size_t>((std::filesystem::file_size(path, ec) - 84) / 50);
}

// a simulated device's model loads, and the device starts where the scripted hand's first
// waypoint is: it must reach it; a later waypoint it cannot reach is a warning
void check_hand_reach(SceneModel& scene, const std::string& device,
                      const std::vector<HandWaypoint>& hand) {
  const std::optional<device::DeviceModel> model = simulated_device_model(device);
  if (!model) return;
  for (std::size_t k = 0; k < hand.size(); ++k) {
    const Eigen::Vector3d& p = hand[k].position_m;
    if (k == 0 && p.isZero()) continue;  // the simulated device starts at its centre then
    const device::KinStatus status =
        device::inverse_kinematics(model->geometry, p, &model->limits).status;
    if (status == device::KinStatus::ok) continue;
    const std::string why = std::string(" (") + device::to_string(status) + ")";
    if (k == 0) throw located(hand[k].at, "the device cannot reach the hand's start" + why);
    warn(scene, hand[k].at,
         "the device cannot reach this waypoint" + why +
             ": the scripted hand pulls the handle against its limits");
  }
}

// every simulated device's scripted hand: its start reachable, each later waypoint warned of
void check_simulated_device(SceneModel& scene) {
  check_hand_reach(scene, scene.def.device, scene.def.run.hand);
  for (const SceneHandDef& h : scene.def.more_hands) check_hand_reach(scene, h.device, h.run.hand);
}

// a dynamic mesh body needs a volume for its mass and inertia
void check_body_mesh(const ObjectDef& obj, const TriangleMesh& mesh) {
  if (!obj.body.dynamic) return;
  try {
    mesh_mass_properties(mesh, obj.body.mass_kg, obj.body.density_kg_m3);
  } catch (const std::invalid_argument&) {
    throw located(obj.body.at, obj.name +
                                   ": the mesh encloses no volume, so it cannot be a dynamic body "
                                   "(a body needs a closed solid)");
  }
}

// the warnings about bodies: a shape a mesh body cannot have, bodies beyond those felt
void warn_bodies(SceneModel& model) {
  const SceneDef& def = model.def;
  if (!def.physics.enabled) return;  // no physics thread: the bodies stand still
  int bodies = 0;
  SourceLocation first_unfelt;
  for (const ObjectDef& obj : def.objects) {
    if (!obj.body.dynamic) continue;
    if (bodies++ == kMaxHapticBodies) first_unfelt = obj.body.at;
    if (obj.source != ObjectDef::Source::primitive &&
        dynamic_mesh_shape(obj.body) != obj.body.shape) {
      warn(model, obj.body.shape_at,
           obj.name + ": a dynamic mesh body cannot be '" + obj.body.shape +
               "'; using its convex hull");
    }
  }
  if (bodies > kMaxHapticBodies) {
    warn(model, first_unfelt,
         std::to_string(bodies) + " dynamic bodies: the first " + std::to_string(kMaxHapticBodies) +
             " are felt, the rest only collide");
  }
}

}  // namespace

std::optional<device::DeviceModel> simulated_device_model(const std::string& device) {
  const device::DeviceSpec spec = device::parse_device_spec(device);
  if (!spec.simulated()) return std::nullopt;
  return device::device_model_of(spec);
}

std::string dynamic_mesh_shape(const BodyDef& body) {
  return body.shape == "compound" ? "compound" : "convex_hull";
}

std::string resolve_asset(const SceneDef& scene, const std::string& path,
                          const SourceLocation& at) {
  namespace fs = std::filesystem;
  const fs::path root = fs::weakly_canonical(fs::absolute(scene.asset_root));
  const fs::path full = fs::weakly_canonical(fs::absolute(fs::path(scene.asset_root) / path));
  // the asset must stay under the root
  const auto mismatch = std::mismatch(root.begin(), root.end(), full.begin(), full.end());
  if (mismatch.first != root.end()) {
    throw located(at, "'" + path + "' leaves the asset root " + root.string() +
                          " (set asset_root in the scene to allow it)");
  }
  return full.string();
}

TriangleMesh make_organ(const GeneratedMeshDef& def) {
  TriangleMesh m = make_icosphere(1.0, def.subdivisions);
  // a few smooth lobes at seeded directions
  std::mt19937 rng(static_cast<std::uint32_t>(def.seed));
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> amp(0.5, 1.0);
  struct Lobe {
    Eigen::Vector3d dir;
    double a;
  };
  std::vector<Lobe> lobes;
  for (int k = 0; k < 7; ++k)
    lobes.push_back({Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized(), amp(rng)});
  for (Eigen::Vector3f& v : m.vertices) {
    const Eigen::Vector3d u = v.cast<double>().normalized();
    double f = 0.0;
    for (const Lobe& l : lobes) f += l.a * std::exp(-(u - l.dir).squaredNorm() / 0.35);
    const double r = def.radius_m * (1.0 + def.bumps * (f - 0.5));
    v = (r * u).cwiseProduct(def.squash).cast<float>();
  }
  compute_vertex_normals(m);
  return m;
}

TriangleMesh object_mesh(const SceneDef& scene, const ObjectDef& obj, MeshCleanReport* report) {
  if (obj.source == ObjectDef::Source::generated) {
    TriangleMesh m = obj.generated.shape == "organ"
                         ? make_organ(obj.generated)
                         : make_icosphere(obj.generated.radius_m, obj.generated.subdivisions);
    if (report != nullptr) *report = MeshCleanReport{m.triangles.size(), 0, 0, 0, 0, 0};
    return m;
  }
  // a file under the asset root, scaled to metres, y-up turned z-up
  const std::string path = resolve_asset(scene, obj.mesh, obj.mesh_at);
  MeshImportDef imp;
  imp.scale = obj.scale;
  imp.asset_root = scene.asset_root;  // what the mesh references stays under it too
  TriangleMesh m;
  try {
    m = import_mesh(path, imp, report);
  } catch (const InputError& e) {
    throw located(obj.mesh_at, std::string(e.what()));
  }
  if (obj.up_axis == 'y') {
    for (Eigen::Vector3f& v : m.vertices) v = Eigen::Vector3f(v.x(), -v.z(), v.y());
    for (Eigen::Vector3f& n : m.vertex_normals) n = Eigen::Vector3f(n.x(), -n.z(), n.y());
  }
  return m;
}

TriangleMesh display_mesh(const SceneDef& scene, const ObjectDef& obj) {
  ObjectDef shown = obj;
  shown.source = ObjectDef::Source::mesh;
  shown.mesh = obj.display.mesh;
  shown.mesh_at = obj.display.mesh_at;
  return object_mesh(scene, shown, nullptr);
}

namespace {

// a display texture must be there now, not at the first frame
void check_texture(const SceneDef& def, const ObjectDef& obj) {
  if (obj.display.texture.empty()) return;
  const std::string t = resolve_asset(def, obj.display.texture, obj.display.texture_at);
  if (!std::filesystem::is_regular_file(t)) {
    throw located(obj.display.texture_at,
                  obj.name + ": display texture '" + t + "' does not exist");
  }
}

// the material the hand feels: the object's, its texture effect's height map decoded
Material haptic_material(const SceneDef& def, const ObjectDef& obj) {
  Material m = obj.material;
  if (obj.height_map.empty()) return m;
  const std::string path = resolve_asset(def, obj.height_map, obj.height_map_at);
  try {
    m.effects.texture.height_map = std::make_shared<const HeightMap>(load_height_map(path));
  } catch (const InputError& e) {
    throw located(obj.height_map_at, obj.name + ": height map: " + e.what());
  }
  return m;
}

// a file or generated object's mesh, its display mesh loaded to check it, both charged to
// the scene's triangles; its cleaning report, open-edge warning and body checked
TriangleMesh load_object_mesh(SceneModel& model, const ObjectDef& obj, SceneObjectInfo& info,
                              std::size_t& triangles) {
  const bool file = obj.source == ObjectDef::Source::mesh;
  if (file) {  // a binary STL is counted from its header, before it is read
    const std::string path = resolve_asset(model.def, obj.mesh, obj.mesh_at);
    charge_triangles(triangles, stl_header_triangles(path), obj, obj.mesh_at);
  }
  TriangleMesh mesh = object_mesh(model.def, obj, &info.clean);
  info.triangles = mesh.triangles.size();
  if (file) triangles = charge_triangles(triangles, info.triangles, obj, obj.mesh_at);
  // a separate display mesh is loaded by the first frame: it must load now
  if (!obj.display.mesh.empty()) {
    triangles = charge_triangles(triangles, display_mesh(model.def, obj).triangles.size(), obj,
                                 obj.display.mesh_at);
  }
  check_body_mesh(obj, mesh);
  if (info.clean.open_edges > 0) {
    warn(model, file ? obj.mesh_at : obj.generated_at,
         obj.name + ": " + std::to_string(info.clean.open_edges) +
             " open edges: an open shell, felt from both sides");
  }
  return mesh;
}

}  // namespace

SceneModel compile_scene(const SceneDef& def) {
  SceneModel model;
  model.def = def;
  model.warnings = def.warnings;  // the parser's (the old spelling `colour`)
  check_simulated_device(model);
  std::size_t triangles = scene_generated_triangles(def);  // then each file's, as it is imported
  HapticWorldDef wd;
  // meshes first (world indices), then primitives
  for (const ObjectDef& obj : def.objects) {
    SceneObjectInfo info;
    info.name = obj.name;
    check_texture(def, obj);
    if (obj.source != ObjectDef::Source::primitive) {
      TriangleMesh mesh = load_object_mesh(model, obj, info, triangles);
      check_object_texture(def, obj, info.clean.texture);  // its PNG header (texture_check.hpp)
      if (obj.haptic) {
        auto bvh = std::make_shared<const MeshBvh>(mesh);
        info.bvh_build_ms = bvh->build_ms();
        info.world_index = static_cast<int>(wd.meshes.size());
        wd.meshes.push_back({bvh, obj.X_WO, haptic_material(def, obj)});
      }
    }
    model.objects.push_back(info);
  }
  // forbidden regions' meshes: felt after the objects' (neither drawn nor simulated)
  for (const ObjectDef& region : def.forbidden) {
    if (region.source == ObjectDef::Source::primitive) continue;
    SceneObjectInfo info;
    const TriangleMesh mesh = load_object_mesh(model, region, info, triangles);
    wd.meshes.push_back(
        {std::make_shared<const MeshBvh>(mesh), region.X_WO, haptic_material(def, region)});
  }
  for (std::size_t i = 0; i < def.objects.size(); ++i) {
    const ObjectDef& obj = def.objects[i];
    if (obj.source != ObjectDef::Source::primitive || !obj.haptic) continue;
    PrimitiveDef p = obj.primitive;
    p.X_WS = obj.X_WO;
    p.material = haptic_material(def, obj);
    model.objects[i].world_index = static_cast<int>(wd.meshes.size() + wd.primitives.size());
    wd.primitives.push_back(p);
  }
  // primitives' indices come after all meshes
  const int n_mesh = static_cast<int>(wd.meshes.size());
  int k = 0;
  for (std::size_t i = 0; i < def.objects.size(); ++i) {
    const ObjectDef& obj = def.objects[i];
    if (obj.source == ObjectDef::Source::primitive && obj.haptic)
      model.objects[i].world_index = n_mesh + k++;
  }
  for (const ObjectDef& region : def.forbidden) {  // and their primitives, after all others
    if (region.source != ObjectDef::Source::primitive) continue;
    PrimitiveDef p = region.primitive;
    p.X_WS = region.X_WO;
    p.material = haptic_material(def, region);
    wd.primitives.push_back(p);
  }
  warn_bodies(model);
  wd.walls = def.walls;
  wd.guidance = def.guidance;
  model.haptic_model = std::make_shared<const HapticModel>(std::move(wd));
  model.soft = compile_soft_objects(model);  // scene_soft.cpp
  return model;
}

SceneModel load_scene(const std::string& path) { return compile_scene(parse_scene_file(path)); }

}  // namespace hapto::engine
