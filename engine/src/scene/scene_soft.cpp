// scene_soft.cpp: a scene's soft objects -> tet meshes, materials, fixed nodes, surfaces.
#include "hapto/engine/scene/scene_soft.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "hapto/core/errors.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/shapes.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/engine/scene/soft_object_def.hpp"
#include "hapto/engine/soft/volume_mesh_file.hpp"
#include "scene_located.hpp"

namespace hapto::engine {

namespace {

using detail::located;
using detail::warn;

TriangleMesh transformed(const TriangleMesh& m, const Eigen::Isometry3d& X) {
  TriangleMesh out = m;
  for (Eigen::Vector3f& v : out.vertices) v = (X * v.cast<double>()).cast<float>();
  out.vertex_normals.clear();
  return out;
}

TetMesh transformed(const TetMesh& m, const Eigen::Isometry3d& X, const std::string& source) {
  std::vector<Eigen::Vector3d> nodes = m.nodes();
  for (Eigen::Vector3d& p : nodes) p = X * p;
  TetMeshSource src;
  src.name = source;
  return TetMesh(std::move(nodes), m.connectivity(), m.nodes_per_element(), src);
}

// the surface a boundary gives (a box's): its vertices are the nodes on it, in the object's
// frame, one copy per side of the box a node is on (the faces grouped by the axis their
// normal is nearest), so the box's edges stay sharp when drawn
TriangleMesh boundary_surface(const TetMesh& mesh, const Eigen::Isometry3d& X_WO) {
  TriangleMesh s;
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> vertex_of;
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  for (const auto& f : boundary_faces(mesh)) {
    const Eigen::Vector3d& a = mesh.nodes()[f[0]];
    Eigen::Vector3d n = X_OW.linear() * (mesh.nodes()[f[1]] - a).cross(mesh.nodes()[f[2]] - a);
    Eigen::Index axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    const int side = 2 * static_cast<int>(axis) + (n[axis] < 0.0 ? 1 : 0);
    std::array<std::uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] =
          vertex_of.try_emplace({f[k], side}, static_cast<std::uint32_t>(s.vertices.size()));
      if (fresh) s.vertices.push_back((X_OW * mesh.nodes()[f[k]]).cast<float>());
      t[k] = it->second;
    }
    s.triangles.push_back(t);
  }
  compute_vertex_normals(s);
  return s;
}

double mean_corner_edge(const TetMesh& mesh) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto el = mesh.element(e);
    for (const auto& ed : kTet10Edges) {
      sum += (mesh.nodes()[el[ed[0]]] - mesh.nodes()[el[ed[1]]]).norm();
      ++n;
    }
  }
  return n > 0 ? sum / double(n) : 0.0;
}

// the object's surface in its own frame: the felt mesh when it is in the haptic world
TriangleMesh object_surface(const SceneModel& model, std::size_t i) {
  const ObjectDef& obj = model.def.objects[i];
  const int w = model.objects[i].world_index;
  if (w >= 0 && model.haptic_model->is_mesh(w)) return model.haptic_model->mesh(w).bvh->mesh();
  if (obj.source != ObjectDef::Source::primitive) return object_mesh(model.def, obj, nullptr);
  // a sphere primitive (a box's surface is its lattice's boundary)
  TriangleMesh m = make_icosphere(obj.primitive.radius, 4);
  compute_vertex_normals(m);
  return m;
}

// the nodes inside or closer than `tolerance` to the named static object
std::vector<std::uint32_t> touching_nodes(const SceneModel& model, const SoftFixedDef& f,
                                          const ObjectDef& self, const TetMesh& mesh,
                                          double tolerance) {
  const SceneDef& def = model.def;
  std::size_t j = def.objects.size();
  for (std::size_t k = 0; k < def.objects.size(); ++k) {
    if (def.objects[k].name == f.touching) j = k;
  }
  if (j == def.objects.size()) {
    throw located(f.at, self.name + ": no object is named '" + f.touching + "'");
  }
  const ObjectDef& other = def.objects[j];
  if (&other == &self || other.body.dynamic || other.soft) {
    throw located(f.at, self.name + ": '" + f.touching +
                            "' must be another, static object (not dynamic, not soft)");
  }
  std::vector<std::uint32_t> out;
  const auto& nodes = mesh.nodes();
  if (other.source == ObjectDef::Source::primitive) {
    PrimitiveDef p = other.primitive;
    p.X_WS = other.X_WO;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      if (closest_on_primitive(p, nodes[n]).signed_distance < tolerance) {
        out.push_back(static_cast<std::uint32_t>(n));
      }
    }
    return out;
  }
  const TriangleMesh surface = object_surface(model, j);
  const MeshBvh bvh(surface);
  const Eigen::Isometry3d X_OW = other.X_WO.inverse();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Eigen::Vector3d p = X_OW * nodes[n];
    if (bvh.closest(p, tolerance).found || inside_closed_surface(bvh, p)) {
      out.push_back(static_cast<std::uint32_t>(n));
    }
  }
  return out;
}

