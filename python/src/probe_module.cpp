// probe_module.cpp: hapto.touch(mesh, sphere_radius=...), `hapto touch --json` from Python:
// the same lab::run_touch_probe on the same mesh (a file assimp reads, or icosphere:LEVEL),
// its figures under the CLI's keys, in its order.
#include <utility>

#include "bindings.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "hapto/lab/touch_probe.hpp"
#include "interruptible.hpp"

namespace hapto::python {

namespace {

constexpr const char* kWhere = "touch";

py::dict touch(py::handle mesh_arg, py::handle sphere_radius, py::handle scale, py::handle depth,
               py::handle stiffness, py::handle proxy_radius, py::handle ticks) {
  lab::TouchDef def;
  const std::string name = text_arg(mesh_arg, kWhere, "mesh");
  def.sphere_radius = number_arg(sphere_radius, kWhere, "sphere_radius", 1e-4, 10.0);
  def.depth = number_arg(depth, kWhere, "depth", 1e-6, 1.0);
  def.stiffness = number_arg(stiffness, kWhere, "stiffness", 1.0, 1e6);
  def.ticks = static_cast<int>(integer_arg(ticks, kWhere, "ticks", 1, 10'000'000));
  def.proxy_radius = number_arg(proxy_radius, kWhere, "proxy_radius", 0.0, 1.0);
  if (!(def.depth < def.sphere_radius))
    throw py::value_error("touch: depth: expected depth < sphere_radius");
  if (!(def.proxy_radius < def.sphere_radius))
    throw py::value_error("touch: proxy_radius: expected proxy_radius < sphere_radius");
  engine::MeshImportDef imp;
  imp.scale = number_arg(scale, kWhere, "scale", 1e-9, 1e6);
  const bool ico = name.rfind("icosphere:", 0) == 0;
  int level = 0;
  if (ico) {
    const std::string l = name.substr(10);
    if (l.size() != 1 || l[0] < '0' || l[0] > '9')
      throw py::value_error("touch: mesh: expected icosphere:LEVEL with 0 <= LEVEL <= 9, got '" +
                            name + "'");
    level = l[0] - '0';
  }
  const lab::TouchResult r = interruptible([name, def, imp, ico, level] {
    const engine::TriangleMesh mesh =
        ico ? engine::make_icosphere(def.sphere_radius, level) : engine::import_mesh(name, imp);
    return lab::run_touch_probe(mesh, def);
  });
  // the keys of `hapto touch --json`, in its order
  using Figure = double lab::TouchResult::*;
  py::dict d;
  d["mesh"] = name;
  d["triangles"] = static_cast<long long>(r.triangles);
  d["force_mean_n"] = r.force_mean_n;
  d["force_rel_error_max"] = r.force_rel_error_max;
  d["contact_lost_ticks"] = static_cast<long long>(r.contact_lost_ticks);
  for (const auto& [key, figure] :
       {std::pair<const char*, Figure>{"tick_us_p50", &lab::TouchResult::tick_us_p50},
        {"tick_us_p99", &lab::TouchResult::tick_us_p99},
        {"tick_us_max", &lab::TouchResult::tick_us_max},
        {"bvh_build_ms", &lab::TouchResult::bvh_build_ms}})
    d[key] = r.*figure;
  return d;
}

}  // namespace

void init_probe(py::module_& m) {
  m.def("touch", &touch, py::arg("mesh"), py::kw_only(), py::arg("sphere_radius"),
        py::arg("scale") = 1.0, py::arg("depth") = 0.002, py::arg("stiffness") = 1000.0,
        py::arg("proxy_radius") = 0.0, py::arg("ticks") = 10000,
        "press a scripted device into a mesh approximating a sphere of radius sphere_radius "
        "[m] at the origin, then slide around it: the dict of `hapto touch --json` (a mesh "
        "file, or icosphere:LEVEL); Ctrl-C stops it");
}

}  // namespace hapto::python
