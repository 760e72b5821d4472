// texture_check.hpp: display textures checked from their PNG header, before any decoding.
//
// A PNG declares its canvas in its first 33 bytes (signature, IHDR); a 1 kB file can
// declare 100000 x 100000 pixels, which decoding would allocate. So every texture, the
// scene's display.texture and an asset's own (an OBJ's map_Kd), is checked here when the
// scene is compiled (`scene check` too) and again when it is loaded: a regular file of at
// most kMaxTextureFileBytes under the asset root, a PNG of at most kMaxTextureSide pixels
// a side. docs/scenes.md, docs/safety.md.
#pragma once

#include <cstdint>
#include <string>

#include "hapto/engine/geometry/height_map.hpp"
#include "hapto/engine/scene/scene_def.hpp"

namespace hapto::engine {

// a side of at most 8192 pixels: at most 192 MiB decoded as 8-bit RGB
inline constexpr int kMaxTextureSide = 8192;                                       // [pixels]
inline constexpr std::uintmax_t kMaxTextureFileBytes = std::uintmax_t{256} << 20;  // [bytes]

struct TextureSize {
  int width = 0, height = 0;  // [pixels]
};

// the PNG's size from its IHDR chunk; InputError naming the path when it is not a regular
// file within the limit, not a PNG, cut short before its IHDR, or beyond the limits above
TextureSize read_texture_header(const std::string& path);

// the texture object obj shows, checked (the hook of compile_scene): its display.texture,
// or else, when it has no display mesh, asset_texture (the mesh file's own, "" when none;
// MeshCleanReport::texture); InputError located at the object's field
void check_object_texture(const SceneDef& scene, const ObjectDef& obj,
                          const std::string& asset_texture);

// a texture effect's height map: the PNG at path checked as read_texture_header does, then
// decoded (its luminance); InputError naming the path when either fails
HeightMap load_height_map(const std::string& path);

}  // namespace hapto::engine
