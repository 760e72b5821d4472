// mesh_import_write.cpp: binary STL, binary PLY, OBJ and GLB writers.
//
// each file is built in memory and written in one call; the writers make the test and
// benchmark inputs, and assimp reads them back in the tests as an independent check.
#include <charconv>
#include <cstring>
#include <fstream>

#include <Eigen/Geometry>

#include "hapto/core/errors.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace hapto::engine {

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v & 0xFF), static_cast<char>((v >> 8) & 0xFF),
                     static_cast<char>((v >> 16) & 0xFF), static_cast<char>((v >> 24) & 0xFF)};
  out.append(b, 4);
}

void put_f32(std::string& out, float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, 4);
  put_u32(out, u);
}

// shortest text that reads back to the same float, or an integer
template <class T>
void put_number(std::string& out, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw InputError(path, 0, 0, "", "cannot write the mesh file");
}

}  // namespace

void write_stl_binary(const std::string& path, const TriangleMesh& mesh) {
  std::string out = "binary STL written by hapto";  // must not start with "solid"
  out.resize(80, ' ');
  out.reserve(84 + 50 * mesh.triangles.size());
  put_u32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d n = mesh.face_normal(t);
    for (int k = 0; k < 3; ++k) put_f32(out, static_cast<float>(n[k]));
    for (const std::uint32_t v : mesh.triangles[t]) {
      for (int k = 0; k < 3; ++k) put_f32(out, mesh.vertices[v][k]);
    }
    out.append(2, '\0');
  }
  write_file(path, out);
}

void write_ply_binary(const std::string& path, const TriangleMesh& mesh) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by hapto\nelement vertex " +
      std::to_string(mesh.vertices.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(mesh.triangles.size()) +
      "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + 12 * mesh.vertices.size() + 13 * mesh.triangles.size());
  for (const Eigen::Vector3f& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) put_f32(out, v[k]);
  }
  for (const auto& t : mesh.triangles) {
    out.push_back(3);
    for (const std::uint32_t v : t) put_u32(out, v);
  }
  write_file(path, out);
}

void write_obj(const std::string& path, const TriangleMesh& mesh) {
  std::string out = "# written by hapto\n";
  out.reserve(40 * mesh.vertices.size() + 24 * mesh.triangles.size());
  for (const Eigen::Vector3f& v : mesh.vertices) {
    out += "v";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      put_number(out, v[k]);
    }
    out += '\n';
  }
  for (const auto& t : mesh.triangles) {
    out += "f";
    for (const std::uint32_t v : t) {
      out += ' ';
      put_number(out, v + 1);  // 1-based
    }
    out += '\n';
  }
  write_file(path, out);
}

void write_glb(const std::string& path, const TriangleMesh& mesh) {
  // glTF 2.0 binary: a JSON chunk describing one indexed triangle primitive, then a BIN
  // chunk with the float positions and the uint32 indices
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  if (!mesh.vertices.empty()) lo = hi = mesh.vertices[0];
  for (const Eigen::Vector3f& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const std::size_t vbytes = 12 * mesh.vertices.size(), ibytes = 12 * mesh.triangles.size();
  auto vec = [](const Eigen::Vector3f& v) {
    std::string s = "[";
    for (int k = 0; k < 3; ++k) {
      if (k > 0) s += ',';
      put_number(s, v[k]);
    }
    return s + "]";
  };
  std::string json =
      R"({"asset":{"version":"2.0","generator":"hapto"},"scene":0,"scenes":[{"nodes":[0]}],)"
      R"("nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},)"
      R"("indices":1,"mode":4}]}],"buffers":[{"byteLength":)" +
      std::to_string(vbytes + ibytes) + R"(}],"bufferViews":[{"buffer":0,"byteOffset":0,)" +
      R"("byteLength":)" + std::to_string(vbytes) + R"(,"target":34962},{"buffer":0,)" +
      R"("byteOffset":)" + std::to_string(vbytes) + R"(,"byteLength":)" + std::to_string(ibytes) +
      R"(,"target":34963}],"accessors":[{"bufferView":0,"componentType":5126,"count":)" +
      std::to_string(mesh.vertices.size()) + R"(,"type":"VEC3","min":)" + vec(lo) + R"(,"max":)" +
      vec(hi) + R"(},{"bufferView":1,"componentType":5125,"count":)" +
      std::to_string(3 * mesh.triangles.size()) + R"(,"type":"SCALAR"}]})";
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const std::size_t bin = (vbytes + ibytes + 3) / 4 * 4;
  std::string out;
  out.reserve(12 + 8 + json.size() + 8 + bin);
  put_u32(out, 0x46546C67);  // "glTF"
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin));
  put_u32(out, static_cast<std::uint32_t>(json.size()));
  put_u32(out, 0x4E4F534A);  // "JSON"
  out += json;
  put_u32(out, static_cast<std::uint32_t>(bin));
  put_u32(out, 0x004E4942);  // "BIN"
  for (const Eigen::Vector3f& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) put_f32(out, v[k]);
  }
  for (const auto& t : mesh.triangles) {
    for (const std::uint32_t v : t) put_u32(out, v);
  }
  out.resize(12 + 8 + json.size() + 8 + bin, '\0');
  write_file(path, out);
}

}  // namespace hapto::engine
