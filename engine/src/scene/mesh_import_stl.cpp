// mesh_import_stl.cpp: our binary STL reader.
//
// binary STL is an 80-byte header, a little-endian triangle count and 50 bytes a
// triangle (normal, three vertices, attribute); it is read in one pass, three vertices a
// triangle, and welded by clean_mesh. ASCII STL goes to assimp.
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "hapto/core/errors.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "mesh_import_internal.hpp"

namespace hapto::engine {

namespace {

constexpr std::size_t kHeader = 84, kRecord = 50;

std::uint32_t load_u32(const char* p) {
  std::uint8_t b[4];
  std::memcpy(b, p, 4);
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

float load_f32(const char* p) { return std::bit_cast<float>(load_u32(p)); }

}  // namespace

bool is_binary_stl(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size < kHeader) return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  char head[kHeader];
  const bool read = std::fread(head, 1, kHeader, f) == kHeader;
  std::fclose(f);
  return read && size == kHeader + kRecord * static_cast<std::uintmax_t>(load_u32(head + 80));
}

TriangleMesh read_stl_binary(const std::string& path) {
  const std::string data = detail::read_whole_file(path);
  if (data.size() < kHeader) throw InputError(path, 0, 0, "", "too short for a binary STL file");
  const std::uint64_t n = load_u32(data.data() + 80);
  if (data.size() != kHeader + kRecord * n) {
    throw InputError(path, 0, 0, "",
                     "a binary STL file of " + std::to_string(n) + " triangles has " +
                         std::to_string(kHeader + kRecord * n) + " bytes, this one " +
                         std::to_string(data.size()) + ": truncated or not binary STL");
  }
  if (3 * n > 0xFFFFFFFFULL) {
    throw InputError(path, 0, 0, "", "more triangles than 32-bit vertex indices can number");
  }
  TriangleMesh mesh;
  mesh.vertices.resize(3 * n);
  mesh.triangles.resize(n);
  const char* p = data.data() + kHeader;
  for (std::uint64_t t = 0; t < n; ++t, p += kRecord) {
    for (std::size_t k = 0; k < 3; ++k) {
      const char* v = p + 12 + 12 * k;  // after the facet normal
      mesh.vertices[3 * t + k] = {load_f32(v), load_f32(v + 4), load_f32(v + 8)};
    }
    const auto i = static_cast<std::uint32_t>(3 * t);
    mesh.triangles[t] = {i, i + 1, i + 2};
  }
  return mesh;
}

}  // namespace hapto::engine
