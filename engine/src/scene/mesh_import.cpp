// mesh_import.cpp: import_mesh: pick a reader, check the result, clean it.
//
// PLY and binary STL go to our readers (mesh_import_ply.cpp, mesh_import_stl.cpp), the
// rest to assimp. assimp's scene is walked defensively (indices checked, node depth
// bounded), and files that are known to make assimp 5.2 exhaust memory are refused
// before it sees them (docs/meshes.md).
#include "hapto/engine/scene/mesh_import.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <new>
#include <stdexcept>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/asset_files.hpp"
#include "mesh_import_internal.hpp"

namespace hapto::engine {

namespace detail {

std::string read_whole_file(const std::string& path) {
  return read_input_file(path, kMaxMeshFileBytes, "mesh file");
}

}  // namespace detail

namespace {

constexpr double kHugeCoordinate = 1e6;  // [m] after scaling: surely a unit mistake
constexpr int kMaxNodeDepth = 256;       // assimp scene graphs deeper than this are refused
// the most triangles a scene graph may instance (its meshes, once per node using them)
constexpr std::size_t kMaxInstancedTriangles = std::size_t{1} << 24;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string file_start(const std::string& path, std::size_t n) {
  std::string s(n, '\0');
  const InputFile f = open_input_file(path, kMaxMeshFileBytes, "mesh file");
  s.resize(std::fread(s.data(), 1, n, f.get()));
  return s;
}

bool starts_with_ply(const std::string& head) {
  return head.rfind("ply\n", 0) == 0 || head.rfind("ply\r\n", 0) == 0;
}

// assimp 5.2's OFF reader allocates what the header declares (wrapped to 32 bits)
// before reading any vertex: a corrupt count fills memory. A vertex takes at least 6
// bytes ("0 0 0\n") and a face 2, so counts beyond the file's size are refused here.
void check_off_header(const std::string& path, std::uintmax_t size) {
  const std::string head = file_start(path, 4096);
  std::size_t i = 0;
  auto skip_space_and_comments = [&] {
    for (;;) {
      while (i < head.size() && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
      if (i < head.size() && head[i] == '#') {
        while (i < head.size() && head[i] != '\n') ++i;
        continue;
      }
      return;
    }
  };
  skip_space_and_comments();
  while (i < head.size() && std::isalpha(static_cast<unsigned char>(head[i]))) ++i;  // OFF
  std::uint64_t counts[2] = {0, 0};
  for (std::uint64_t& c : counts) {
    skip_space_and_comments();
    const auto r = std::from_chars(head.data() + i, head.data() + head.size(), c);
    if (r.ec == std::errc::result_out_of_range) c = UINT64_MAX;
    if (r.ec != std::errc() && r.ec != std::errc::result_out_of_range) return;  // assimp's say
    i = static_cast<std::size_t>(r.ptr - head.data());
  }
  const std::uint64_t limit = size / 2;
  if (counts[0] > size / 6 || counts[1] > limit || counts[0] > UINT32_MAX ||
      counts[1] > UINT32_MAX) {
    throw InputError(path, 1, 1, "",
                     "the OFF header declares " + std::to_string(counts[0]) + " vertices and " +
                         std::to_string(counts[1]) + " faces, more than a file of " +
                         std::to_string(size) + " bytes can hold");
  }
}

// assimp 5.2's OFF reader (OFFLoader.cpp) drops a face line whose vertex count is 0 or
// above 9 by decrementing the mesh's face count without counting the line as a face: more
// such lines than the header's face count wrap the count below zero (2^32 - 1 faces), and
// the scene is then read far out of bounds (a crash). A file that ends before its last
// face leaves empty faces, on which the triangulation's assertion aborts. Its line reader
// also writes one byte past its 4096-byte line buffer on longer lines. fuzz_mesh_import
// found the first two. So the file is walked here as that reader walks it (header tokens,
// then one line a vertex, one a face) and all three are refused. Call after
// check_off_header (the counts fit the file).
void check_off_face_lines(const std::string& path) {
  std::string s = detail::read_whole_file(path);
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  // assimp converts UTF-16 and UTF-32 (by their byte-order mark) to UTF-8 first and drops a
  // UTF-8 mark; an OFF file is ASCII, so the first are refused rather than converted here
  if (s.size() >= 2 &&
      ((byte(0) == 0xFF && byte(1) == 0xFE) || (byte(0) == 0xFE && byte(1) == 0xFF) ||
       (s.size() >= 4 && byte(0) == 0 && byte(1) == 0 && byte(2) == 0xFE && byte(3) == 0xFF))) {
    throw InputError(path, 1, 1, "", "an OFF file must be ASCII text, not UTF-16 or UTF-32");
  }
  if (s.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) s.erase(0, 3);
  // s[s.size()] is the NUL assimp appends; everything below stops at a NUL
  const std::size_t n = s.size() + 1;
  std::size_t i = 0;
  const auto skip_spaces_and_line_ends = [&] {
    while (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n') ++i;
  };
  const auto next_token = [&] {  // OFFLoader's NextToken: spaces, line ends, comment lines
    skip_spaces_and_line_ends();
    while (i < n && (s[i] == '#' || s[i] == '\n' || s[i] == '\r')) {
      while (s[i] != '\r' && s[i] != '\n' && s[i] != '\0') ++i;
      while (s[i] == '\r' || s[i] == '\n') ++i;
      skip_spaces_and_line_ends();
    }
  };
  const auto strtoul10 = [&](std::size_t& k) {  // digits, wrapping at 2^32 as assimp's do
    std::uint32_t v = 0;
    while (s[k] >= '0' && s[k] <= '9') v = v * 10u + static_cast<std::uint32_t>(s[k++] - '0');
    return v;
  };
  const auto line_at = [&](std::size_t k) {
    return 1 + static_cast<int>(
                   std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), '\n'));
  };
  constexpr std::size_t kLineBuffer = 4096;  // assimp's line buffer, with its NUL
  const auto is_line_end = [](char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; };
  std::size_t line_start = 0;
  const auto next_line = [&] {  // ParsingUtils' GetNextLine; the line starts at line_start
    if (s[i] == '\0') return false;
    line_start = i;
    while (!is_line_end(s[i])) ++i;
    if (i - line_start >= kLineBuffer - 1) {
      throw InputError(path, line_at(line_start), 1, "",
                       "a line of " + std::to_string(i - line_start) +
                           " characters: OFF lines must be shorter than " +
                           std::to_string(kLineBuffer - 1));
    }
    while (is_line_end(s[i]) && s[i] != '\0') ++i;
    return true;
  };
  // the header: [ST][C][N][4][n]OFF [dimension] vertices faces edges; what the reader
  // refuses (without crashing) ends the walk
  next_token();
  bool has_dimension = false;
  if (i + 2 < n && s[i] == 'S' && s[i + 1] == 'T') i += 2;
  if (i + 1 < n && s[i] == 'C') ++i;
  if (i + 1 < n && s[i] == 'N') ++i;
  if (i + 1 < n && s[i] == '4') ++i;
  if (i + 1 < n && s[i] == 'n') {
    has_dimension = true;
    ++i;
  }
  if (i + 3 < n && s[i] == 'O' && s[i + 1] == 'F' && s[i + 2] == 'F') {
    i += 3;
    next_token();
  } else {
    next_token();
    if (i + 1 >= n || s[i] < '0' || s[i] > '9') return;
  }
  if (has_dimension) {
    const std::uint32_t dimensions = strtoul10(i);
    next_token();
    if (dimensions > 3) return;
  }
  next_token();
  const std::uint32_t vertices = strtoul10(i);
  next_token();
  const std::uint32_t faces = strtoul10(i);
  next_token();
  strtoul10(i);  // edges
  next_token();
  if (vertices == 0 || faces == 0) return;
  // one line a vertex, then one a face until `faces` lines had a count in 1..9
  for (std::uint32_t v = 0; v < vertices && next_line();) ++v;
  std::uint64_t dropped = 0;
  std::uint32_t f = 0;
  while (f < faces && next_line()) {
    std::size_t k = line_start;
    while (s[k] == ' ' || s[k] == '\t') ++k;
    const std::uint32_t count = strtoul10(k);
    if (count >= 1 && count <= 9) {
      ++f;
    } else if (++dropped > faces) {
      throw InputError(path, line_at(line_start), 1, "",
                       "more face lines without a vertex count of 1 to 9 than the " +
                           std::to_string(faces) + " faces the OFF header declares");
    }
  }
  // a file that ends early leaves faces without vertices, on which assimp's triangulation
  // aborts (Debian builds it with its assertions on)
  if (f < faces) {
    throw InputError(path, line_at(i), 1, "",
                     "the file ends after " + std::to_string(f) + " of the " +
                         std::to_string(faces) + " faces the OFF header declares: truncated");
  }
}

// COLLADA's index lists (<p>, <vcount>) are lists of unsigned integers (the schema's
// ListOfUInts). assimp 5.2's reader, given another character inside one (fuzz_mesh_import
// found "0`1"), misreads the list and asks for 3 GB. So the lists are checked here first:
// digits and white space only, the first other character named at its line and column.
void check_collada_index_lists(const std::string& path) {
  const std::string s = detail::read_whole_file(path);
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n') {
      ++line;
      line_start = i + 1;
      continue;
    }
    if (s[i] != '<') continue;
    // the start tag <p ...> or <vcount ...> (not <param>, <polylist>, ...)
    std::string tag;
    if (s.compare(i + 1, 1, "p") == 0 && i + 2 < s.size() &&
        (s[i + 2] == '>' || std::isspace(static_cast<unsigned char>(s[i + 2])))) {
      tag = "p";
    } else if (s.compare(i + 1, 6, "vcount") == 0 && i + 7 < s.size() &&
               (s[i + 7] == '>' || std::isspace(static_cast<unsigned char>(s[i + 7])))) {
      tag = "vcount";
    } else {
      continue;
    }
    std::size_t k = s.find('>', i);
    if (k == std::string::npos) return;    // assimp's XML parser refuses the file
    for (std::size_t j = i; j < k; ++j) {  // the start tag's own lines
      if (s[j] == '\n') {
        ++line;
        line_start = j + 1;
      }
    }
    if (s[k - 1] == '/') {  // an empty element
      i = k;
      continue;
    }
    for (++k; k < s.size() && s[k] != '<'; ++k) {
      const unsigned char c = static_cast<unsigned char>(s[k]);
      if (c == '\n') {
        ++line;
        line_start = k + 1;
        continue;
      }
      if (std::isdigit(c) || c == ' ' || c == '\t' || c == '\r') continue;
      throw InputError(path, line, static_cast<int>(k - line_start) + 1, tag,
                       "a COLLADA <" + tag + "> index list holds '" + std::string(1, s[k]) +
                           "': only unsigned integers separated by white space are allowed");
    }
    i = k - 1;
  }
}

