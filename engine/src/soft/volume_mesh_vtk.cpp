// volume_mesh_vtk.cpp: VTK's legacy format, an ASCII unstructured grid.
//
//   # vtk DataFile Version x.y
//   a title line
//   ASCII
//   DATASET UNSTRUCTURED_GRID
//   POINTS n type            then 3 n numbers
//   CELLS n size             up to 4.2: n lists "count index..."
//   CELLS offsets size       5.x: OFFSETS type (offsets numbers), CONNECTIVITY type (size)
//   CELL_TYPES n             then n types
// then data sections (POINT_DATA, CELL_DATA, FIELD, ...), which are not read. Tetrahedra
// are types 10 and 24; vertices (1), lines (3) and triangles (5, 22) are skipped; other
// cells are refused.
#include <string_view>

#include "hapto/core/input_files.hpp"
#include "hapto/engine/soft/volume_mesh_file.hpp"
#include "volume_mesh_text.hpp"

namespace hapto::engine::volume_mesh {

namespace {

struct Cell {
  Token where;
  std::vector<long long> nodes;
};

// "# vtk DataFile Version x.y", the title line, "ASCII", "DATASET UNSTRUCTURED_GRID";
// returns the major version
int read_header(TextCursor& in) {
  const Token hash = in.next("header");
  const Token vtk = in.next("header");
  if (hash.text != "#" || vtk.text != "vtk") {
    in.fail(hash, "header", "not a VTK legacy file (it starts '# vtk DataFile Version')");
  }
  in.expect("DataFile", "header");
  in.expect("Version", "header");
  const Token version = in.next("version");
  const double v = in.real(version, "version");
  if (!(v >= 1.0 && v < 10.0)) in.fail(version, "version", "not a VTK legacy version");
  const int major = static_cast<int>(v);
  in.skip_line();  // the rest of the version line
  in.skip_line();  // the title: a line of free text, maybe empty
  const Token format = in.next("format");
  if (format.text == "BINARY") {
    in.fail(format, "format", "a binary VTK file is not read: save it as ASCII");
  }
  if (format.text != "ASCII") in.fail(format, "format", "expected ASCII or BINARY");
  in.expect("DATASET", "DATASET");
  const Token kind = in.next("DATASET");
  if (kind.text != "UNSTRUCTURED_GRID") {
    in.fail(kind, "DATASET", "'" + std::string(kind.text) + "' (UNSTRUCTURED_GRID is read)");
  }
  return major;
}

void read_points(TextCursor& in, RawMesh& raw) {
  const long long n = in.integer("POINTS count");
  in.next("POINTS type");
  for (long long k = 0; k < n; ++k) {
    Eigen::Vector3d p;
    Token first;
    for (int c = 0; c < 3; ++c) {
      const Token t = in.next("POINTS coordinate");
      if (c == 0) first = t;
      p[c] = in.real(t, "POINTS coordinate");
    }
    raw.nodes.push_back(p);
    raw.node_lines.push_back(first.line);
  }
}

// up to 4.2: n lists "count index..."
std::vector<Cell> read_cells_classic(TextCursor& in, long long n) {
  in.integer("CELLS size");
  std::vector<Cell> cells;
  for (long long k = 0; k < n; ++k) {
    Cell c;
    c.where = in.next("CELLS count");
    const long long count = in.integer(c.where, "CELLS count");
    if (count < 1 || count > 64) in.fail(c.where, "CELLS count", "not a cell's node count");
    for (long long i = 0; i < count; ++i) c.nodes.push_back(in.integer("CELLS index"));
    cells.push_back(std::move(c));
  }
  return cells;
}

// 5.x: OFFSETS (n numbers, the first 0, the last the connectivity's size) and CONNECTIVITY
std::vector<Cell> read_cells_offsets(TextCursor& in, long long n_offsets) {
  const long long size = in.integer("CELLS size");
  in.expect("OFFSETS", "OFFSETS");
  in.next("OFFSETS type");
  std::vector<std::pair<Token, long long>> offsets;
  for (long long k = 0; k < n_offsets; ++k) {
    const Token t = in.next("OFFSETS");
    const long long v = in.integer(t, "OFFSETS");
    if (v < (offsets.empty() ? 0 : offsets.back().second) || v > size) {
      in.fail(t, "OFFSETS", "offsets must grow from 0 to the connectivity's size");
    }
    offsets.emplace_back(t, v);
  }
  in.expect("CONNECTIVITY", "CONNECTIVITY");
  in.next("CONNECTIVITY type");
  std::vector<Cell> cells;
  for (std::size_t k = 0; k + 1 < offsets.size(); ++k) {
    Cell c;
    for (long long i = offsets[k].second; i < offsets[k + 1].second; ++i) {
      const Token t = in.next("CONNECTIVITY");
      if (i == offsets[k].second) c.where = t;
      c.nodes.push_back(in.integer(t, "CONNECTIVITY"));
    }
    if (c.nodes.empty()) in.fail(offsets[k].first, "OFFSETS", "a cell with no nodes");
    cells.push_back(std::move(c));
  }
  return cells;
}

// the cells that are tetrahedra, into raw
void add_tetrahedra(TextCursor& in, const std::vector<Cell>& cells, RawMesh& raw) {
  in.expect("CELL_TYPES", "CELL_TYPES");
  const Token n = in.next("CELL_TYPES count");
  if (in.integer(n, "CELL_TYPES count") != static_cast<long long>(cells.size())) {
    in.fail(n, "CELL_TYPES count", "differs from the number of cells");
  }
  std::vector<std::uint32_t> nodes;
  for (const Cell& c : cells) {
    const Token t = in.next("CELL_TYPES");
    const long long type = in.integer(t, "CELL_TYPES");
    const std::size_t want = type == 10 ? 4 : type == 24 ? 10 : 0;
    if (want == 0 && type != 1 && type != 3 && type != 5 && type != 22) {
      in.fail(t, "CELL_TYPES",
              "cell type " + std::to_string(type) +
                  " is not read (tetrahedra 10 and 24; vertices, lines, triangles skipped)");
    }
    if (want == 0) continue;
    if (c.nodes.size() != want) {
      in.fail(c.where, "CELLS",
              "a type " + std::to_string(type) + " cell has " + std::to_string(want) +
                  " nodes, this one " + std::to_string(c.nodes.size()));
    }
    nodes.clear();
    for (const long long v : c.nodes) {
      if (v < 0 || v >= static_cast<long long>(raw.nodes.size())) {
        in.fail(c.where, "CELLS",
                "point index " + std::to_string(v) + " is out of range (" +
                    std::to_string(raw.nodes.size()) + " points)");
      }
      nodes.push_back(static_cast<std::uint32_t>(v));
    }
    add_element(in, c.where, raw, nodes);
  }
}

}  // namespace

TetMesh read_vtk(const std::string& path) {
  TextCursor in(path, read_input_file(path, kMaxVolumeMeshFileBytes, "volume mesh file"));
  const int major = read_header(in);
  RawMesh raw;
  in.expect("POINTS", "POINTS");
  read_points(in, raw);
  in.expect("CELLS", "CELLS");
  const long long n = in.integer("CELLS count");
  const std::vector<Cell> cells =
      major >= 5 ? read_cells_offsets(in, n) : read_cells_classic(in, n);
  add_tetrahedra(in, cells, raw);
  return finish(in, std::move(raw));
}

}  // namespace hapto::engine::volume_mesh
