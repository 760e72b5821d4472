// volume_mesh_gmsh.cpp: gmsh's .msh, ASCII, formats 2.x and 4.x.
//
//   $MeshFormat  version file-type(0: ASCII) data-size  $EndMeshFormat
//   2.x  $Nodes n, then "id x y z" per node; $Elements n, then
//        "id type ntags tag... node..." per element
//   4.x  $Nodes blocks nodes min max, then per block "dim tag parametric n" (4.1) or
//        "tag dim parametric n" (4.0), the n ids then the n coordinates (4.1) or n lines
//        "id x y z" (4.0); $Elements blocks elements min max, then per block
//        "dim tag type n" (4.1) or "tag dim type n" (4.0) and n lines "id node..."
// Other sections ($Entities, $PhysicalNames, ...) are skipped. Tetrahedra are types 4 and
// 11; points (15), lines (1, 8), triangles (2, 9) are boundary elements and skipped; any
// other element type is refused.
#include <unordered_map>

#include "hapto/core/input_files.hpp"
#include "hapto/engine/soft/volume_mesh_file.hpp"
#include "volume_mesh_text.hpp"

namespace hapto::engine::volume_mesh {

namespace {

struct GmshFile {
  explicit GmshFile(TextCursor& cursor) : in(cursor) {}
  TextCursor& in;
  int major = 0;     // 2 or 4
  bool v40 = false;  // 4.0's block layout
  RawMesh raw;
  std::unordered_map<long long, std::uint32_t> index_of;  // node id -> index
};

int nodes_of_type(long long type) {
  switch (type) {
    case 4:
      return 4;  // tetrahedron
    case 11:
      return 10;  // 10-node tetrahedron
    case 15:
      return -1;  // point
    case 1:
      return -2;  // line
    case 8:
      return -3;  // 3-node line
    case 2:
      return -3;  // triangle
    case 9:
      return -6;  // 6-node triangle
    default:
      return 0;  // not read
  }
}

void read_format(GmshFile& g) {
  const Token version = g.in.next("$MeshFormat version");
  const double v = g.in.real(version, "$MeshFormat version");
  g.major = v >= 2.0 && v < 3.0 ? 2 : v >= 4.0 && v < 5.0 ? 4 : 0;
  if (g.major == 0) {
    g.in.fail(version, "$MeshFormat version",
              "format " + std::string(version.text) + " is not read (2.x and 4.x are)");
  }
  g.v40 = g.major == 4 && v < 4.05;
  const Token type = g.in.next("$MeshFormat file-type");
  if (g.in.integer(type, "$MeshFormat file-type") != 0) {
    g.in.fail(type, "$MeshFormat file-type",
              "a binary .msh is not read: save it as ASCII (gmsh: Mesh.Binary = 0)");
  }
  g.in.integer("$MeshFormat data-size");
  g.in.expect("$EndMeshFormat", "$MeshFormat");
}

void add_node(GmshFile& g, const Token& id_token, long long id, const Eigen::Vector3d& p) {
  if (!g.index_of.emplace(id, static_cast<std::uint32_t>(g.raw.nodes.size())).second) {
    g.in.fail(id_token, "$Nodes", "node " + std::to_string(id) + " is given twice");
  }
  g.raw.nodes.push_back(p);
  g.raw.node_lines.push_back(id_token.line);
}

Eigen::Vector3d read_point(TextCursor& in) {
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) p[k] = in.real("$Nodes coordinate");
  return p;
}

void read_nodes_v2(GmshFile& g) {
  const long long n = g.in.integer("$Nodes count");
  for (long long k = 0; k < n; ++k) {
    const Token id = g.in.next("$Nodes id");
    const long long node = g.in.integer(id, "$Nodes id");
    add_node(g, id, node, read_point(g.in));
  }
}

void read_nodes_v4(GmshFile& g) {
  const long long blocks = g.in.integer("$Nodes blocks");
  g.in.integer("$Nodes count");
  if (!g.v40) {
    g.in.integer("$Nodes min tag");
    g.in.integer("$Nodes max tag");
  }
  for (long long b = 0; b < blocks; ++b) {
    g.in.integer("$Nodes entity");  // its dimension and tag (4.0: tag and dimension)
    g.in.integer("$Nodes entity");
    const Token param = g.in.next("$Nodes parametric");
    if (g.in.integer(param, "$Nodes parametric") != 0) {
      g.in.fail(param, "$Nodes parametric", "parametric nodes are not read");
    }
    const long long n = g.in.integer("$Nodes block size");
    if (g.v40) {
      for (long long k = 0; k < n; ++k) {
        const Token id = g.in.next("$Nodes id");
        add_node(g, id, g.in.integer(id, "$Nodes id"), read_point(g.in));
      }
      continue;
    }
    std::vector<std::pair<Token, long long>> ids;
    for (long long k = 0; k < n; ++k) {
      const Token id = g.in.next("$Nodes id");
      ids.emplace_back(id, g.in.integer(id, "$Nodes id"));
    }
    for (const auto& [token, id] : ids) add_node(g, token, id, read_point(g.in));
  }
}

// one element's node ids after its header, added when it is a tetrahedron
void read_element_nodes(GmshFile& g, const Token& where, long long type) {
  const int n = nodes_of_type(type);
  if (n == 0) {
    g.in.fail(where, "$Elements type",
              "element type " + std::to_string(type) +
                  " is not read (tetrahedra 4 and 11; points, lines, triangles skipped)");
  }
  std::vector<std::uint32_t> nodes;
  for (int k = 0; k < (n > 0 ? n : -n); ++k) {
    const Token id = g.in.next("$Elements node");
    const long long node = g.in.integer(id, "$Elements node");
    const auto it = g.index_of.find(node);
    if (it == g.index_of.end()) {
      g.in.fail(id, "$Elements node", "node " + std::to_string(node) + " is not in $Nodes");
    }
    nodes.push_back(it->second);
  }
  if (n > 0) add_element(g.in, where, g.raw, nodes);
}

void read_elements_v2(GmshFile& g) {
  const long long n = g.in.integer("$Elements count");
  for (long long k = 0; k < n; ++k) {
    const Token id = g.in.next("$Elements id");
    g.in.integer(id, "$Elements id");
    const long long type = g.in.integer("$Elements type");
    const long long tags = g.in.integer("$Elements tags");
    if (tags < 0 || tags > 64) g.in.fail_here("$Elements tags", "not a tag count");
    for (long long t = 0; t < tags; ++t) g.in.integer("$Elements tag");
    read_element_nodes(g, id, type);
  }
}

void read_elements_v4(GmshFile& g) {
  const long long blocks = g.in.integer("$Elements blocks");
  g.in.integer("$Elements count");
  if (!g.v40) {
    g.in.integer("$Elements min tag");
    g.in.integer("$Elements max tag");
  }
  for (long long b = 0; b < blocks; ++b) {
    g.in.integer("$Elements entity");  // its dimension and tag (4.0: tag and dimension)
    g.in.integer("$Elements entity");
    const long long type = g.in.integer("$Elements type");
    const long long n = g.in.integer("$Elements block size");
    for (long long k = 0; k < n; ++k) {
      const Token id = g.in.next("$Elements id");
      g.in.integer(id, "$Elements id");
      read_element_nodes(g, id, type);
    }
  }
}

// past a section hapto does not read, to its $End line
void skip_section(TextCursor& in, const Token& start) {
  const std::string end = "$End" + std::string(start.text.substr(1));
  for (Token t = in.next(); t.text != end; t = in.next()) {
    if (t.text.empty()) in.fail(start, std::string(start.text), "has no " + end);
  }
}

}  // namespace

