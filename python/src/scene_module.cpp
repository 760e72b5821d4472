// scene_module.cpp: hapto.scene: check(path), the dict of `hapto scene check --json`, and
// load(path), a scene for hapto.Engine (hapto.InputError for a bad file).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/engine/scene/scene_check.hpp"
#include "hapto/view/scene_render.hpp"
#include "scene.hpp"

namespace hapto::python {

namespace {

py::dict object_info(const engine::SceneObjectInfo& o) {
  py::dict d, c;
  d["name"] = o.name;
  d["triangles"] = o.triangles;
  d["bvh_build_ms"] = o.bvh_build_ms;
  for (const engine::CleaningFigure& f : engine::cleaning_figures(o.clean)) c[f.key] = f.value;
  d["cleaning"] = c;
  return d;
}

// what `hapto scene check --json` prints (cli/scene_commands.cpp), key for key, from the
// same engine::check_scene: a bad file is reported in "errors", not raised
py::dict check(py::handle path_arg) {
  const std::string path = text_arg(path_arg, "scene.check", "path");
  engine::SceneCheck r;
  {
    py::gil_scoped_release nogil;
    r = engine::check_scene(path, view::check_display);  // as `hapto scene check`
  }
  py::dict d;
  d["scene"] = path;
  d["valid"] = r.valid();
  d["errors"] = r.errors;
  d["warnings"] = r.model.warnings;
  py::list objects;
  for (const engine::SceneObjectInfo& o : r.model.objects) objects.append(object_info(o));
  d["objects"] = objects;
  return d;
}

}  // namespace

std::shared_ptr<Scene> load_scene(const std::string& path) {
  auto s = std::make_shared<Scene>();
  s->path = path;
  py::gil_scoped_release nogil;
  s->model = engine::load_scene(path);
  return s;
}

void init_scene(py::module_& m) {
  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene", "a compiled scene (hapto.scene.load)")
      .def_property_readonly("path", [](const Scene& s) { return s.path; })
      .def_property_readonly("name", [](const Scene& s) { return s.model.def.name; })
      .def_property_readonly(
          "device", [](const Scene& s) { return s.model.def.device; },
          "the device the scene names (sim, sim:MODEL.yaml, ideal...)")
      .def_property_readonly("duration_s",
                             [](const Scene& s) { return s.model.def.run.duration_s; })
      .def_property_readonly("haptic_rate_hz",
                             [](const Scene& s) { return s.model.def.run.haptic_rate_hz; })
      .def_property_readonly("warnings", [](const Scene& s) { return s.model.warnings; })
      .def_property_readonly("objects",
                             [](const Scene& s) {
                               py::list l;
                               for (const auto& o : s.model.objects) l.append(object_info(o));
                               return l;
                             })
      .def("__repr__", [](const Scene& s) {
        return "<hapto.scene.Scene '" + s.model.def.name + "' from " + s.path + ">";
      });
  m.def("check", &check, py::arg("path"),
        "validate a scene file without running it: the dict of `hapto scene check --json`");
  m.def(
      "load", [](py::handle path) { return load_scene(text_arg(path, "scene.load", "path")); },
      py::arg("path"), "load and compile a scene file (hapto.InputError when it is bad)");
}

}  // namespace hapto::python
