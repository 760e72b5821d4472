// tet_mesh.hpp: a validated tetrahedral volume mesh, linear (4-node) or quadratic (10-node).
//
// Nodes in metres. Node order within an element (VTK's, as docs/soft.md draws it):
//   linear     0 1 2 3, with (x1-x0, x2-x0, x3-x0) right-handed (positive volume);
//   quadratic  the 4 corners, then the mid-edge nodes of the edges
//              (0,1) (1,2) (2,0) (0,3) (1,3) (2,3).
// (gmsh's tet10 swaps the last two; a reader permutes them.)
//
// A mesh is checked when made and refused with hapto::InputError naming the element or the
// node, and file:line when it came from a file (TetMeshSource): an index out of range, a
// non-finite node, a node no element uses, an inverted or zero-volume element (for a
// quadratic element also a Jacobian that is not positive at a corner or quadrature point).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hapto::engine {

// where a mesh came from, so its errors point there
struct TetMeshSource {
  std::string name;                // a file, or a description ("box lattice"); "" = "tet mesh"
  std::vector<int> element_lines;  // 1-based line of each element in the file; empty = none
  std::vector<int> node_lines;     // 1-based line of each node in the file; empty = none
};

class TetMesh {
 public:
  static constexpr int kLinear = 4;
  static constexpr int kQuadratic = 10;

  TetMesh() = default;
  // connectivity holds nodes_per_element (4 or 10) indices per element;
  // throws hapto::InputError on a bad mesh (see the top of this file)
  TetMesh(std::vector<Eigen::Vector3d> nodes, std::vector<std::uint32_t> connectivity,
          int nodes_per_element, const TetMeshSource& source = {});

  int nodes_per_element() const noexcept { return nodes_per_element_; }
  bool quadratic() const noexcept { return nodes_per_element_ == kQuadratic; }
  std::size_t node_count() const noexcept { return nodes_.size(); }
  std::size_t element_count() const noexcept {
    return nodes_per_element_ == 0 ? 0 : connectivity_.size() / nodes_per_element_;
  }
  const std::vector<Eigen::Vector3d>& nodes() const noexcept { return nodes_; }
  const std::vector<std::uint32_t>& connectivity() const noexcept { return connectivity_; }
  std::span<const std::uint32_t> element(std::size_t e) const noexcept {
    return {connectivity_.data() + e * nodes_per_element_,
            static_cast<std::size_t>(nodes_per_element_)};
  }
  // the volume of the element's corner tetrahedron [m^3] (exact for straight edges)
  double volume(std::size_t e) const noexcept;
  double total_volume() const noexcept;
  // the longest corner edge of any element [m]
  double max_edge() const noexcept;
  const std::string& source_name() const noexcept { return source_name_; }

  // the same mesh with quadratic elements: a node at the middle of every edge, shared by
  // the elements around it (a linear mesh only; a quadratic one is returned as it is)
  TetMesh to_quadratic() const;

 private:
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<std::uint32_t> connectivity_;
  int nodes_per_element_ = 0;
  std::string source_name_;
};

// the corner pairs of the quadratic element's mid-edge nodes 4..9
inline constexpr std::array<std::array<int, 2>, 6> kTet10Edges = {
    {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};

// the shape functions of an element at barycentric coordinates l (l0 + l1 + l2 + l3 = 1):
// 4 values for a linear element, 10 for a quadratic one; and their derivatives with respect
// to (l1, l2, l3) (l0 = 1 - l1 - l2 - l3), one row per node
void tet_shape(int nodes_per_element, const Eigen::Vector4d& l, double* n);
void tet_shape_gradient(int nodes_per_element, const Eigen::Vector4d& l, double (*dn)[3]);

// the barycentric coordinates of p in the tetrahedron (a, b, c, d); sum to 1
Eigen::Vector4d barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& d);

}  // namespace hapto::engine