struct Gathered {
  TriangleMesh mesh;
  std::size_t non_triangles = 0;
  std::string texture;  // display_texture_of the assimp scene
};

// all meshes of the scene graph, with their node transforms, into one mesh
void gather(const std::string& path, const aiScene* scene, const aiNode* node,
            const aiMatrix4x4& parent, int depth, Gathered& out) {
  if (depth > kMaxNodeDepth) throw InputError(path, 0, 0, "", "the scene graph is too deep");
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    if (node->mMeshes == nullptr || node->mMeshes[m] >= scene->mNumMeshes) {
      throw InputError(path, 0, 0, "", "a node refers to a mesh the file does not have");
    }
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    if (mesh == nullptr || (mesh->mNumVertices > 0 && mesh->mVertices == nullptr)) continue;
    if (out.mesh.triangles.size() + mesh->mNumFaces > kMaxInstancedTriangles) {
      throw InputError(path, 0, 0, "",
                       "the scene graph instances more than " +
                           std::to_string(kMaxInstancedTriangles) + " triangles");
    }
    const auto base = static_cast<std::uint32_t>(out.mesh.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X * mesh->mVertices[v];
      out.mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces && mesh->mFaces != nullptr; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3 || face.mIndices == nullptr) {
        ++out.non_triangles;  // points and lines
        continue;
      }
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw InputError(path, 0, 0, "", "a face refers to a vertex the mesh does not have");
        }
      }
      out.mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren && node->mChildren != nullptr; ++c) {
    if (node->mChildren[c] != nullptr) {
      gather(path, scene, node->mChildren[c], X, depth + 1, out);
    }
  }
}

