// tet_lattice.hpp: volume meshes made here, and a detailed surface embedded in one.
//
//   make_grid_tets     a box on a tensor-product grid (graded spacing allowed), every cell
//                      cut into 6 tetrahedra around its main diagonal (Kuhn's split, which
//                      conforms across cells): the beam and the indentation block;
//   make_box_tets      the same on a uniform grid of at most resolution_m;
//   make_tet_lattice   the cells of a regular lattice at resolution_m that a closed surface
//                      covers (the cell's centre inside, or a surface vertex in the cell),
//                      the inside test by rays on the surface's MeshBvh; an open surface is
//                      refused. Every surface vertex lies in a kept cell, so the surface is
//                      embedded in the lattice with barycentric weights of one element each.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/triangle_mesh.hpp"
#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine {

// grid lines xs, ys, zs (each strictly increasing, >= 2 values); throws InputError otherwise
TetMesh make_grid_tets(const std::vector<double>& xs, const std::vector<double>& ys,
                       const std::vector<double>& zs, int nodes_per_element = TetMesh::kLinear,
                       const std::string& source = "grid");
// the box lo..hi, cells of at most resolution_m along each axis (at least one)
TetMesh make_box_tets(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution_m,
                      int nodes_per_element = TetMesh::kLinear);
// n + 1 grid lines from a to b, the spacing growing geometrically by `ratio` per cell
// (ratio 1 = uniform)
std::vector<double> graded_lines(double a, double b, int n, double ratio = 1.0);

// points held by one element each: p = sum_a N_a(l) x_a over the element's nodes
struct TetEmbedding {
  std::vector<std::uint32_t> element;
  std::vector<Eigen::Vector4d> barycentric;  // may be a little outside [0, 1] off the mesh
};

// each point in the element that holds it, or (outside the mesh) the nearest by barycentric
// distance; positions(embedding, x) gives them back on the nodes' positions x
TetEmbedding embed_points(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& points);
std::vector<Eigen::Vector3d> embedded_positions(const TetMesh& mesh, const TetEmbedding& embedding,
                                                const std::vector<Eigen::Vector3d>& x);

// throws InputError (at `source`, field "surface") unless every edge of the surface has
// exactly two triangles, wound opposite ways (vertices at the same place are one vertex)
void check_closed_surface(const TriangleMesh& surface, const std::string& source);

// true if p is inside the closed surface: at least 4 of 6 rays (along the axes, tilted a
// little off them so as not to run along edges of axis-aligned faces) leave it through the
// back of a face
bool inside_closed_surface(const MeshBvh& bvh, const Eigen::Vector3d& p) noexcept;

struct TetLatticeDef {
  double resolution_m = 0.01;  // the lattice's cell edge [m], > 0
  int nodes_per_element = TetMesh::kLinear;
  std::string source = "surface";     // the surface's file, for errors
  std::size_t max_cells = 2'000'000;  // a resolution that would make more is refused
};

struct TetLattice {
  TetMesh mesh;
  TetEmbedding surface;  // the surface's vertices, in mesh order
};

TetLattice make_tet_lattice(const TriangleMesh& surface, const TetLatticeDef& def);

}  // namespace hapto::engine
