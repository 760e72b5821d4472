// volume_mesh_file.hpp: tetrahedral volume meshes made elsewhere, read into a TetMesh.
//
//   .msh          gmsh, ASCII, format 2.x or 4.x: 4-node (type 4) and 10-node (type 11)
//                 tetrahedra; points, lines and triangles (boundary elements) are skipped
//   .node / .ele  TetGen: either file names the pair (x.1.node beside x.1.ele); 4 or 10
//                 nodes per tetrahedron, numbering from 0 or 1 as the .node file starts
//   .vtk          VTK legacy unstructured grid, ASCII, the classic CELLS layout (up to 4.2)
//                 and 5.x's OFFSETS/CONNECTIVITY; VTK_TETRA (10) and VTK_QUADRATIC_TETRA
//                 (24) cells, vertices, lines and triangles skipped
//
// Coordinates are taken as metres. A 10-node element's mid-edge nodes are matched to its
// edges by where they are (each must lie nearest the middle of a different edge), so the
// writers' differing node orders all read the same. Every error is a hapto::InputError at
// the file's line and column, naming the field: a binary file, a count that does not match,
// an index out of range, an unknown node id, a cell type hapto does not read (a
// hexahedron), and, through TetMesh, inverted or zero-volume elements and unreferenced or
// non-finite nodes. Files are read through core's bounded open (a FIFO or /dev/zero is
// refused before it is read).
#pragma once

#include <string>

#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine {

// the largest volume-mesh file read [bytes]
inline constexpr std::uintmax_t kMaxVolumeMeshFileBytes = std::uintmax_t{1} << 30;

// true when the path's extension is one of the formats above
bool is_volume_mesh_file(const std::string& path);

// the mesh in the file; hapto::InputError, located, when it is not a good one
TetMesh read_volume_mesh(const std::string& path);

}  // namespace hapto::engine