Gathered read_with_assimp(const std::string& path, std::uintmax_t size, const std::string& root) {
  const std::string ext = lower_extension(path);
  const std::string head = file_start(path, 8);
  // assimp reads a file as OFF by its extension or, when it finds no reader by the
  // extension, by "off" (any case) as its first 3 bytes
  std::string head3 = head.substr(0, 3);
  std::transform(head3.begin(), head3.end(), head3.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool off = ext == ".off" || head3 == "off";
  if (off || head.find("OFF") != std::string::npos) check_off_header(path, size);
  if (off) check_off_face_lines(path);
  if (ext == ".dae" || file_start(path, 512).find("<COLLADA") != std::string::npos)
    check_collada_index_lists(path);
  if (ext == ".gltf" || ext == ".glb" || head.rfind("glTF", 0) == 0) {
    detail::check_gltf_node_graph(path);
  }
  Assimp::Importer importer;
  const AssetFiles files(importer, root);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  files.throw_if_refused(path);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    const std::string why = importer.GetErrorString();
    throw InputError(
        path, 0, 0, "",
        "cannot import the mesh: " + (why.empty() ? "assimp found no scene in it" : why));
  }
  Gathered g;
  gather(path, scene, scene->mRootNode, aiMatrix4x4(), 0, g);
  g.texture = display_texture_of(*scene, path);
  return g;
}

}  // namespace

