// scene_textures.cpp: the texture a scene object shows, checked when the scene is compiled.
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/asset_files.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/engine/scene/texture_check.hpp"

namespace hapto::engine {

void check_object_texture(const SceneDef& scene, const ObjectDef& obj,
                          const std::string& asset_texture) {
  const bool own = obj.display.texture.empty();
  const SourceLocation& at =
      own || obj.display.texture_at.file.empty() ? obj.mesh_at : obj.display.texture_at;
  const auto fail = [&](const std::string& what) {
    throw InputError(at.file, at.line, at.column, at.field, obj.name + ": " + what);
  };
  // the asset's own texture is shown only on the mesh file itself
  if (own && (asset_texture.empty() || !obj.display.mesh.empty())) return;
  const std::string path = own ? asset_texture : resolve_asset(scene, obj.display.texture, at);
  if (own && !lies_under(scene.asset_root, path)) {
    fail("the texture its material names, '" + path + "', leaves the asset root " +
         scene.asset_root);
  }
  try {
    read_texture_header(path);
  } catch (const InputError& e) {
    fail(std::string("display texture: ") + e.what());
  }
}

}  // namespace hapto::engine