TetMesh read_gmsh(const std::string& path) {
  TextCursor in(path, read_input_file(path, kMaxVolumeMeshFileBytes, "volume mesh file"));
  GmshFile g(in);
  bool nodes = false;
  for (Token t = in.next(); !t.text.empty(); t = in.next()) {
    if (t.text == "$MeshFormat") {
      read_format(g);
    } else if (t.text.front() == '$' && g.major == 0) {
      in.fail(t, "$MeshFormat", "the file does not start with $MeshFormat");
    } else if (t.text == "$Nodes") {
      g.major == 2 ? read_nodes_v2(g) : read_nodes_v4(g);
      in.expect("$EndNodes", "$Nodes");
      nodes = true;
    } else if (t.text == "$Elements") {
      if (!nodes) in.fail(t, "$Elements", "comes before $Nodes");
      g.major == 2 ? read_elements_v2(g) : read_elements_v4(g);
      in.expect("$EndElements", "$Elements");
    } else if (t.text.front() == '$') {
      skip_section(in, t);
    } else {
      in.fail(t, "section", "'" + std::string(t.text) + "' outside any section");
    }
  }
  if (g.major == 0) throw InputError(path, 0, 0, "$MeshFormat", "not a gmsh .msh file");
  return finish(in, std::move(g.raw));
}

}  // namespace hapto::engine::volume_mesh
