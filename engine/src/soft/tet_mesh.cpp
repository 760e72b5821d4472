// tet_mesh.cpp: the volume mesh, its checks and its shape functions.
#include "hapto/engine/soft/tet_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

namespace {

// an element's 6 V relative to its longest edge cubed below this is "zero volume"
constexpr double kFlatRatio = 1e-10;

struct Locator {
  const TetMeshSource& source;
  std::string file() const { return source.name.empty() ? "tet mesh" : source.name; }
  int element_line(std::size_t e) const {
    return e < source.element_lines.size() ? source.element_lines[e] : 0;
  }
  int node_line(std::size_t n) const {
    return n < source.node_lines.size() ? source.node_lines[n] : 0;
  }
  [[noreturn]] void element_error(std::size_t e, const std::string& what) const {
    throw InputError(file(), element_line(e), 0, "element " + std::to_string(e), what);
  }
  [[noreturn]] void node_error(std::size_t n, const std::string& what) const {
    throw InputError(file(), node_line(n), 0, "node " + std::to_string(n), what);
  }
};

double six_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                  const Eigen::Vector3d& d) {
  return (b - a).cross(c - a).dot(d - a);
}

double longest_edge(const Eigen::Vector3d* x) {
  double m = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) m = std::max(m, (x[i] - x[j]).norm());
  return m;
}

}  // namespace

void tet_shape(int nodes_per_element, const Eigen::Vector4d& l, double* n) {
  if (nodes_per_element == TetMesh::kLinear) {
    for (int i = 0; i < 4; ++i) n[i] = l[i];
    return;
  }
  for (int i = 0; i < 4; ++i) n[i] = l[i] * (2.0 * l[i] - 1.0);
  for (int k = 0; k < 6; ++k) n[4 + k] = 4.0 * l[kTet10Edges[k][0]] * l[kTet10Edges[k][1]];
}

void tet_shape_gradient(int nodes_per_element, const Eigen::Vector4d& l, double (*dn)[3]) {
  // dN/dl_j for the 4 barycentric coordinates, then the chain rule through
  // l0 = 1 - l1 - l2 - l3: dN/d(l_k) = dN/dl_k - dN/dl_0
  const int count = nodes_per_element;
  for (int a = 0; a < count; ++a) {
    double g[4] = {0.0, 0.0, 0.0, 0.0};
    if (count == TetMesh::kLinear) {
      g[a] = 1.0;
    } else if (a < 4) {
      g[a] = 4.0 * l[a] - 1.0;
    } else {
      const int i = kTet10Edges[a - 4][0], j = kTet10Edges[a - 4][1];
      g[i] = 4.0 * l[j];
      g[j] = 4.0 * l[i];
    }
    for (int k = 0; k < 3; ++k) dn[a][k] = g[k + 1] - g[0];
  }
}

Eigen::Vector4d barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& d) {
  Eigen::Matrix3d m;
  m << b - a, c - a, d - a;
  const Eigen::Vector3d s = m.inverse() * (p - a);
  return {1.0 - s.sum(), s[0], s[1], s[2]};
}

