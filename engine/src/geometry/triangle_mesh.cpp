// triangle_mesh.cpp: mesh helpers and generated shapes.
#include "hapto/engine/geometry/triangle_mesh.hpp"

#include <cmath>
#include <map>
#include <utility>

#include <Eigen/Geometry>

namespace hapto::engine {

double TriangleMesh::scale() const {
  if (vertices.empty()) return 0.0;
  Eigen::Vector3f lo = vertices[0], hi = vertices[0];
  for (const Eigen::Vector3f& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return static_cast<double>((hi - lo).norm());
}

Eigen::Vector3d TriangleMesh::face_normal(std::uint32_t t) const {
  const auto& tri = triangles[t];
  const Eigen::Vector3d a = vertices[tri[0]].cast<double>();
  const Eigen::Vector3d b = vertices[tri[1]].cast<double>();
  const Eigen::Vector3d c = vertices[tri[2]].cast<double>();
  return (b - a).cross(c - a).normalized();
}

void compute_vertex_normals(TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> acc(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d n = (mesh.vertices[tri[1]].cast<double>() - a)
                                  .cross(mesh.vertices[tri[2]].cast<double>() - a);  // 2 x area
    for (std::uint32_t v : tri) acc[v] += n;
  }
  mesh.vertex_normals.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < acc.size(); ++i) {
    mesh.vertex_normals[i] = acc[i].normalized().cast<float>();
  }
}

TriangleMesh make_icosphere(double radius, int levels, const Eigen::Vector3d& centre) {
  // the icosahedron
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  // subdivide: each edge's midpoint once, pushed onto the sphere
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const auto id = static_cast<std::uint32_t>(v.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const std::uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                          c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
  TriangleMesh m;
  m.vertices.reserve(v.size());
  m.vertex_normals.reserve(v.size());
  for (const auto& p : v) {
    m.vertices.push_back((centre + radius * p).cast<float>());
    m.vertex_normals.push_back(p.cast<float>());
  }
  m.triangles = std::move(f);
  return m;
}

TriangleMesh make_box(const Eigen::Vector3d& h, const Eigen::Vector3d& c) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    m.vertices.push_back((c + s.cwiseProduct(h)).cast<float>());
  }
  // two triangles per face, counter-clockwise from outside
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  compute_vertex_normals(m);
  return m;
}

TriangleMesh make_plate(double half_size, double z0, int n) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back(static_cast<float>(-half_size + 2 * half_size * i / n),
                              static_cast<float>(-half_size + 2 * half_size * j / n),
                              static_cast<float>(z0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (n + 1) + i);
      const auto b = a + 1, c = a + static_cast<std::uint32_t>(n + 1), d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  compute_vertex_normals(m);
  return m;
}

}  // namespace hapto::engine
