// scene_render.cpp: a compiled scene as the renderer draws it, and decimated display copies.
#include "hapto/view/scene_render.hpp"

#include <optional>

#include <meshoptimizer.h>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/render/primitives.hpp"
#include "hapto/view/display_import.hpp"

namespace hapto::view {

namespace {

render::Color colour(const Eigen::Vector3d& c) {
  return {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()), 1.0f};
}

render::Geometry geometry_of(const engine::TriangleMesh& m) {
  render::Geometry g;
  g.positions = m.vertices;
  g.normals = m.vertex_normals;
  g.indices.reserve(3 * m.triangles.size());
  for (const auto& t : m.triangles) g.indices.insert(g.indices.end(), t.begin(), t.end());
  return g;
}

// a mesh file's textured display copy, when it has UVs and a texture (its own or the
// scene's display.texture); a display texture on a mesh without UVs is an error
std::optional<TexturedMesh> textured(const engine::SceneDef& s, const engine::ObjectDef& o) {
  if (o.source != engine::ObjectDef::Source::mesh || !o.display.mesh.empty()) return std::nullopt;
  const std::string path = engine::resolve_asset(s, o.mesh, o.mesh_at);
  std::optional<TexturedMesh> t = import_textured_mesh(path, o.scale, o.up_axis, s.asset_root);
  if (!o.display.texture.empty()) {
    const engine::SourceLocation& at = o.display.texture_at;
    if (!t) {
      throw InputError(at.file, at.line, at.column, at.field,
                       o.name + ": '" + path + "' has no texture coordinates to put a texture on");
    }
    t->texture_file = engine::resolve_asset(s, o.display.texture, at);
  }
  if (!t || t->texture_file.empty()) return std::nullopt;
  return t;
}

// the object's texture, refusals located at the field that names it
render::Texture texture_of(const engine::ObjectDef& o, const std::string& file) {
  try {
    return load_texture(file);
  } catch (const InputError& e) {
    const bool own = o.display.texture.empty() || o.display.texture_at.file.empty();
    const engine::SourceLocation& at = own ? o.mesh_at : o.display.texture_at;
    throw InputError(at.file, at.line, at.column, at.field, o.name + ": " + e.what());
  }
}

}  // namespace

const engine::SoftObjectModel* soft_model_of(const engine::SceneModel& scene, int object) {
  for (const auto& m : scene.soft) {
    if (m->scene_object == object) return m.get();
  }
  return nullptr;
}

void check_display(const engine::SceneModel& scene) {
  for (const engine::ObjectDef& o : scene.def.objects) {
    if (!o.display.texture.empty()) textured(scene.def, o);
  }
}

render::Geometry decimated(render::Geometry g, std::size_t triangles) {
  if (g.triangle_count() <= triangles) return g;
  std::vector<std::uint32_t> out(g.indices.size());
  const float* xyz = g.positions.front().data();
  std::size_t n =
      meshopt_simplify(out.data(), g.indices.data(), g.indices.size(), xyz, g.positions.size(),
                       sizeof(Eigen::Vector3f), 3 * triangles, 1e-2f);
  if (n > 3 * triangles * 3 / 2) {
    // the topology-preserving pass stalled (creases, borders): the sloppy one always gets there
    n = meshopt_simplifySloppy(out.data(), g.indices.data(), g.indices.size(), xyz,
                               g.positions.size(), sizeof(Eigen::Vector3f), 3 * triangles, 1e-1f,
                               nullptr);
  }
  out.resize(n);
  g.indices.swap(out);
  return g;
}

