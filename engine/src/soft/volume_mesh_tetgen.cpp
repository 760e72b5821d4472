// volume_mesh_tetgen.cpp: TetGen's .node and .ele pair.
//
//   .node  "points 3 attributes markers", then per point "id x y z [attributes] [marker]"
//   .ele   "tetrahedra nodes-per-tet(4|10) region-attribute(0|1)", then per tetrahedron
//          "id node... [attribute]"
// '#' starts a comment. Node ids count from the first id in the .node file (0 or 1).
#include <filesystem>
#include <unordered_map>

#include "hapto/core/input_files.hpp"
#include "hapto/engine/soft/volume_mesh_file.hpp"
#include "volume_mesh_text.hpp"

namespace hapto::engine::volume_mesh {

namespace {

TextCursor open_text(const std::string& path) {
  TextCursor in(path, read_input_file(path, kMaxVolumeMeshFileBytes, "volume mesh file"));
  in.set_comments(true);
  return in;
}

// a header count that is at least `least` and no more than `most`
long long count(TextCursor& in, const char* field, long long least, long long most) {
  const Token t = in.next(field);
  const long long v = in.integer(t, field);
  if (v < least || v > most) {
    in.fail(
        t, field,
        std::to_string(v) + " is outside " + std::to_string(least) + " .. " + std::to_string(most));
  }
  return v;
}

// reads the .node file into raw; returns id -> index
std::unordered_map<long long, std::uint32_t> read_nodes(const std::string& path, RawMesh& raw) {
  TextCursor in = open_text(path);
  const long long n = count(in, "points", 1, 1LL << 31);
  count(in, "dimension", 3, 3);
  const long long attributes = count(in, "attributes", 0, 1024);
  const long long markers = count(in, "boundary markers", 0, 1);
  std::unordered_map<long long, std::uint32_t> index_of;
  for (long long k = 0; k < n; ++k) {
    const Token id = in.next("point id");
    const long long node = in.integer(id, "point id");
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c) p[c] = in.real("point coordinate");
    for (long long a = 0; a < attributes + markers; ++a) in.real("point attribute");
    if (!index_of.emplace(node, static_cast<std::uint32_t>(raw.nodes.size())).second) {
      in.fail(id, "point id", "point " + std::to_string(node) + " is given twice");
    }
    raw.nodes.push_back(p);
    raw.node_lines.push_back(id.line);
  }
  return index_of;
}

}  // namespace

TetMesh read_tetgen(const std::string& path) {
  const std::filesystem::path stem = std::filesystem::path(path).replace_extension();
  const std::string node_path = stem.string() + ".node", ele_path = stem.string() + ".ele";
  RawMesh raw;
  const auto index_of = read_nodes(node_path, raw);

  TextCursor in = open_text(ele_path);
  const long long n = count(in, "tetrahedra", 1, 1LL << 31);
  const Token per = in.next("nodes per tetrahedron");
  const long long nodes_per = in.integer(per, "nodes per tetrahedron");
  if (nodes_per != 4 && nodes_per != 10) {
    in.fail(per, "nodes per tetrahedron", std::to_string(nodes_per) + " (4 or 10 are read)");
  }
  const long long attribute = count(in, "region attribute", 0, 1);
  std::vector<std::uint32_t> nodes(static_cast<std::size_t>(nodes_per));
  for (long long k = 0; k < n; ++k) {
    const Token id = in.next("tetrahedron id");
    in.integer(id, "tetrahedron id");
    for (auto& v : nodes) {
      const Token t = in.next("tetrahedron node");
      const long long node = in.integer(t, "tetrahedron node");
      const auto it = index_of.find(node);
      if (it == index_of.end()) {
        in.fail(t, "tetrahedron node", "point " + std::to_string(node) + " is not in " + node_path);
      }
      v = it->second;
    }
    if (attribute) in.real("region attribute");
    add_element(in, id, raw, nodes);
  }
  // a point no tetrahedron uses is refused here, at its line of the .node file (the mesh's
  // own checks would name the .ele file); every coordinate is finite already
  std::vector<bool> used(raw.nodes.size(), false);
  for (const std::uint32_t v : raw.connectivity) used[v] = true;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) {
      throw InputError(node_path, raw.node_lines[i], 1, "point",
                       "point on this line is used by no tetrahedron in " + ele_path);
    }
  }
  raw.node_lines.clear();
  return finish(in, std::move(raw));
}

}  // namespace hapto::engine::volume_mesh
