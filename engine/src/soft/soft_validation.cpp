// soft_validation.cpp: the cantilever, Hertz indentation, the patch test and rigid rotation.
#include "hapto/engine/soft/soft_validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/corotational_fem.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {

namespace {

void positive(const char* file, const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(file, 0, 0, field, std::to_string(value) + " must be finite and > 0");
}

// the local index of the mid-edge node between corners i and j of a 10-node element
int mid_edge(int i, int j) {
  for (int k = 0; k < 6; ++k)
    if ((kTet10Edges[k][0] == i && kTet10Edges[k][1] == j) ||
        (kTet10Edges[k][0] == j && kTet10Edges[k][1] == i))
      return 4 + k;
  return -1;
}

constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

// the consistent nodal loads of a uniform traction t on the element faces whose corners all
// satisfy on_face
template <class OnFace>
Eigen::VectorXd face_load(const TetMesh& mesh, const Eigen::Vector3d& traction, OnFace on_face) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(mesh.node_count()));
  const auto& x = mesh.nodes();
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto el = mesh.element(e);
    for (const auto& face : kFaces) {
      const std::uint32_t a = el[face[0]], b = el[face[1]], c = el[face[2]];
      if (!on_face(x[a]) || !on_face(x[b]) || !on_face(x[c])) continue;
      const double area = 0.5 * (x[b] - x[a]).cross(x[c] - x[a]).norm();
      const Eigen::Vector3d load = traction * area / 3.0;
      if (!mesh.quadratic()) {
        for (std::uint32_t n : {a, b, c}) f.segment<3>(3 * n) += load;
      } else {  // a 6-node triangle: the corners carry nothing, the mid-edge nodes a third
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t m = el[mid_edge(face[k], face[(k + 1) % 3])];
          f.segment<3>(3 * m) += load;
        }
      }
    }
  }
  return f;
}

// 0, h, 2h, ... up to `fine`, then cells growing by ratio up to `total`
std::vector<double> lines_from_contact(double h, double fine, double total, double ratio) {
  std::vector<double> v{0.0};
  double cell = h;
  while (v.back() + 0.5 * cell < total) {
    if (v.back() >= fine - 1e-12 * total) cell *= ratio;
    v.push_back(std::min(total, v.back() + cell));
  }
  v.back() = total;
  return v;
}

double since_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

BeamResult solve_cantilever(const BeamDef& def) {
  const char* file = "beam";
  positive(file, "length_m", def.length_m);
  positive(file, "width_m", def.width_m);
  positive(file, "height_m", def.height_m);
  positive(file, "load_n", def.load_n);
  SoftMaterialDef material;
  material.youngs_modulus_pa = def.youngs_modulus_pa;
  material.poisson_ratio = def.poisson_ratio;
  check_soft_material(material, file);
  const double h = def.resolution_m > 0.0 ? def.resolution_m : 0.5 * def.height_m;
  if (!std::isfinite(h)) throw InputError(file, 0, 0, "resolution_m", "not finite");
  const double l = def.length_m, w = def.width_m, t = def.height_m;
  const auto t0 = std::chrono::steady_clock::now();
  TetMesh mesh =
      make_box_tets({0.0, -0.5 * w, -0.5 * t}, {l, 0.5 * w, 0.5 * t}, h, def.nodes_per_element);
  const Eigen::Vector3d traction(0.0, 0.0, -def.load_n / (w * t));
  const double tol = 1e-9 * l;
  const Eigen::VectorXd f = face_load(
      mesh, traction, [&](const Eigen::Vector3d& p) { return std::abs(p.x() - l) <= tol; });
  CorotationalFem fem(std::move(mesh), {material});
  SparseMatrixd k = fem.pattern();
  fem.assemble_stiffness(k);  // rotations I: linear elasticity
  std::vector<bool> clamped(static_cast<std::size_t>(fem.dofs()), false);
  for (std::size_t i = 0; i < fem.mesh().node_count(); ++i)
    if (std::abs(fem.mesh().nodes()[i].x()) <= tol)
      clamped[3 * i] = clamped[3 * i + 1] = clamped[3 * i + 2] = true;
  ConstrainedSolver solver;
  solver.analyze(fem.pattern());
  solver.set_constrained(fem.pattern(), clamped);
  Eigen::VectorXd b = f, u;
  HAPTO_ASSERT(solver.solve(k, b, nullptr, u), "a clamped elastic beam is positive definite");
  BeamResult r;
  r.solve_ms = since_ms(t0);
  r.tip_deflection_m = f.dot(u) / def.load_n;  // the load's work-conjugate average of -u_z
  const double inertia = w * t * t * t / 12.0;
  r.euler_bernoulli_m = def.load_n * l * l * l / (3.0 * def.youngs_modulus_pa * inertia);
  r.relative_error = (r.tip_deflection_m - r.euler_bernoulli_m) / r.euler_bernoulli_m;
  r.elements = fem.mesh().element_count();
  r.nodes = fem.mesh().node_count();
  return r;
}

