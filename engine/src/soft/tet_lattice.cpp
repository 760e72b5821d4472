// tet_lattice.cpp: grids of Kuhn-split cells, the lattice clipped to a closed surface, and
// barycentric embedding.
#include "hapto/engine/soft/tet_lattice.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

namespace {

// the 6 tetrahedra of a cell around its diagonal 0 -> 7; corners by bits (x = 1, y = 2, z = 4),
// each right-handed
constexpr std::array<std::array<int, 4>, 6> kKuhn = {
    {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}}};

void check_lines(const std::vector<double>& v, const char* axis, const std::string& source) {
  if (v.size() < 2)
    throw InputError(source, 0, 0, axis, "a grid needs at least 2 lines along each axis");
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    if (!std::isfinite(v[i]) || !std::isfinite(v[i + 1]) || !(v[i + 1] > v[i]))
      throw InputError(
          source, 0, 0, axis,
          "grid lines must be finite and strictly increasing (line " + std::to_string(i + 1) + ")");
}

// a lattice of cells (i, j, k) on the lines xs, ys, zs; cells[] says which are kept
TetMesh cells_to_tets(const std::vector<double>& xs, const std::vector<double>& ys,
                      const std::vector<double>& zs, const std::vector<bool>& keep,
                      int nodes_per_element, const std::string& source) {
  const std::size_t nx = xs.size() - 1, ny = ys.size() - 1, nz = zs.size() - 1;
  auto grid_node = [&](std::size_t i, std::size_t j, std::size_t k) {
    return (k * (ny + 1) + j) * (nx + 1) + i;
  };
  std::vector<std::uint32_t> node_of((nx + 1) * (ny + 1) * (nz + 1),
                                     std::numeric_limits<std::uint32_t>::max());
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::uint32_t> conn;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        if (!keep[(k * ny + j) * nx + i]) continue;
        std::uint32_t corner[8];
        for (int c = 0; c < 8; ++c) {
          const std::size_t ci = i + (c & 1), cj = j + ((c >> 1) & 1), ck = k + ((c >> 2) & 1);
          std::uint32_t& n = node_of[grid_node(ci, cj, ck)];
          if (n == std::numeric_limits<std::uint32_t>::max()) {
            n = static_cast<std::uint32_t>(nodes.size());
            nodes.emplace_back(xs[ci], ys[cj], zs[ck]);
          }
          corner[c] = n;
        }
        for (const auto& t : kKuhn)
          for (int a = 0; a < 4; ++a) conn.push_back(corner[t[a]]);
      }
  TetMesh linear(std::move(nodes), std::move(conn), TetMesh::kLinear, {source, {}, {}});
  return nodes_per_element == TetMesh::kQuadratic ? linear.to_quadratic() : linear;
}

void check_order(int nodes_per_element, const std::string& source) {
  if (nodes_per_element != TetMesh::kLinear && nodes_per_element != TetMesh::kQuadratic)
    throw InputError(source, 0, 0, "nodes_per_element",
                     std::to_string(nodes_per_element) + " nodes per element (4 or 10)");
}

}  // namespace

std::vector<double> graded_lines(double a, double b, int n, double ratio) {
  std::vector<double> out(static_cast<std::size_t>(n) + 1);
  double total = 0.0, w = 1.0;
  for (int i = 0; i < n; ++i, w *= ratio) total += w;
  double x = a;
  w = 1.0;
  for (int i = 0; i < n; ++i, w *= ratio) {
    out[static_cast<std::size_t>(i)] = x;
    x += (b - a) * w / total;
  }
  out.back() = b;
  return out;
}

TetMesh make_grid_tets(const std::vector<double>& xs, const std::vector<double>& ys,
                       const std::vector<double>& zs, int nodes_per_element,
                       const std::string& source) {
  check_order(nodes_per_element, source);
  check_lines(xs, "x", source);
  check_lines(ys, "y", source);
  check_lines(zs, "z", source);
  const std::vector<bool> keep((xs.size() - 1) * (ys.size() - 1) * (zs.size() - 1), true);
  return cells_to_tets(xs, ys, zs, keep, nodes_per_element, source);
}

TetMesh make_box_tets(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution_m,
                      int nodes_per_element) {
  const std::string source = "box";
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw InputError(source, 0, 0, "resolution_m", "must be a finite length > 0");
  if (!lo.allFinite() || !hi.allFinite() || !((hi - lo).minCoeff() > 0.0))
    throw InputError(source, 0, 0, "size", "the box must have a finite size > 0 along each axis");
  std::vector<double> lines[3];
  for (int a = 0; a < 3; ++a) {
    const int n = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / resolution_m - 1e-9)));
    lines[a] = graded_lines(lo[a], hi[a], n);
  }
  return make_grid_tets(lines[0], lines[1], lines[2], nodes_per_element, source);
}

