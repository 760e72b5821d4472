// display_import.cpp: assimp for display: UVs and the diffuse texture's file.
#include "hapto/view/display_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <stdexcept>

#include "hapto/core/png_file.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/asset_files.hpp"
#include "hapto/engine/scene/texture_check.hpp"

namespace hapto::view {

std::optional<TexturedMesh> import_textured_mesh(const std::string& path, double scale,
                                                 char up_axis, const std::string& asset_root) {
  Assimp::Importer importer;
  const engine::AssetFiles files(importer, asset_root);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_GenNormals);
  files.throw_if_refused(path);
  if (!scene || !scene->mRootNode) {
    throw std::runtime_error(path + ": cannot read it for display: " + importer.GetErrorString());
  }
  TexturedMesh out;
  out.texture_file = engine::display_texture_of(*scene, path);
  render::Geometry& g = out.geometry;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!mesh->HasTextureCoords(0) || !(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(g.positions.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const aiVector3D n = mesh->HasNormals() ? mesh->mNormals[v] : aiVector3D(0, 0, 1);
      Eigen::Vector3f pos(p.x, p.y, p.z), nor(n.x, n.y, n.z);
      if (up_axis == 'y') {
        pos = Eigen::Vector3f(pos.x(), -pos.z(), pos.y());
        nor = Eigen::Vector3f(nor.x(), -nor.z(), nor.y());
      }
      g.positions.push_back(static_cast<float>(scale) * pos);
      g.normals.push_back(nor.normalized());
      g.uvs.emplace_back(mesh->mTextureCoords[0][v].x, mesh->mTextureCoords[0][v].y);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) g.indices.push_back(base + face.mIndices[k]);
    }
  }
  if (g.indices.empty()) return std::nullopt;
  return out;
}

render::Texture load_texture(const std::string& path) {
  engine::read_texture_header(path);  // a regular file, a PNG within the limits, or the reason
  const std::string png = read_input_file(path, engine::kMaxTextureFileBytes, "texture");
  image::Image img;
  try {
    img = image::read_png_memory(png, engine::kMaxTextureSide);
  } catch (const std::runtime_error& e) {  // e.g. cut short after its header
    throw InputError(path, 0, 0, "", e.what());
  }
  render::Texture t;
  t.width = img.width;
  t.height = img.height;
  t.channels = 3;
  t.pixels = img.rgb;
  return t;
}

}  // namespace hapto::view
