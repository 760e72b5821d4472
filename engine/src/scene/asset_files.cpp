// asset_files.cpp: assimp's IOSystem with hapto's checks on every file it opens.
#include "hapto/engine/scene/asset_files.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

#include <assimp/DefaultIOStream.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "hapto/core/input_files.hpp"

namespace hapto::engine {

namespace fs = std::filesystem;

struct AssetFiles::Refusal {
  std::optional<InputError> first;
};

namespace {

// absolute and canonical, without a trailing separator ("" when it cannot be made so)
fs::path canonical(const std::string& path) {
  std::error_code ec;
  const fs::path full = fs::absolute(path, ec);
  if (ec) return {};
  fs::path p = fs::weakly_canonical(full, ec);
  if (ec) return {};
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

// DefaultIOStream's constructor is for its friends and heirs: this one takes a FILE that
// open_input_file checked
class CheckedStream : public Assimp::DefaultIOStream {
 public:
  CheckedStream(std::FILE* file, const std::string& name) : DefaultIOStream(file, name) {}
};

class CheckedIoSystem : public Assimp::DefaultIOSystem {
 public:
  CheckedIoSystem(std::string root, std::shared_ptr<AssetFiles::Refusal> refused)
      : root_(std::move(root)), refused_(std::move(refused)) {}

  // by stat: DefaultIOSystem's opens the file (a FIFO would block); Open checks the rest
  bool Exists(const char* file) const override {
    std::error_code ec;
    return file != nullptr && fs::exists(file, ec);
  }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    // a missing file is no refusal: assimp probes optional ones (an .md5anim beside an
    // .md5mesh) and says itself when a needed one is missing
    if (!Exists(file)) return nullptr;
    try {
      if (mode == nullptr || std::string(mode).find_first_of("wa+") != std::string::npos) {
        throw InputError(file, 0, 0, "", "assimp may only read files");
      }
      if (!lies_under(root_, file)) {
        throw InputError(
            file, 0, 0, "",
            "outside the asset root " + root_ + ": a mesh may reference only files under it");
      }
      InputFile f = open_input_file(file, kMaxMeshFileBytes, "mesh file");
      auto* stream = new CheckedStream(f.get(), file);
      f.release();  // the stream closes it
      return stream;
    } catch (const InputError& e) {
      if (!refused_->first) refused_->first = e;
      return nullptr;
    }
  }

 private:
  std::string root_;
  std::shared_ptr<AssetFiles::Refusal> refused_;
};

}  // namespace

bool lies_under(const std::string& root, const std::string& path) {
  const fs::path r = canonical(root), p = canonical(path);
  if (r.empty() || p.empty()) return false;
  // component by component, so that /a/bc is not under /a/b
  return std::mismatch(r.begin(), r.end(), p.begin(), p.end()).first == r.end();
}

std::string display_texture_of(const aiScene& scene, const std::string& mesh_path) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr || !mesh->HasTextureCoords(0) ||
        (mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 ||
        mesh->mMaterialIndex >= scene.mNumMaterials) {
      continue;
    }
    aiString file;
    if (scene.mMaterials[mesh->mMaterialIndex]->GetTexture(aiTextureType_DIFFUSE, 0, &file) ==
            AI_SUCCESS &&
        file.length > 0 && file.C_Str()[0] != '*') {
      return (fs::path(mesh_path).parent_path() / file.C_Str()).lexically_normal().string();
    }
  }
  return {};
}

AssetFiles::AssetFiles(Assimp::Importer& importer, const std::string& root)
    : refused_(std::make_shared<Refusal>()) {
  importer.SetIOHandler(new CheckedIoSystem(canonical(root).string(), refused_));
}

AssetFiles::~AssetFiles() = default;

void AssetFiles::throw_if_refused(const std::string& mesh_path) const {
  if (!refused_->first) return;
  const InputError& e = *refused_->first;
  if (canonical(e.file()) == canonical(mesh_path)) throw e;  // the mesh itself
  throw InputError(mesh_path, 0, 0, "",
                   std::string("a file it references is refused: ") + e.what());
}

}  // namespace hapto::engine