TetEmbedding embed_points(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& points) {
  TetEmbedding out;
  out.element.resize(points.size());
  out.barycentric.resize(points.size());
  if (points.empty() || mesh.element_count() == 0) return out;
  // a uniform grid of buckets of about one element's size, holding the elements whose
  // corner box overlaps them
  const auto& x = mesh.nodes();
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cell = std::max(mesh.max_edge(), 1e-12);
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a)
    dims[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)));
  auto bucket_of = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3i b;
    for (int a = 0; a < 3; ++a)
      b[a] = std::clamp(static_cast<int>(std::floor((p[a] - lo[a]) / cell)), 0, dims[a] - 1);
    return b;
  };
  auto index = [&](const Eigen::Vector3i& b) {
    return (static_cast<std::size_t>(b[2]) * dims[1] + b[1]) * dims[0] + b[0];
  };
  std::vector<std::vector<std::uint32_t>> buckets(static_cast<std::size_t>(dims.prod()));
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto el = mesh.element(e);
    Eigen::Vector3d elo = x[el[0]], ehi = x[el[0]];
    for (int a = 1; a < 4; ++a) {
      elo = elo.cwiseMin(x[el[a]]);
      ehi = ehi.cwiseMax(x[el[a]]);
    }
    const Eigen::Vector3i b0 = bucket_of(elo), b1 = bucket_of(ehi);
    for (int k = b0[2]; k <= b1[2]; ++k)
      for (int j = b0[1]; j <= b1[1]; ++j)
        for (int i = b0[0]; i <= b1[0]; ++i)
          buckets[index({i, j, k})].push_back(static_cast<std::uint32_t>(e));
  }
  auto bary = [&](std::uint32_t e, const Eigen::Vector3d& p) {
    const auto el = mesh.element(e);
    return barycentric(p, x[el[0]], x[el[1]], x[el[2]], x[el[3]]);
  };
  for (std::size_t q = 0; q < points.size(); ++q) {
    const Eigen::Vector3d& p = points[q];
    double best = -std::numeric_limits<double>::infinity();
    std::uint32_t best_e = 0;
    Eigen::Vector4d best_l = Eigen::Vector4d::Zero();
    auto consider = [&](std::uint32_t e) {
      const Eigen::Vector4d l = bary(e, p);
      if (l.minCoeff() > best) {
        best = l.minCoeff();
        best_e = e;
        best_l = l;
      }
    };
    const Eigen::Vector3i b = bucket_of(p);
    for (int ring = 0; ring <= std::max({dims[0], dims[1], dims[2]}) && best < -1e-9; ++ring) {
      for (int k = b[2] - ring; k <= b[2] + ring; ++k)
        for (int j = b[1] - ring; j <= b[1] + ring; ++j)
          for (int i = b[0] - ring; i <= b[0] + ring; ++i) {
            if (std::max({std::abs(i - b[0]), std::abs(j - b[1]), std::abs(k - b[2])}) != ring)
              continue;  // this ring's shell only
            if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) continue;
            for (std::uint32_t e : buckets[index({i, j, k})]) consider(e);
          }
      if (ring >= 1 && best > -std::numeric_limits<double>::infinity()) break;
    }
    out.element[q] = best_e;
    out.barycentric[q] = best_l;
  }
  return out;
}

std::vector<Eigen::Vector3d> embedded_positions(const TetMesh& mesh, const TetEmbedding& embedding,
                                                const std::vector<Eigen::Vector3d>& x) {
  std::vector<Eigen::Vector3d> out(embedding.element.size());
  const int n = mesh.nodes_per_element();
  for (std::size_t q = 0; q < out.size(); ++q) {
    double shape[TetMesh::kQuadratic];
    tet_shape(n, embedding.barycentric[q], shape);
    const auto el = mesh.element(embedding.element[q]);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int a = 0; a < n; ++a) p += shape[a] * x[el[a]];
    out[q] = p;
  }
  return out;
}