TetMesh::TetMesh(std::vector<Eigen::Vector3d> nodes, std::vector<std::uint32_t> connectivity,
                 int nodes_per_element, const TetMeshSource& source)
    : nodes_(std::move(nodes)),
      connectivity_(std::move(connectivity)),
      nodes_per_element_(nodes_per_element),
      source_name_(source.name.empty() ? "tet mesh" : source.name) {
  const Locator at{source};
  if (nodes_per_element != kLinear && nodes_per_element != kQuadratic)
    throw InputError(at.file(), 0, 0, "nodes_per_element",
                     std::to_string(nodes_per_element) + " nodes per element (4 or 10)");
  if (connectivity_.size() % static_cast<std::size_t>(nodes_per_element) != 0)
    throw InputError(at.file(), 0, 0, "elements",
                     std::to_string(connectivity_.size()) + " indices is not a whole number of " +
                         std::to_string(nodes_per_element) + "-node elements");
  if (connectivity_.empty()) throw InputError(at.file(), 0, 0, "elements", "no elements");
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    if (!nodes_[n].allFinite()) at.node_error(n, "non-finite coordinate");

  const std::size_t count = element_count();
  std::vector<bool> used(nodes_.size(), false);
  for (std::size_t e = 0; e < count; ++e) {
    const auto el = element(e);
    for (int a = 0; a < nodes_per_element; ++a) {
      if (el[a] >= nodes_.size())
        at.element_error(e, "node index " + std::to_string(el[a]) + " out of range (" +
                                std::to_string(nodes_.size()) + " nodes)");
      for (int b = 0; b < a; ++b)
        if (el[a] == el[b]) at.element_error(e, "node " + std::to_string(el[a]) + " appears twice");
      used[el[a]] = true;
    }
    const Eigen::Vector3d x[4] = {nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]};
    const double v6 = six_volume(x[0], x[1], x[2], x[3]);
    const double edge = longest_edge(x);
    if (std::abs(v6) <= kFlatRatio * edge * edge * edge)
      at.element_error(e, "zero volume (" + std::to_string(v6 / 6.0) + " m^3)");
    if (v6 < 0.0)
      at.element_error(e, "inverted (volume " + std::to_string(v6 / 6.0) +
                              " m^3: the corners are not right-handed)");
    if (quadratic()) {
      // the isoparametric map must keep a positive Jacobian: at the corners, and at the
      // 4-point rule's quadrature points where the stiffness is integrated
      constexpr double qa = 0.5854101966249685, qb = 0.1381966011250105;
      const Eigen::Vector4d points[8] = {{1, 0, 0, 0},     {0, 1, 0, 0},     {0, 0, 1, 0},
                                         {0, 0, 0, 1},     {qa, qb, qb, qb}, {qb, qa, qb, qb},
                                         {qb, qb, qa, qb}, {qb, qb, qb, qa}};
      for (const auto& l : points) {
        double dn[kQuadratic][3];
        tet_shape_gradient(kQuadratic, l, dn);
        Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
        for (int a = 0; a < kQuadratic; ++a)
          for (int k = 0; k < 3; ++k) j.col(k) += dn[a][k] * nodes_[el[a]];
        if (!(j.determinant() > kFlatRatio * edge * edge * edge))
          at.element_error(e,
                           "quadratic element folded: its Jacobian is not positive at "
                           "barycentric (" +
                               std::to_string(l[0]) + ", " + std::to_string(l[1]) + ", " +
                               std::to_string(l[2]) + ", " + std::to_string(l[3]) +
                               ") (a mid-edge node too far off its edge)");
      }
    }
  }
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    if (!used[n]) at.node_error(n, "unreferenced: no element uses it");
}

double TetMesh::volume(std::size_t e) const noexcept {
  const auto el = element(e);
  return six_volume(nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]) / 6.0;
}

double TetMesh::total_volume() const noexcept {
  double v = 0.0;
  for (std::size_t e = 0; e < element_count(); ++e) v += volume(e);
  return v;
}

double TetMesh::max_edge() const noexcept {
  double m = 0.0;
  for (std::size_t e = 0; e < element_count(); ++e) {
    const auto el = element(e);
    const Eigen::Vector3d x[4] = {nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]};
    m = std::max(m, longest_edge(x));
  }
  return m;
}

TetMesh TetMesh::to_quadratic() const {
  if (quadratic()) return *this;
  std::vector<Eigen::Vector3d> nodes = nodes_;
  std::vector<std::uint32_t> conn;
  conn.reserve(element_count() * kQuadratic);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
  for (std::size_t e = 0; e < element_count(); ++e) {
    const auto el = element(e);
    for (int a = 0; a < 4; ++a) conn.push_back(el[a]);
    for (const auto& edge : kTet10Edges) {
      const std::uint32_t i = el[edge[0]], j = el[edge[1]];
      const auto key = std::minmax(i, j);
      auto [it, fresh] = mid.try_emplace(key, static_cast<std::uint32_t>(nodes.size()));
      if (fresh) nodes.push_back(0.5 * (nodes_[i] + nodes_[j]));
      conn.push_back(it->second);
    }
  }
  return TetMesh(std::move(nodes), std::move(conn), kQuadratic, {source_name_, {}, {}});
}

}  // namespace hapto::engine
