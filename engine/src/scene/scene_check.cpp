// scene_check.cpp: a scene file checked without running it.
#include "hapto/engine/scene/scene_check.hpp"

#include <exception>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

SceneCheck check_scene(const std::string& path,
                       const std::function<void(const SceneModel&)>& also) {
  SceneCheck r;
  r.path = path;
  try {
    r.model = load_scene(path);
    if (also) also(r.model);
  } catch (const InputError& e) {
    r.errors.push_back(e.what());
  } catch (const std::exception& e) {
    r.errors.push_back(path + ": " + e.what());
  }
  return r;
}

std::array<CleaningFigure, 5> cleaning_figures(const MeshCleanReport& c) {
  return {{{"degenerate_dropped", c.degenerate_dropped},
           {"duplicate_dropped", c.duplicate_dropped},
           {"vertices_welded", c.vertices_welded},
           {"open_edges", c.open_edges},
           {"non_manifold_edges", c.non_manifold_edges}}};
}

}  // namespace hapto::engine
