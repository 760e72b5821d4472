// volume_mesh_text.hpp: the pieces the volume-mesh readers share (internal).
//
// A cursor over a whole text file that hands out whitespace-separated tokens with their
// line and column, numbers parsed in full (no trailing characters, finite), and every
// error located; and the mesh the readers build before it becomes a TetMesh.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine::volume_mesh {

struct Token {
  std::string_view text;  // empty at the end of the file
  int line = 0, column = 0;
};

class TextCursor {
 public:
  TextCursor(std::string file, std::string text);

  // the next token; skips '#' comments to the end of their line when comments are on
  Token next();
  // the next token, which must exist (field names what was expected)
  Token next(const char* field);
  // the next token on the current line only (empty text when the line has no more)
  Token next_on_line();
  // past the end of the current line (a title line, a line of free text)
  void skip_line();
  bool at_end();

  long long integer(const char* field);
  long long integer(const Token& t, const char* field) const;
  double real(const char* field);
  double real(const Token& t, const char* field) const;
  // the next token must be exactly `word`
  void expect(std::string_view word, const char* field);

  [[noreturn]] void fail(const Token& t, const std::string& field, const std::string& what) const;
  [[noreturn]] void fail_here(const std::string& field, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  void set_comments(bool on) noexcept { comments_ = on; }

 private:
  void skip_blanks(bool across_lines);

  std::string file_, text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
  bool comments_ = false;
};

// what a reader found, before it is checked as a TetMesh
struct RawMesh {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<int> node_lines;
  std::vector<std::uint32_t> connectivity;  // nodes_per_element indices per element
  std::vector<int> element_lines;
  int nodes_per_element = 0;  // 4 or 10; 0 before the first element
};

// adds one element (4 or 10 indices into raw.nodes), refusing a mix of 4- and 10-node
// elements at its line
void add_element(TextCursor& in, const Token& where, RawMesh& raw,
                 const std::vector<std::uint32_t>& nodes);

// the TetMesh: 10-node elements' mid-edge nodes put in TetMesh's order by where they lie
TetMesh finish(const TextCursor& in, RawMesh raw);

// the format readers (volume_mesh_gmsh.cpp, _tetgen.cpp, _vtk.cpp)
TetMesh read_gmsh(const std::string& path);
TetMesh read_tetgen(const std::string& path);
TetMesh read_vtk(const std::string& path);

}  // namespace hapto::engine::volume_mesh