IndentResult solve_indentation(const IndentDef& def) {
  const char* file = "indent";
  positive(file, "indenter_radius_m", def.indenter_radius_m);
  positive(file, "depth_m", def.depth_m);
  if (!(def.depth_m < def.indenter_radius_m))
    throw InputError(file, 0, 0, "depth_m", "must be less than the indenter's radius");
  if (!(def.grading >= 1.0) || !std::isfinite(def.grading))
    throw InputError(file, 0, 0, "grading", "must be finite and >= 1");
  SoftMaterialDef material;
  material.youngs_modulus_pa = def.youngs_modulus_pa;
  material.poisson_ratio = def.poisson_ratio;
  check_soft_material(material, file);
  const double radius = def.indenter_radius_m, depth = def.depth_m;
  const double a = std::sqrt(radius * depth);
  const double size = def.block_size_m > 0.0 ? def.block_size_m : 40.0 * a;
  const double h = def.resolution_m > 0.0 ? def.resolution_m : a / 2.0;
  if (!std::isfinite(size) || !std::isfinite(h) || !(size > 2.0 * a))
    throw InputError(file, 0, 0, "block_size_m",
                     "must be finite and more than twice the contact radius sqrt(R D)");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> xy = lines_from_contact(h, 1.2 * a, size, def.grading);
  std::vector<double> z = lines_from_contact(h, 1.2 * a, size, def.grading);
  for (double& v : z) v = -v;
  std::reverse(z.begin(), z.end());
  CorotationalFem fem(make_grid_tets(xy, xy, z, def.nodes_per_element, file), {material});
  const auto& nodes = fem.mesh().nodes();
  const double tol = 1e-9 * size;
  std::vector<bool> held(static_cast<std::size_t>(fem.dofs()), false);
  std::vector<std::uint32_t> candidates;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Eigen::Vector3d& p = nodes[i];
    if (p.z() <= -size + tol) held[3 * i] = held[3 * i + 1] = held[3 * i + 2] = true;
    if (p.x() <= tol) held[3 * i] = true;      // symmetry: no u_x on x = 0
    if (p.y() <= tol) held[3 * i + 1] = true;  // nor u_y on y = 0
    if (p.z() >= -tol && std::hypot(p.x(), p.y()) < 1.4 * a)
      candidates.push_back(static_cast<std::uint32_t>(i));
  }
  SparseMatrixd k = fem.pattern();
  fem.assemble_stiffness(k);
  ConstrainedSolver solver;
  solver.analyze(fem.pattern());
  solver.set_constrained(fem.pattern(), held);
  // the compliance of the candidates: C_ij = -u_z(i) under a unit downward force at j
  const auto nc = static_cast<Eigen::Index>(candidates.size());
  Eigen::MatrixXd c(nc, nc);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(fem.dofs()), u;
  for (Eigen::Index j = 0; j < nc; ++j) {
    b.setZero();
    b[3 * candidates[static_cast<std::size_t>(j)] + 2] = -1.0;
    const bool ok = j == 0 ? solver.solve(k, b, nullptr, u) : solver.resolve(b, u);
    HAPTO_ASSERT(ok, "a block fixed at its base is positive definite");
    for (Eigen::Index i = 0; i < nc; ++i)
      c(i, j) = -u[3 * candidates[static_cast<std::size_t>(i)] + 2];
  }
  c = 0.5 * (c + c.transpose());
  // the gap: node i may go down to the sphere's surface above it, u_z <= g_i
  Eigen::VectorXd g(nc), r2(nc);
  for (Eigen::Index i = 0; i < nc; ++i) {
    const Eigen::Vector3d& p = nodes[candidates[static_cast<std::size_t>(i)]];
    r2[i] = p.x() * p.x() + p.y() * p.y();
    g[i] = (radius - depth) - std::sqrt(std::max(0.0, radius * radius - r2[i]));
  }
  // frictionless contact, an LCP: p >= 0, w = C p + g >= 0, p . w = 0 (active set)
  std::vector<bool> active(static_cast<std::size_t>(nc));
  for (Eigen::Index i = 0; i < nc; ++i) active[static_cast<std::size_t>(i)] = g[i] < 0.0;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(nc);
  for (int iteration = 0; iteration < 4 * nc + 10; ++iteration) {
    std::vector<Eigen::Index> set;
    for (Eigen::Index i = 0; i < nc; ++i)
      if (active[static_cast<std::size_t>(i)]) set.push_back(i);
    const auto ns = static_cast<Eigen::Index>(set.size());
    Eigen::MatrixXd caa(ns, ns);
    Eigen::VectorXd ga(ns);
    for (Eigen::Index i = 0; i < ns; ++i) {
      ga[i] = -g[set[static_cast<std::size_t>(i)]];
      for (Eigen::Index j = 0; j < ns; ++j)
        caa(i, j) = c(set[static_cast<std::size_t>(i)], set[static_cast<std::size_t>(j)]);
    }
    const Eigen::VectorXd pa = ns > 0 ? Eigen::VectorXd(caa.ldlt().solve(ga)) : Eigen::VectorXd();
    p.setZero();
    for (Eigen::Index i = 0; i < ns; ++i) p[set[static_cast<std::size_t>(i)]] = pa[i];
    Eigen::Index worst = -1;
    for (Eigen::Index i = 0; i < ns; ++i)
      if (pa[i] < 0.0 && (worst < 0 || pa[i] < p[worst])) worst = set[static_cast<std::size_t>(i)];
    if (worst >= 0) {  // pulling: let go
      active[static_cast<std::size_t>(worst)] = false;
      continue;
    }
    const Eigen::VectorXd w = c * p + g;
    worst = -1;
    for (Eigen::Index i = 0; i < nc; ++i)
      if (!active[static_cast<std::size_t>(i)] && w[i] < -1e-12 * depth &&
          (worst < 0 || w[i] < w[worst]))
        worst = i;
    if (worst < 0) break;  // complementary
    active[static_cast<std::size_t>(worst)] = true;
  }
  IndentResult r;
  r.solve_ms = since_ms(t0);
  for (Eigen::Index i = 0; i < nc; ++i)
    if (p[i] > 0.0) {
      r.force_n += 4.0 * p[i];  // the quarter model carries a quarter of the load
      ++r.contact_nodes;
      r.contact_radius_m = std::max(r.contact_radius_m, std::sqrt(r2[i]));
    }
  const double nu = def.poisson_ratio;
  r.hertz_n = 4.0 / 3.0 * def.youngs_modulus_pa / (1.0 - nu * nu) * std::sqrt(radius) *
              std::pow(depth, 1.5);
  r.relative_error = (r.force_n - r.hertz_n) / r.hertz_n;
  r.hertz_contact_radius_m = a;
  r.elements = fem.mesh().element_count();
  r.nodes = fem.mesh().node_count();
  return r;
}

