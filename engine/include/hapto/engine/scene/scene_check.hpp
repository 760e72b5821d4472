// scene_check.hpp: a scene file checked without running it (what it would load, or why it
// would not): one implementation for `hapto scene check` (cli/scene_commands.cpp) and
// hapto.scene.check() (python/src/scene_module.cpp), each of which only writes it out.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "hapto/engine/scene/mesh_import.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {

struct SceneCheck {
  std::string path;
  std::vector<std::string> errors;  // located (InputError's message), or "PATH: what"
  SceneModel model;                 // what loaded (empty when it did not): warnings, objects
  bool valid() const { return errors.empty(); }
};

// loads and compiles the scene at path, then runs also (the display's own check, which the
// engine does not know: view::check_display) on it; an error is reported, never thrown
SceneCheck check_scene(const std::string& path,
                       const std::function<void(const SceneModel&)>& also = {});

// one figure of an object's mesh cleaning under its stable key ("degenerate_dropped", ...)
struct CleaningFigure {
  const char* key;
  std::size_t value;
};

// the cleaning figures of an object, in the reports' order
std::array<CleaningFigure, 5> cleaning_figures(const MeshCleanReport& c);

}  // namespace hapto::engine