void check_closed_surface(const TriangleMesh& surface, const std::string& source) {
  if (surface.triangles.empty()) throw InputError(source, 0, 0, "surface", "no triangles");
  // vertices at the same place are one (meshes split them at seams)
  std::map<std::array<float, 3>, std::uint32_t> welded;
  std::vector<std::uint32_t> id(surface.vertices.size());
  for (std::size_t v = 0; v < surface.vertices.size(); ++v) {
    const auto& p = surface.vertices[v];
    id[v] = welded.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(welded.size()))
                .first->second;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : surface.triangles)
    for (int a = 0; a < 3; ++a) {
      if (t[a] >= surface.vertices.size())
        throw InputError(source, 0, 0, "surface", "a triangle's vertex index is out of range");
      ++directed[{id[t[a]], id[t[(a + 1) % 3]]}];
    }
  for (const auto& [edge, count] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    const int opposite = back == directed.end() ? 0 : back->second;
    if (count != 1 || opposite != 1) {
      std::string what = "not a closed surface: the edge between welded vertices " +
                         std::to_string(edge.first) + " and " + std::to_string(edge.second) +
                         " has " + std::to_string(count + opposite) + " triangle(s)";
      if (count + opposite == 2) what += " wound the same way (inconsistent orientation)";
      throw InputError(source, 0, 0, "surface", what + "; a soft body needs a closed surface");
    }
  }
}

bool inside_closed_surface(const MeshBvh& bvh, const Eigen::Vector3d& p) noexcept {
  const double reach = 4.0 * std::max(bvh.mesh().scale(), 1e-9);
  int inside = 0;
  for (int axis = 0; axis < 6; ++axis) {
    // tilted: (1, 0.0123, 0.0371) and its permutations and reversals
    Eigen::Vector3d d;
    const int a = axis / 2;
    d[a] = 1.0;
    d[(a + 1) % 3] = 0.0123;
    d[(a + 2) % 3] = 0.0371;
    if (axis % 2 == 1) d = -d;
    d *= reach;
    const RayHit h = bvh.cast(p, p + d);
    if (h.hit && h.normal.dot(d) > 0.0) ++inside;
  }
  return inside >= 4;
}

TetLattice make_tet_lattice(const TriangleMesh& surface, const TetLatticeDef& def) {
  check_order(def.nodes_per_element, def.source);
  if (!(def.resolution_m > 0.0) || !std::isfinite(def.resolution_m))
    throw InputError(def.source, 0, 0, "resolution_m", "must be a finite length > 0");
  for (const auto& v : surface.vertices)
    if (!v.allFinite()) throw InputError(def.source, 0, 0, "surface", "a non-finite vertex");
  check_closed_surface(surface, def.source);
  const MeshBvh bvh(surface);
  Eigen::Vector3d lo = surface.vertices[0].cast<double>(), hi = lo;
  for (const auto& v : surface.vertices) {
    lo = lo.cwiseMin(v.cast<double>());
    hi = hi.cwiseMax(v.cast<double>());
  }
  const double h = def.resolution_m;
  std::vector<double> lines[3];
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    // a whole number of cells, centred on the surface's box, a little beyond it
    const int n = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / h + 1e-6)));
    cells *= n;
    const double start = 0.5 * (lo[a] + hi[a]) - 0.5 * n * h;
    for (int i = 0; i <= n; ++i) lines[a].push_back(start + i * h);
  }
  if (cells > static_cast<double>(def.max_cells))
    throw InputError(def.source, 0, 0, "resolution_m",
                     std::to_string(h) + " m makes " + std::to_string(cells) +
                         " lattice cells, more than " + std::to_string(def.max_cells));
  const std::size_t nx = lines[0].size() - 1, ny = lines[1].size() - 1, nz = lines[2].size() - 1;
  std::vector<bool> keep(nx * ny * nz, false);
  auto cell_of = [&](const Eigen::Vector3d& p, int a, std::size_t n) {
    const double f = std::floor((p[a] - lines[a][0]) / h);
    return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(n - 1)));
  };
  for (const auto& v : surface.vertices) {
    const Eigen::Vector3d p = v.cast<double>();
    keep[(cell_of(p, 2, nz) * ny + cell_of(p, 1, ny)) * nx + cell_of(p, 0, nx)] = true;
  }
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t c = (k * ny + j) * nx + i;
        if (keep[c]) continue;
        const Eigen::Vector3d centre(lines[0][i] + 0.5 * h, lines[1][j] + 0.5 * h,
                                     lines[2][k] + 0.5 * h);
        keep[c] = inside_closed_surface(bvh, centre);
      }
  TetLattice out{cells_to_tets(lines[0], lines[1], lines[2], keep, def.nodes_per_element,
                               def.source + " lattice"),
                 {}};
  std::vector<Eigen::Vector3d> points;
  points.reserve(surface.vertices.size());
  for (const auto& v : surface.vertices) points.push_back(v.cast<double>());
  out.surface = embed_points(out.mesh, points);
  return out;
}

}  // namespace hapto::engine