TriangleMesh import_mesh(const std::string& path, const MeshImportDef& def,
                         MeshCleanReport* report) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, 0, "", "no such mesh file");
  open_input_file(path, kMaxMeshFileBytes, "mesh file");  // a regular file within the limit
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) throw InputError(path, 0, 0, "", "the mesh file is empty");
  const std::string ext = lower_extension(path);
  Gathered g;
  std::string reader = "assimp";
  try {
    if (def.reader == MeshReader::automatic &&
        (ext == ".ply" || starts_with_ply(file_start(path, 5)))) {
      g.mesh = read_ply(path, &g.non_triangles);
      reader = "ply";
    } else if (def.reader == MeshReader::automatic && ext == ".stl" && is_binary_stl(path)) {
      g.mesh = read_stl_binary(path);
      reader = "stl";
    } else {
      const std::string root = def.asset_root.empty()
                                   ? std::filesystem::path(path).parent_path().string()
                                   : def.asset_root;
      g = read_with_assimp(path, size, root.empty() ? "." : root);
    }
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0, "", "not enough memory to import the mesh");
  } catch (const std::length_error&) {
    throw InputError(path, 0, 0, "", "not enough memory to import the mesh");
  }
  TriangleMesh& mesh = g.mesh;
  if (mesh.triangles.empty()) {
    throw InputError(path, 0, 0, "",
                     g.non_triangles == 0
                         ? "the file has no triangles"
                         : "the file has no triangles, only " + std::to_string(g.non_triangles) +
                               " points or lines");
  }
  const auto s = static_cast<float>(def.scale);
  for (Eigen::Vector3f& v : mesh.vertices) {
    if (!v.allFinite()) throw InputError(path, 0, 0, "", "a vertex is NaN or infinite");
    v *= s;
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kHugeCoordinate) {
      throw InputError(path, 0, 0, "", "a vertex lies beyond 1000 km: check the unit scale");
    }
  }
  MeshCleanReport rep;
  try {
    rep = clean_mesh(mesh, def.weld_tolerance_rel);
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0, "", "not enough memory to clean the mesh");
  }
  if (mesh.triangles.empty()) throw InputError(path, 0, 0, "", "no triangles left after cleaning");
  rep.non_triangles_dropped = g.non_triangles;
  rep.reader = reader;
  rep.texture = g.texture;
  if (report != nullptr) *report = rep;
  return mesh;
}

}  // namespace hapto::engine
