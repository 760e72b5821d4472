// display_import.hpp: what an asset carries for display: texture coordinates and its
// diffuse texture (the haptic import keeps geometry only).
#pragma once

#include <optional>
#include <string>

#include "hapto/render/render_model.hpp"

namespace hapto::view {

struct TexturedMesh {
  render::Geometry geometry;  // positions [m] (scaled, z up), normals, uvs
  std::string texture_file;   // the asset's diffuse texture, resolved ("" when none)
};

// the asset's triangles with their first UV set (nullopt when it has none); throws
// std::runtime_error naming the file when assimp cannot read it, InputError when a file it
// opens is refused (engine::AssetFiles: outside asset_root, not a regular file, too large)
std::optional<TexturedMesh> import_textured_mesh(const std::string& path, double scale,
                                                 char up_axis, const std::string& asset_root);

// a PNG as a texture, checked from its header first (engine::read_texture_header);
// InputError naming the file
render::Texture load_texture(const std::string& path);

}  // namespace hapto::view