double patch_test(const TetMesh& mesh, const SoftMaterialDef& material,
                  const Eigen::Matrix3d& gradient) {
  CorotationalFem fem(mesh, {material});
  const auto& x = fem.mesh().nodes();
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-9 * (hi - lo).norm();
  std::vector<bool> boundary(x.size());
  std::vector<bool> held(static_cast<std::size_t>(fem.dofs()), false);
  Eigen::VectorXd exact(fem.dofs());
  double largest = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    boundary[i] =
        ((x[i] - lo).array().abs() <= tol).any() || ((x[i] - hi).array().abs() <= tol).any();
    held[3 * i] = held[3 * i + 1] = held[3 * i + 2] = boundary[i];
    exact.segment<3>(3 * static_cast<Eigen::Index>(i)) = gradient * x[i];
    largest = std::max(largest, (gradient * x[i]).norm());
  }
  SparseMatrixd k = fem.pattern();
  fem.assemble_stiffness(k);
  ConstrainedSolver solver;
  solver.analyze(fem.pattern());
  solver.set_constrained(fem.pattern(), held);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(fem.dofs()), u;
  if (!solver.solve(k, b, &exact, u)) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!boundary[i])
      worst = std::max(worst, (u.segment<3>(3 * static_cast<Eigen::Index>(i)) -
                               exact.segment<3>(3 * static_cast<Eigen::Index>(i)))
                                  .norm());
  return worst / largest;
}

