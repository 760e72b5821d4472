// mesh_import_ply.cpp: our PLY reader (ascii, binary little and big endian).
//
// the header is read line by line; every element's data is then read in header order.
// counts are checked against the bytes left before anything is allocated, so a header
// that declares more than the file holds is refused at once instead of exhausting memory.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "hapto/core/errors.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "mesh_import_internal.hpp"

namespace hapto::engine {

namespace {

enum class Type : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };
enum class Format { ascii, binary_le, binary_be };
enum class Role { skip, x, y, z, indices };

std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 8;
}

bool parse_type(const std::string& s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::i8},   {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16}, {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},   {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32}, {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
  for (const auto& [name, type] : names) {
    if (s == name) {
      t = type;
      return true;
    }
  }
  return false;
}

bool is_integer_type(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  Type type = Type::f32;
  bool is_list = false;
  Type count_type = Type::u8;
  Role role = Role::skip;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  int line = 0;
};

class PlyReader {
 public:
  PlyReader(const std::string& path, const std::string& data)
      : path_(path), p_(data.data()), end_(data.data() + data.size()) {}

  void read_header();
  TriangleMesh read_body(std::size_t* non_triangles);

 private:
  [[noreturn]] void fail(int line, const std::string& field, const std::string& what) const {
    throw InputError(path_, line, line > 0 ? 1 : 0, field, what);
  }
  std::string item_name(const Element& e, std::uint64_t i) const {
    return e.name + " " + std::to_string(i);
  }
  double value(Type t, const Element& e, std::uint64_t i);
  std::uint64_t count_value(Type t, const Element& e, std::uint64_t i);
  void check_room(const Element& e, std::uint64_t items, std::size_t bytes_each) const;

  const std::string& path_;
  const char* p_;
  const char* end_;
  Format format_ = Format::ascii;
  std::vector<Element> elements_;
};

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> w;
  for (std::string s; is >> s;) w.push_back(s);
  return w;
}

void PlyReader::read_header() {
  bool have_format = false;
  int line_no = 0;
  for (;;) {
    const char* nl =
        static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
    if (nl == nullptr) fail(line_no, "header", "no end_header line: the header is truncated");
    std::string line(p_, nl);
    p_ = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = split_words(line);
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") fail(1, "header", "not a PLY file: no 'ply' line");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3) fail(line_no, "format", "expected 'format TYPE 1.0'");
      if (w[1] == "ascii") {
        format_ = Format::ascii;
      } else if (w[1] == "binary_little_endian") {
        format_ = Format::binary_le;
      } else if (w[1] == "binary_big_endian") {
        format_ = Format::binary_be;
      } else {
        fail(line_no, "format",
             "'" + w[1] + "' is not ascii, binary_little_endian or binary_big_endian");
      }
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) fail(line_no, "element", "expected 'element NAME COUNT'");
      Element e;
      e.name = w[1];
      e.line = line_no;
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size()) {
        fail(line_no, e.name, "the count '" + w[2] + "' is not a non-negative integer");
      }
      elements_.push_back(e);
    } else if (w[0] == "property") {
      if (elements_.empty()) fail(line_no, "property", "a property before any element");
      Property pr;
      const bool list = w.size() >= 2 && w[1] == "list";
      if ((list && w.size() != 5) || (!list && w.size() != 3)) {
        fail(line_no, "property",
             "expected 'property TYPE NAME' or 'property list COUNT TYPE NAME'");
      }
      pr.is_list = list;
      pr.name = w.back();
      const std::string& type = list ? w[3] : w[1];
      if (!parse_type(type, pr.type)) fail(line_no, pr.name, "unknown type '" + type + "'");
      if (list && (!parse_type(w[2], pr.count_type) || !is_integer_type(pr.count_type))) {
        fail(line_no, pr.name, "a list's count type must be an integer type, not '" + w[2] + "'");
      }
      elements_.back().props.push_back(pr);
    }
    // other lines (some exporters write free text) are ignored like comments
  }
  if (!have_format) fail(0, "header", "no format line");
}

void PlyReader::check_room(const Element& e, std::uint64_t items, std::size_t bytes_each) const {
  const auto left = static_cast<std::uint64_t>(end_ - p_);
  if (bytes_each > 0 && items > (left + 1) / bytes_each) {
    fail(e.line, e.name,
         "the file declares " + std::to_string(items) + " values or items but only " +
             std::to_string(left) + " bytes of data follow: the file is truncated or corrupt");
  }
}

