// mesh_refusal.hpp: the message a mesh file is refused with, for the mesh-import tests.
#pragma once

#include <string>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace hapto::engine::test_support {

// the message of the InputError import_mesh throws ("" when it loads)
inline std::string refusal(const std::string& path) {
  try {
    import_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace hapto::engine::test_support