double rotation_test(const TetMesh& mesh, const SoftMaterialDef& material,
                     const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  CorotationalFem fem(mesh, {material});
  Eigen::VectorXd x(fem.dofs());
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    x.segment<3>(3 * static_cast<Eigen::Index>(i)) = rotation * mesh.nodes()[i] + translation;
  Eigen::VectorXd linear = Eigen::VectorXd::Zero(fem.dofs());
  fem.add_elastic_force(x, linear);  // rotations still I
  fem.update_rotations(x);
  Eigen::VectorXd corotated = Eigen::VectorXd::Zero(fem.dofs());
  fem.add_elastic_force(x, corotated);
  double worst = 0.0, scale = 0.0;
  for (Eigen::Index i = 0; i < x.size(); i += 3) {
    worst = std::max(worst, corotated.segment<3>(i).norm());
    scale = std::max(scale, linear.segment<3>(i).norm());
  }
  return worst / scale;
}

TetMesh make_jittered_box_tets(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                               double resolution_m, double jitter, int nodes_per_element,
                               std::mt19937& rng) {
  if (!(jitter >= 0.0) || !std::isfinite(jitter))
    throw InputError("jittered box", 0, 0, "jitter", "must be finite and >= 0");
  if (nodes_per_element != TetMesh::kLinear && nodes_per_element != TetMesh::kQuadratic)
    throw InputError("jittered box", 0, 0, "nodes_per_element", "must be 4 or 10");
  const TetMesh base = make_box_tets(lo, hi, resolution_m);
  std::vector<Eigen::Vector3d> nodes = base.nodes();
  const double tol = 1e-9 * (hi - lo).norm();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (Eigen::Vector3d& p : nodes) {
    const bool face =
        ((p - lo).array().abs() <= tol).any() || ((p - hi).array().abs() <= tol).any();
    if (face) continue;
    const double u = unit(rng), v = unit(rng), w = unit(rng);
    p += jitter * resolution_m * Eigen::Vector3d(u, v, w);
  }
  TetMesh linear(std::move(nodes), base.connectivity(), TetMesh::kLinear, {"jittered box", {}, {}});
  return nodes_per_element == TetMesh::kQuadratic ? linear.to_quadratic() : linear;
}

}  // namespace hapto::engine
