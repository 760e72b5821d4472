// mesh_import.hpp: triangle meshes from files, welded and cleaned.
//
// PLY and binary STL are read by our own readers (assimp 5.2 reads a PLY triangle strip
// as one triangle, and ours are faster);
// everything else (OBJ, glTF/GLB, COLLADA, 3DS, FBX, OFF, ASCII STL, ...) by assimp with
// triangulation only. assimp's own JoinIdenticalVertices is far too slow on large scans,
// so vertices are welded here within a tolerance relative to the mesh's size, and
// degenerate and duplicate triangles are dropped and counted. Errors name the path.
// docs/meshes.md has the formats, the messages and the measured speeds.
#pragma once

#include <cstddef>
#include <string>

#include "hapto/engine/geometry/triangle_mesh.hpp"

namespace hapto::engine {

enum class MeshReader {
  automatic,  // our PLY and binary STL readers, assimp for the rest
  assimp,     // assimp for every format (comparisons)
};

struct MeshImportDef {
  double scale = 1.0;                // file units -> metres
  double weld_tolerance_rel = 1e-7;  // times the bounding-box diagonal
  MeshReader reader = MeshReader::automatic;
  // every file the mesh references (an OBJ's mtllib, a glTF's buffers, ...) must lie under
  // this folder ("": the mesh file's own folder)
  std::string asset_root{};
};

struct MeshCleanReport {
  std::size_t input_triangles = 0;
  std::size_t degenerate_dropped = 0;
  std::size_t duplicate_dropped = 0;
  std::size_t vertices_welded = 0;     // input vertices merged into others
  std::size_t open_edges = 0;          // edges with one triangle (a shell or holes)
  std::size_t non_manifold_edges = 0;  // edges with three or more
  // filled by import_mesh only
  std::size_t non_triangles_dropped = 0;  // points and lines in the file
  std::string reader{};                   // "ply", "stl" or "assimp"
  std::string texture{};  // the texture display would show (display_texture_of), unchecked
};

// throws hapto::InputError naming the path: missing or unreadable file, not a regular file
// or larger than kMaxMeshFileBytes (asset_files.hpp), a file it references outside the
// asset root or refused for the same reasons, a glTF node with several parents, more than
// 2^24 triangles instanced by the scene graph, a format no
// reader can import, a malformed or truncated file, indices out of range, no triangles,
// NaN or huge coordinates
TriangleMesh import_mesh(const std::string& path, const MeshImportDef& def = {},
                         MeshCleanReport* report = nullptr);

// weld, drop degenerate and duplicate triangles, count open and non-manifold edges
MeshCleanReport clean_mesh(TriangleMesh& mesh, double weld_tolerance_rel = 1e-7);

// our readers, unwelded and unscaled (import_mesh uses them); InputError naming the path.
// read_ply: ascii and binary (little and big endian); vertex x, y, z of any scalar type;
// `face` lists (polygons fanned) and `tristrips` lists (-1 restarts, alternating winding).
// non_triangles counts faces of fewer than three vertices.
TriangleMesh read_ply(const std::string& path, std::size_t* non_triangles = nullptr);
// read_stl_binary: 80-byte header, triangle count, 50 bytes a triangle; the size must
// match the count exactly (is_binary_stl tells whether it does)
TriangleMesh read_stl_binary(const std::string& path);
bool is_binary_stl(const std::string& path);

// writers (test and benchmark inputs, exports): binary STL, binary little-endian PLY,
// OBJ, glTF 2.0 binary (GLB). InputError naming the path when it cannot be written.
void write_stl_binary(const std::string& path, const TriangleMesh& mesh);
void write_ply_binary(const std::string& path, const TriangleMesh& mesh);
void write_obj(const std::string& path, const TriangleMesh& mesh);
void write_glb(const std::string& path, const TriangleMesh& mesh);

}  // namespace hapto::engine
