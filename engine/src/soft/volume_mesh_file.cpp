// volume_mesh_file.cpp: choosing the reader by extension, and the checks every reader's
// mesh goes through on its way to a TetMesh.
#include "hapto/engine/soft/volume_mesh_file.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <limits>

#include "volume_mesh_text.hpp"

namespace hapto::engine {

namespace {

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

bool is_volume_mesh_file(const std::string& path) {
  const std::string ext = extension_of(path);
  return ext == ".msh" || ext == ".node" || ext == ".ele" || ext == ".vtk";
}

TetMesh read_volume_mesh(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".msh") return volume_mesh::read_gmsh(path);
  if (ext == ".node" || ext == ".ele") return volume_mesh::read_tetgen(path);
  if (ext == ".vtk") return volume_mesh::read_vtk(path);
  throw InputError(path, 0, 0, "volume_mesh",
                   "not a volume-mesh file hapto reads (.msh, .node/.ele, .vtk)");
}

namespace volume_mesh {

void add_element(TextCursor& in, const Token& where, RawMesh& raw,
                 const std::vector<std::uint32_t>& nodes) {
  const int n = static_cast<int>(nodes.size());
  if (raw.nodes_per_element == 0) raw.nodes_per_element = n;
  if (n != raw.nodes_per_element) {
    in.fail(where, "element",
            "a " + std::to_string(n) + "-node tetrahedron among " +
                std::to_string(raw.nodes_per_element) + "-node ones (one kind per mesh)");
  }
  raw.connectivity.insert(raw.connectivity.end(), nodes.begin(), nodes.end());
  raw.element_lines.push_back(where.line);
}

namespace {

// puts the six mid-edge nodes of a 10-node element in TetMesh's edge order: each must
// lie nearest the middle of a different edge of the element's corners
void order_mid_edge_nodes(const TextCursor& in, const RawMesh& raw, std::size_t e,
                          std::uint32_t* element) {
  std::array<std::uint32_t, 6> mid{};
  std::array<bool, 6> taken{};
  for (int k = 4; k < 10; ++k) {
    const Eigen::Vector3d& p = raw.nodes[element[k]];
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int edge = 0; edge < 6; ++edge) {
      const auto [a, b] = kTet10Edges[static_cast<std::size_t>(edge)];
      const double d = (p - 0.5 * (raw.nodes[element[a]] + raw.nodes[element[b]])).norm();
      if (d < best_d) {
        best_d = d;
        best = edge;
      }
    }
    const auto slot = static_cast<std::size_t>(best);
    if (best < 0 || taken[slot]) {
      Token where;
      where.line = raw.element_lines[e];
      in.fail(where, "element " + std::to_string(e),
              "its mid-edge nodes do not lie one on each edge of its corners");
    }
    taken[slot] = true;
    mid[slot] = element[k];
  }
  std::copy(mid.begin(), mid.end(), element + 4);
}

}  // namespace

TetMesh finish(const TextCursor& in, RawMesh raw) {
  if (raw.element_lines.empty()) {
    throw InputError(in.file(), 0, 0, "elements", "no tetrahedra in the file");
  }
  if (raw.nodes_per_element == TetMesh::kQuadratic) {
    for (std::size_t e = 0; e < raw.element_lines.size(); ++e) {
      order_mid_edge_nodes(in, raw, e, raw.connectivity.data() + 10 * e);
    }
  }
  TetMeshSource source;
  source.name = in.file();
  source.element_lines = std::move(raw.element_lines);
  source.node_lines = std::move(raw.node_lines);
  return TetMesh(std::move(raw.nodes), std::move(raw.connectivity), raw.nodes_per_element, source);
}

}  // namespace volume_mesh

}  // namespace hapto::engine
