// scene_model.cpp: assets -> meshes -> BVHs -> the haptic world.
#include "hapto/engine/scene_model.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include "hapto/device/yaml_reader.hpp"

namespace hapto::engine {

namespace {

InputError located(const SourceLocation& at, const std::string& what) {
  return InputError(at.file, at.line, at.column, at.field, what);
}

}  // namespace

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

SceneModel compile_scene(const SceneDef& def) {
  SceneModel model;
  model.def = def;
  HapticWorldDef wd;
  // meshes first (world indices), then primitives
  for (const ObjectDef& obj : def.objects) {
    SceneObjectInfo info;
    info.name = obj.name;
    // a display texture must be there now, not at the first frame
    if (!obj.display.texture.empty()) {
      const std::string t = resolve_asset(def, obj.display.texture, obj.mesh_at);
      if (!std::filesystem::is_regular_file(t)) {
        throw located(obj.mesh_at, obj.name + ": display texture '" + t + "' does not exist");
      }
      if (obj.source != ObjectDef::Source::mesh) {
        throw located(obj.mesh_at, obj.name + ": a display texture needs a mesh file with UVs");
      }
    }
    if (obj.source != ObjectDef::Source::primitive) {
      TriangleMesh mesh = object_mesh(def, obj, &info.clean);
      info.triangles = mesh.triangles.size();
      if (info.clean.open_edges > 0) {
        model.warnings.push_back(obj.mesh_at.file + ":" + std::to_string(obj.mesh_at.line) + ":" +
                                 std::to_string(obj.mesh_at.column) + ": " + obj.name + ": " +
                                 std::to_string(info.clean.open_edges) +
                                 " open edges: an open shell, felt from both sides");
      }
      if (obj.haptic) {
        auto bvh = std::make_shared<const MeshBvh>(mesh);
        info.bvh_build_ms = bvh->build_ms();
        info.world_index = static_cast<int>(wd.meshes.size());
        wd.meshes.push_back({bvh, obj.X_WO, obj.material});
      }
    }
    model.objects.push_back(info);
  }
  for (std::size_t i = 0; i < def.objects.size(); ++i) {
    const ObjectDef& obj = def.objects[i];
    if (obj.source != ObjectDef::Source::primitive || !obj.haptic) continue;
    PrimitiveDef p = obj.primitive;
    p.X_WS = obj.X_WO;
    p.material = obj.material;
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
  wd.walls = def.walls;
  model.world = std::make_shared<const HapticWorld>(std::move(wd));
  return model;
}

SceneModel load_scene(const std::string& path) { return compile_scene(parse_scene_file(path)); }

}  // namespace hapto::engine