double PlyReader::value(Type t, const Element& e, std::uint64_t i) {
  if (format_ == Format::ascii) {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
    const char* start = p_;
    while (p_ < end_ && !(*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
    if (start == p_) fail(0, item_name(e, i), "the data ends early: the file is truncated");
    double v = 0.0;
    const auto r = std::from_chars(start, p_, v);
    if (r.ec != std::errc() || r.ptr != p_) {
      fail(0, item_name(e, i), "'" + std::string(start, p_) + "' is not a number");
    }
    return v;
  }
  const std::size_t n = size_of(t);
  if (static_cast<std::size_t>(end_ - p_) < n) {
    fail(0, item_name(e, i), "the data ends early: the file is truncated");
  }
  std::uint64_t u = 0;
  std::uint8_t b[8];
  std::memcpy(b, p_, n);
  p_ += n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t shift = format_ == Format::binary_le ? k : n - 1 - k;
    u |= static_cast<std::uint64_t>(b[k]) << (8 * shift);
  }
  switch (t) {
    case Type::i8:
      return static_cast<std::int8_t>(u);
    case Type::u8:
      return static_cast<double>(u);
    case Type::i16:
      return static_cast<std::int16_t>(u);
    case Type::u16:
      return static_cast<double>(u);
    case Type::i32:
      return static_cast<std::int32_t>(u);
    case Type::u32:
      return static_cast<double>(u);
    case Type::f32:
      return std::bit_cast<float>(static_cast<std::uint32_t>(u));
    case Type::f64:
      return std::bit_cast<double>(u);
  }
  return 0.0;
}

std::uint64_t PlyReader::count_value(Type t, const Element& e, std::uint64_t i) {
  const double v = value(t, e, i);
  if (!(v >= 0.0) || v != std::floor(v) || v > 4294967295.0) {
    fail(0, item_name(e, i), "a list count is not a non-negative integer");
  }
  return static_cast<std::uint64_t>(v);
}

TriangleMesh PlyReader::read_body(std::size_t* non_triangles) {
  TriangleMesh mesh;
  const Element* vertex = nullptr;
  bool have_faces = false;
  for (Element& e : elements_) {
    const bool is_face = e.name == "face", is_strip = e.name == "tristrips";
    if (e.name == "vertex") {
      if (vertex != nullptr) fail(e.line, e.name, "a second vertex element");
      vertex = &e;
      int found = 0;
      for (Property& pr : e.props) {
        const Role r = pr.name == "x"   ? Role::x
                       : pr.name == "y" ? Role::y
                       : pr.name == "z" ? Role::z
                                        : Role::skip;
        if (r != Role::skip && !pr.is_list) {
          pr.role = r;
          ++found;
        }
      }
      if (found != 3) fail(e.line, e.name, "the vertex element has no scalar x, y and z");
      if (e.count > std::numeric_limits<std::uint32_t>::max()) {
        fail(e.line, e.name, "more than 2^32 - 1 vertices");
      }
    } else if (is_face || is_strip) {
      have_faces = true;
      Property* list = nullptr;
      for (Property& pr : e.props) {
        if (pr.is_list && (pr.name == "vertex_indices" || pr.name == "vertex_index")) list = &pr;
      }
      if (list == nullptr) fail(e.line, e.name, "no vertex_indices list");
      if (!is_integer_type(list->type)) fail(e.line, e.name, "vertex_indices must be integers");
      list->role = Role::indices;
    }
  }
  if (vertex == nullptr) fail(0, "header", "no vertex element");
  if (!have_faces) fail(0, "header", "no face or tristrips element: a point cloud has no surface");
  const std::uint64_t nv = vertex->count;
  // items are read in header order; each element's size is checked against the bytes left
  std::vector<std::int64_t> idx;
  for (const Element& e : elements_) {
    if (e.props.empty()) continue;  // nothing to read, whatever the count
    std::size_t min_bytes = 0;
    for (const Property& pr : e.props) {
      min_bytes += format_ == Format::ascii ? 2 : size_of(pr.is_list ? pr.count_type : pr.type);
    }
    check_room(e, e.count, min_bytes);
    const bool is_vertex = &e == vertex, is_strip = e.name == "tristrips";
    if (is_vertex) mesh.vertices.reserve(e.count);
    if (e.name == "face") mesh.triangles.reserve(mesh.triangles.size() + e.count);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0.0, 0.0, 0.0};
      idx.clear();
      for (const Property& pr : e.props) {
        if (!pr.is_list) {
          const double v = value(pr.type, e, i);
          if (pr.role == Role::x) xyz[0] = v;
          if (pr.role == Role::y) xyz[1] = v;
          if (pr.role == Role::z) xyz[2] = v;
          continue;
        }
        const std::uint64_t n = count_value(pr.count_type, e, i);
        check_room(e, n, format_ == Format::ascii ? 2 : size_of(pr.type));
        for (std::uint64_t k = 0; k < n; ++k) {
          const double v = value(pr.type, e, i);
          if (pr.role != Role::indices) continue;
          if (v != std::floor(v)) fail(0, item_name(e, i), "a vertex index is not an integer");
          idx.push_back(static_cast<std::int64_t>(v));
        }
      }
      if (is_vertex) {
        mesh.vertices.emplace_back(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                                   static_cast<float>(xyz[2]));
        continue;
      }
      if (e.name != "face" && !is_strip) continue;
      for (const std::int64_t v : idx) {
        if ((v < 0 && !(is_strip && v == -1)) || v >= static_cast<std::int64_t>(nv)) {
          fail(0, item_name(e, i),
               "vertex index " + std::to_string(v) + " is out of range: the file has " +
                   std::to_string(nv) + " vertices");
        }
      }
      auto u = [](std::int64_t v) { return static_cast<std::uint32_t>(v); };
      if (!is_strip) {
        // a polygon, fanned from its first vertex
        if (idx.size() < 3 && non_triangles != nullptr) ++*non_triangles;
        for (std::size_t k = 2; k < idx.size(); ++k) {
          mesh.triangles.push_back({u(idx[0]), u(idx[k - 1]), u(idx[k])});
        }
        continue;
      }
      // a strip: every window of three makes a triangle, every other one flipped to keep
      // the winding; -1 starts a new strip
      std::size_t run = 0;
      for (std::size_t k = 0; k < idx.size(); ++k) {
        if (idx[k] < 0) {
          run = 0;
          continue;
        }
        if (++run < 3) continue;
        const std::uint32_t a = u(idx[k - 2]), b = u(idx[k - 1]), c = u(idx[k]);
        if (run % 2 == 1) {
          mesh.triangles.push_back({a, b, c});
        } else {
          mesh.triangles.push_back({b, a, c});
        }
      }
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh read_ply(const std::string& path, std::size_t* non_triangles) {
  const std::string data = detail::read_whole_file(path);
  PlyReader reader(path, data);
  reader.read_header();
  return reader.read_body(non_triangles);
}

}  // namespace hapto::engine
