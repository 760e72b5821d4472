// asset_files.hpp: the files assimp opens for a mesh, checked as hapto's own reads are.
//
// assimp opens the mesh itself and what it references (an OBJ's mtllib, a glTF's buffers
// and images, ...) through an IOSystem. AssetFiles installs one on an importer through which
// every file must lie under the asset root (both canonical, symlinks resolved) and be a
// regular file within kMaxMeshFileBytes (hapto::open_input_file): a FIFO, /dev/zero or
// /etc/passwd is never read. docs/safety.md, docs/meshes.md.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace Assimp {
class Importer;
}
struct aiScene;

namespace hapto::engine {

// the largest mesh file, and the largest file a mesh references [bytes]
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;

// whether path lies under root once both are made absolute and canonical (symlinks
// resolved, missing trailing parts kept as written)
bool lies_under(const std::string& root, const std::string& path);

// the diffuse texture display shows of an assimp scene: that of the material of its first
// triangle mesh with UVs whose material names one, resolved against the mesh file's folder
// ("" when none; embedded textures, "*N", are not read). Unchecked: texture_check.hpp.
std::string display_texture_of(const aiScene& scene, const std::string& mesh_path);

class AssetFiles {
 public:
  // root: the folder every file must lie under
  AssetFiles(Assimp::Importer& importer, const std::string& root);
  ~AssetFiles();
  AssetFiles(const AssetFiles&) = delete;
  AssetFiles& operator=(const AssetFiles&) = delete;

  // throws hapto::InputError for the first file assimp was refused, naming it (and the
  // mesh, when it was a file the mesh references); nothing when none was
  void throw_if_refused(const std::string& mesh_path) const;

  struct Refusal;

 private:
  std::shared_ptr<Refusal> refused_;  // shared with the IOSystem, which the importer owns
};

}  // namespace hapto::engine