std::vector<std::uint32_t> fixed_by(const SceneModel& model, const SoftFixedDef& f,
                                    const ObjectDef& obj, const TetMesh& mesh, double tolerance) {
  if (f.kind == SoftFixedDef::Kind::touching) {
    return touching_nodes(model, f, obj, mesh, tolerance);
  }
  std::vector<std::uint32_t> out;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    const Eigen::Vector3d& p = mesh.nodes()[n];
    const bool in =
        f.kind == SoftFixedDef::Kind::below_z
            ? p.z() <= f.below_z_m
            : (p.array() >= f.min_m.array()).all() && (p.array() <= f.max_m.array()).all();
    if (in) out.push_back(static_cast<std::uint32_t>(n));
  }
  return out;
}

// the static objects other than obj a soft body rests on: primitives at their pose, meshes
// by the haptic world's BVH (a mesh outside it is not one)
std::vector<SoftObstacle> obstacles_for(const SceneModel& model, const ObjectDef& obj,
                                        double reach_m) {
  std::vector<SoftObstacle> out;
  const SceneDef& def = model.def;
  for (std::size_t j = 0; j < def.objects.size(); ++j) {
    const ObjectDef& other = def.objects[j];
    if (&other == &obj || other.body.dynamic || other.soft) continue;
    if (other.source == ObjectDef::Source::primitive) {
      PrimitiveDef p = other.primitive;
      p.X_WS = other.X_WO;
      out.push_back(SoftObstacle::of_primitive(p));
      continue;
    }
    const int w = model.objects[j].world_index;
    if (w >= 0 && model.haptic_model->is_mesh(w)) {
      const MeshObjectDef& m = model.haptic_model->mesh(w);
      out.push_back(SoftObstacle::of_mesh(m.bvh, m.X_WM, reach_m));
    }
  }
  return out;
}

bool inside(const SoftInclusionDef& inc, const Eigen::Vector3d& p) {
  if (inc.shape == SoftInclusionDef::Shape::sphere) {
    return (p - inc.centre_m).norm() <= inc.radius_m;
  }
  return ((p - inc.centre_m).cwiseAbs().array() <= inc.half_extent_m.array()).all();
}

// the tet mesh in the world frame and the display surface (object frame)
void build_mesh(const SceneModel& model, std::size_t i, SoftObjectModel& out) {
  const ObjectDef& obj = model.def.objects[i];
  const SoftObjectDef& d = *obj.soft;
  const bool box =
      obj.source == ObjectDef::Source::primitive && obj.primitive.kind == ShapeKind::box;
  if (!d.volume_mesh.empty()) {
    const std::string path = resolve_asset(model.def, d.volume_mesh, d.volume_mesh_at);
    try {
      TetMesh file = read_volume_mesh(path);
      if (d.nodes_per_element == TetMesh::kQuadratic) file = file.to_quadratic();
      out.mesh = transformed(file, obj.X_WO, path);
    } catch (const InputError& e) {
      throw located(d.volume_mesh_at, obj.name + ": " + e.what());
    }
    out.node_spacing_m = mean_corner_edge(out.mesh);
  } else if (box) {
    // a box primitive: the box's own grid (the lattice would round it to whole cells)
    const Eigen::Vector3d h = obj.primitive.half_extent;
    out.mesh = transformed(make_box_tets(-h, h, d.resolution_m, d.nodes_per_element), obj.X_WO,
                           obj.name + " (box lattice)");
    out.node_spacing_m = d.resolution_m;
  } else {
    TetLatticeDef ld;
    ld.resolution_m = d.resolution_m;
    ld.nodes_per_element = d.nodes_per_element;
    ld.source = obj.name;
    try {
      out.mesh = make_tet_lattice(transformed(object_surface(model, i), obj.X_WO), ld).mesh;
    } catch (const InputError& e) {
      throw located(d.resolution_at, obj.name + ": a lattice needs a closed surface: " + e.what());
    }
    out.node_spacing_m = d.resolution_m;
  }
  // the surface the frames draw: the object's own, or a box's (or a volume mesh's on a box)
  // lattice boundary, whose vertices are nodes
  out.surface = box ? boundary_surface(out.mesh, obj.X_WO) : object_surface(model, i);
  std::vector<Eigen::Vector3d> points;
  points.reserve(out.surface.vertices.size());
  for (const Eigen::Vector3f& v : out.surface.vertices)
    points.push_back(obj.X_WO * v.cast<double>());
  out.embedding = embed_points(out.mesh, points);
}

}  // namespace