render::RenderModelDef render_model_for(const engine::SceneModel& scene,
                                        std::vector<int>* scene_object_of) {
  render::RenderModelDef def;
  const engine::SceneDef& s = scene.def;
  if (scene_object_of) scene_object_of->clear();
  // a render object drawing `mesh` where scene object i is
  const auto add_object = [&](render::MeshDef mesh, int i) {
    render::ObjectDef obj;
    obj.name = mesh.name;
    obj.mesh = static_cast<int>(def.meshes.size());
    obj.pose = s.objects[static_cast<std::size_t>(i)].X_WO;
    def.meshes.push_back(std::move(mesh));
    def.objects.push_back(obj);
    if (scene_object_of) scene_object_of->push_back(i);
  };
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const engine::ObjectDef& o = s.objects[i];
    if (const engine::SoftObjectModel* soft = soft_model_of(scene, static_cast<int>(i))) {
      // a soft body: its embedded surface, whose vertices each frame moves (snapshot_of)
      render::MeshDef mesh;
      mesh.name = o.name;
      mesh.color = colour(o.display.color);
      mesh.geometry = geometry_of(soft->surface);
      add_object(std::move(mesh), static_cast<int>(i));
      continue;
    }
    if (o.source == engine::ObjectDef::Source::primitive && o.body.dynamic &&
        o.primitive.kind != engine::ShapeKind::plane) {
      // a moving primitive is an object (its pose changes per frame), not a fixture
      render::MeshDef mesh;
      mesh.name = o.name;
      mesh.color = colour(o.display.color);
      const engine::PrimitiveDef& p = o.primitive;
      mesh.geometry = p.kind == engine::ShapeKind::sphere ? render::make_uv_sphere(p.radius)
                      : p.kind == engine::ShapeKind::box
                          ? render::make_box(p.half_extent)
                          : render::make_capsule(p.radius, p.half_length);
      add_object(std::move(mesh), static_cast<int>(i));
      continue;
    }
    if (o.source == engine::ObjectDef::Source::primitive) {
      // static primitives are fixtures; a plane is drawn as a 0.5 m square
      render::PrimitiveDef p;
      p.pose = o.X_WO;
      p.color = colour(o.display.color);
      p.radius = o.primitive.radius;
      p.half_length = o.primitive.half_length;
      p.half_extents = o.primitive.half_extent;
      switch (o.primitive.kind) {
        case engine::ShapeKind::sphere:
          p.shape = render::PrimitiveShape::sphere;
          break;
        case engine::ShapeKind::box:
          p.shape = render::PrimitiveShape::box;
          break;
        case engine::ShapeKind::capsule:
          p.shape = render::PrimitiveShape::capsule;
          break;
        case engine::ShapeKind::plane:
          p.shape = render::PrimitiveShape::plane;
          p.half_extents = Eigen::Vector3d(0.25, 0.25, 0.0);
          break;
      }
      def.primitives.push_back(p);
      continue;
    }
    // meshes: the haptic mesh when it is in the world, else loaded again
    render::MeshDef mesh;
    mesh.name = o.name;
    mesh.color = colour(o.display.color);
    const int w = scene.objects[i].world_index;
    if (o.source == engine::ObjectDef::Source::generated && o.display.decimate_to > 0) {
      // a generated mesh is regenerated coarser for display: the same shape, fewer triangles
      engine::ObjectDef coarse = o;
      while (coarse.generated.subdivisions > 0 &&
             20L << (2 * coarse.generated.subdivisions) > o.display.decimate_to) {
        --coarse.generated.subdivisions;
      }
      mesh.geometry = geometry_of(engine::object_mesh(s, coarse, nullptr));
    } else if (!o.display.mesh.empty()) {
      // a separate, lighter display mesh, in the haptic mesh's units and up axis
      mesh.geometry = geometry_of(engine::display_mesh(s, o));
    } else if (auto tex = textured(s, o)) {
      // the asset's UVs and its texture (or the scene's)
      mesh.geometry = std::move(tex->geometry);
      mesh.texture = texture_of(o, tex->texture_file);
      mesh.closed = w < 0 || scene.objects[i].clean.open_edges == 0;
    } else if (w >= 0) {
      const engine::TriangleMesh& tm = scene.haptic_model->mesh(w).bvh->mesh();
      mesh.geometry = geometry_of(tm);
      mesh.closed = scene.objects[i].clean.open_edges == 0;
    } else {
      mesh.geometry = geometry_of(engine::object_mesh(s, o, nullptr));
    }
    if (o.display.decimate_to > 0 && o.source == engine::ObjectDef::Source::mesh) {
      mesh.geometry =
          decimated(std::move(mesh.geometry), static_cast<std::size_t>(o.display.decimate_to));
    }
    add_object(std::move(mesh), static_cast<int>(i));
  }
  for (const engine::WallDef& w : s.walls) {
    render::WallDef rw;
    rw.point = w.point;
    rw.normal = w.normal;
    rw.half_size = 0.08;
    def.walls.push_back(rw);
  }
  def.cameras.clear();
  for (const engine::CameraDef& c : s.cameras) {
    render::CameraDef rc;
    rc.name = c.name;
    rc.eye = c.eye;
    rc.target = c.target;
    rc.up = c.up;
    rc.fov_y_deg = c.fov_deg;
    rc.near_plane = 0.005;
    rc.far_plane = 5.0;
    def.cameras.push_back(rc);
  }
  def.lights.clear();
  for (const engine::LightDef& l : s.lights) {
    render::LightDef rl;
    rl.kind = l.directional ? render::LightKind::directional : render::LightKind::point;
    rl.direction = l.direction;
    rl.position = l.position;
    rl.color = colour(l.color);
    rl.intensity = l.intensity;
    def.lights.push_back(rl);
  }
  def.background = colour(s.background);
  return def;
}

}  // namespace hapto::view
