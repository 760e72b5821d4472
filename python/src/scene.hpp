// scene.hpp: the Python scene object: a compiled scene, shared by the engines made from it
// (an engine keeps its scene alive).
#pragma once

#include <memory>
#include <string>

#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::python {

struct Scene {
  engine::SceneModel model;
  std::string path;  // the file it was loaded from
};

std::shared_ptr<Scene> load_scene(const std::string& path);

}  // namespace hapto::python