std::vector<std::array<std::uint32_t, 3>> boundary_faces(const TetMesh& mesh) {
  // each corner face, outward for a right-handed tet, keyed by its sorted nodes
  static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::map<std::array<std::uint32_t, 3>, std::pair<int, std::array<std::uint32_t, 3>>> faces;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto el = mesh.element(e);
    for (const auto& f : kFaces) {
      const std::array<std::uint32_t, 3> t{el[f[0]], el[f[1]], el[f[2]]};
      std::array<std::uint32_t, 3> key = t;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = faces.try_emplace(key, 0, t);
      ++it->second.first;
    }
  }
  std::vector<std::array<std::uint32_t, 3>> out;
  for (const auto& [key, face] : faces) {
    if (face.first == 1) out.push_back(face.second);
  }
  return out;
}

std::vector<std::shared_ptr<const SoftObjectModel>> compile_soft_objects(SceneModel& model) {
  std::vector<std::shared_ptr<const SoftObjectModel>> out;
  const SceneDef& def = model.def;
  for (std::size_t i = 0; i < def.objects.size(); ++i) {
    const ObjectDef& obj = def.objects[i];
    if (!obj.soft) continue;
    const SoftObjectDef& d = *obj.soft;
    auto m = std::make_shared<SoftObjectModel>();
    m->scene_object = static_cast<int>(i);
    m->name = obj.name;
    m->X_WO = obj.X_WO;
    build_mesh(model, i, *m);
    // the material, each element's where an inclusion takes it
    m->body.material = d.material;
    m->body.gravity_m_s2 = def.physics.gravity_m_s2;
    m->body.name = obj.name;
    if (!d.inclusions.empty()) {
      m->body.element_materials.assign(m->mesh.element_count(), d.material);
      std::vector<std::size_t> taken(d.inclusions.size(), 0);
      for (std::size_t e = 0; e < m->mesh.element_count(); ++e) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int k = 0; k < 4; ++k) c += 0.25 * m->mesh.nodes()[m->mesh.element(e)[k]];
        for (std::size_t k = 0; k < d.inclusions.size(); ++k) {  // the last one listed wins
          if (!inside(d.inclusions[k], c)) continue;
          SoftMaterialDef& em = m->body.element_materials[e];
          em.youngs_modulus_pa = d.inclusions[k].youngs_modulus_pa;
          em.poisson_ratio = d.inclusions[k].poisson_ratio;
          ++taken[k];
        }
        if (m->body.element_materials[e].youngs_modulus_pa != d.material.youngs_modulus_pa ||
            m->body.element_materials[e].poisson_ratio != d.material.poisson_ratio) {
          ++m->inclusion_elements;
        }
      }
      for (std::size_t k = 0; k < d.inclusions.size(); ++k) {
        if (taken[k] == 0) {
          warn(model, d.inclusions[k].at,
               obj.name + ": the inclusion holds no element's centroid (it has no effect)");
        }
      }
    }
    // fixed nodes
    for (const SoftFixedDef& f : d.fixed) {
      const std::vector<std::uint32_t> nodes = fixed_by(model, f, obj, m->mesh, m->node_spacing_m);
      if (nodes.empty()) warn(model, f.at, obj.name + ": fixes no node");
      m->fixed_nodes.insert(m->fixed_nodes.end(), nodes.begin(), nodes.end());
    }
    std::sort(m->fixed_nodes.begin(), m->fixed_nodes.end());
    m->fixed_nodes.erase(std::unique(m->fixed_nodes.begin(), m->fixed_nodes.end()),
                         m->fixed_nodes.end());
    if (!def.physics.enabled) {
      warn(model, d.at,
           obj.name +
               ": physics.enabled is false, so the soft body is never stepped (it stands "
               "at rest)");
    }
    m->obstacles = obstacles_for(model, obj, m->node_spacing_m);
    if (m->fixed_nodes.empty() && m->obstacles.empty()) {
      warn(model, d.at,
           obj.name +
               ": no node is fixed and no static object is there to rest on, so it falls "
               "under gravity: add soft.fixed or a static object below it");
    }
    // the step: the physics step, or a whole multiple of it
    const double h = def.physics.step_s;
    m->step_s = d.step_s > 0.0 ? d.step_s : h;
    m->physics_steps_per_step = static_cast<int>(std::lround(m->step_s / h));
    if (m->physics_steps_per_step < 1 ||
        std::abs(m->physics_steps_per_step * h - m->step_s) > 1e-9 * m->step_s) {
      throw located(d.step_at, obj.name + ": must be a whole multiple of physics.step_s (" +
                                   std::to_string(h) + " s)");
    }
    // the body must be one (a good mesh and material): made once here to refuse it now
    try {
      (void)make_soft_body(*m);
    } catch (const InputError& e) {
      throw located(d.at, obj.name + ": " + e.what());
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::unique_ptr<SoftBody> make_soft_body(const SoftObjectModel& model) {
  auto body = std::make_unique<SoftBody>(model.mesh, model.body);
  if (!model.fixed_nodes.empty()) body->fix_nodes(model.fixed_nodes);
  for (const SoftObstacle& o : model.obstacles) body->add_obstacle(o);
  return body;
}

}  // namespace hapto::engine
