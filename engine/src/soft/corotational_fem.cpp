// corotational_fem.cpp: element stiffness, rotations, assembly into a fixed pattern, and the
// held-value sparse solve.
#include "hapto/engine/soft/corotational_fem.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

namespace {

// the 4-point rule on a tetrahedron (degree 2), weights 1/4 of the volume each
constexpr double kQa = 0.5854101966249685, kQb = 0.1381966011250105;

// the element's reference stiffness: K_ab = sum_q w_q [mu (g_a . g_b) I + mu g_b g_a^T +
// lambda g_a g_b^T], g_a the gradient of N_a at the point
Eigen::MatrixXd reference_stiffness(const TetMesh& mesh, std::size_t e, const SoftMaterialDef& m) {
  const int n = mesh.nodes_per_element();
  const auto el = mesh.element(e);
  const double mu = m.lame_mu(), lambda = m.lame_lambda();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  const Eigen::Vector4d linear_point(0.25, 0.25, 0.25, 0.25);
  const Eigen::Vector4d quad_points[4] = {
      {kQa, kQb, kQb, kQb}, {kQb, kQa, kQb, kQb}, {kQb, kQb, kQa, kQb}, {kQb, kQb, kQb, kQa}};
  const int points = n == TetMesh::kLinear ? 1 : 4;
  for (int q = 0; q < points; ++q) {
    const Eigen::Vector4d& l = n == TetMesh::kLinear ? linear_point : quad_points[q];
    double dn[TetMesh::kQuadratic][3];
    tet_shape_gradient(n, l, dn);
    Eigen::Matrix3d j = Eigen::Matrix3d::Zero();  // dX / d(l1, l2, l3)
    for (int a = 0; a < n; ++a)
      for (int c = 0; c < 3; ++c) j.col(c) += dn[a][c] * mesh.nodes()[el[a]];
    const double weight = j.determinant() / 6.0 / points;  // the point's share of the volume
    const Eigen::Matrix3d jit = j.inverse().transpose();
    Eigen::Matrix<double, 3, TetMesh::kQuadratic> g;
    for (int a = 0; a < n; ++a) g.col(a) = jit * Eigen::Vector3d(dn[a][0], dn[a][1], dn[a][2]);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const Eigen::Vector3d ga = g.col(a), gb = g.col(b);
        k.block<3, 3>(3 * a, 3 * b) +=
            weight * (mu * ga.dot(gb) * Eigen::Matrix3d::Identity() + mu * gb * ga.transpose() +
                      lambda * ga * gb.transpose());
      }
  }
  return 0.5 * (k + k.transpose());  // exactly symmetric
}

Eigen::Matrix3d polar_rotation_svd(const Eigen::Matrix3d& f) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0.0) u.col(2) = -u.col(2);  // no reflection
  return u * v.transpose();
}

// r <- the rotation of the polar decomposition of f, from r: G = r^T f is near a symmetric
// positive matrix, and Newton's iteration X <- (X + X^-T) / 2 takes it to its orthogonal
// factor quadratically (Higham 1986), two or three steps from a warm start; an inverted
// element (det F <= 0) or no convergence: the SVD, reflection removed. Returns the steps
int polar_update(const Eigen::Matrix3d& f, Eigen::Matrix3d& r) noexcept {
  Eigen::Matrix3d g = r.transpose() * f;
  bool settled = false;
  int it = 0;
  if (g.determinant() > 0.0) {
    while (it < 30 && !settled) {
      ++it;
      // X^-T = cof(X) / det X, the cofactors' columns the cross products of X's
      const Eigen::Vector3d c0 = g.col(1).cross(g.col(2)), c1 = g.col(2).cross(g.col(0)),
                            c2 = g.col(0).cross(g.col(1));
      const double det = g.col(0).dot(c0);
      if (!(det > 0.0)) break;
      const double half_inverse = 0.5 / det;
      Eigen::Matrix3d next;
      next.col(0) = 0.5 * g.col(0) + half_inverse * c0;
      next.col(1) = 0.5 * g.col(1) + half_inverse * c1;
      next.col(2) = 0.5 * g.col(2) + half_inverse * c2;
      // (the iteration converges quadratically: a change of e leaves an error of about
      // e^2 / 2, so below 1e-7 g is orthogonal to 5e-15, without a step to confirm it)
      settled = (next - g).cwiseAbs().maxCoeff() <= 1e-7;
      g = next;
    }
  }
  r = settled ? Eigen::Matrix3d(r * g) : polar_rotation_svd(f);
  return it;
}

// K = sum R K0 R^T into values, N nodes per element at compile time (the loops unroll and
// the blocks stay in registers). Block (b, a) is the transpose of block (a, b) (K0 is
// symmetric), so only a <= b is computed
template <int N>
void assemble_rotated(const std::vector<Eigen::MatrixXd>& k0,
                      const std::vector<Eigen::Matrix3d>& rotation, const std::int32_t* offsets,
                      double* values) noexcept {
  using ElementMatrix = Eigen::Matrix<double, 3 * N, 3 * N>;
  for (std::size_t e = 0; e < k0.size(); ++e) {
    const Eigen::Map<const ElementMatrix> k(k0[e].data());
    const Eigen::Matrix3d& r = rotation[e];
    const std::int32_t* offset = offsets + e * static_cast<std::size_t>(3 * N * N);
    for (int b = 0; b < N; ++b)
      for (int a = 0; a <= b; ++a) {
        const Eigen::Matrix3d block = r * k.template block<3, 3>(3 * a, 3 * b) * r.transpose();
        const std::int32_t* ab = offset + (a * N + b) * 3;
        for (int c = 0; c < 3; ++c)
          for (int row = 0; row < 3; ++row) values[ab[c] + row] += block(row, c);
        if (a == b) continue;
        const std::int32_t* ba = offset + (b * N + a) * 3;
        for (int c = 0; c < 3; ++c)
          for (int row = 0; row < 3; ++row) values[ba[c] + row] += block(c, row);
      }
  }
}

// f -= sum R K0 (R^T x - X), N nodes per element at compile time; the energy
// 1/2 sum (R^T x - X)^T K0 (R^T x - X) returned
template <int N>
double add_rotated_force(const TetMesh& mesh, const std::vector<Eigen::MatrixXd>& k0,
                         const std::vector<Eigen::Matrix3d>& rotation, const Eigen::VectorXd& rest,
                         const Eigen::VectorXd& x, Eigen::VectorXd& f) noexcept {
  using ElementMatrix = Eigen::Matrix<double, 3 * N, 3 * N>;
  using ElementVector = Eigen::Matrix<double, 3 * N, 1>;
  ElementVector local, force;
  double energy = 0.0;
  for (std::size_t e = 0; e < k0.size(); ++e) {
    const auto el = mesh.element(e);
    const Eigen::Matrix3d& r = rotation[e];
    for (int a = 0; a < N; ++a)
      local.template segment<3>(3 * a) =
          r.transpose() * x.segment<3>(3 * el[a]) - rest.segment<3>(3 * el[a]);
    force.noalias() = Eigen::Map<const ElementMatrix>(k0[e].data()) * local;
    energy += 0.5 * local.dot(force);
    for (int a = 0; a < N; ++a) f.segment<3>(3 * el[a]) -= r * force.template segment<3>(3 * a);
  }
  return energy;
}

// 4-node elements by their gradients (docs/soft.md, One pattern): with G = R g,
//   R K0_ab R^T = V [mu (g_a . g_b) I + mu G_b G_a^T + lambda G_a G_b^T],
// a scalar and two outer products per block where R K0 R^T takes two 3 x 3 products
void add_linear_blocks(const LinearTet& t, const Eigen::Matrix3d& r, const std::int32_t* offset,
                       double* values) noexcept {
  constexpr int kN = TetMesh::kLinear;
  double g[kN][3];  // (scalar loops: Eigen's small outer products did not unroll as well)
  for (int a = 0; a < kN; ++a)
    for (int i = 0; i < 3; ++i)
      g[a][i] = r(i, 0) * t.g(0, a) + r(i, 1) * t.g(1, a) + r(i, 2) * t.g(2, a);
  for (int b = 0; b < kN; ++b)
    for (int a = 0; a <= b; ++a) {
      const double d = t.v_mu * (g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2]);
      double block[3][3];  // [row][column]
      for (int row = 0; row < 3; ++row)
        for (int c = 0; c < 3; ++c)
          block[row][c] = t.v_mu * g[b][row] * g[a][c] + t.v_lambda * g[a][row] * g[b][c] +
                          (row == c ? d : 0.0);
      const std::int32_t* ab = offset + (a * kN + b) * 3;
      for (int c = 0; c < 3; ++c)
        for (int row = 0; row < 3; ++row) values[ab[c] + row] += block[row][c];
      if (a == b) continue;
      const std::int32_t* ba = offset + (b * kN + a) * 3;
      for (int c = 0; c < 3; ++c)
        for (int row = 0; row < 3; ++row) values[ba[c] + row] += block[c][row];
    }
}

void assemble_linear(const std::vector<LinearTet>& tets,
                     const std::vector<Eigen::Matrix3d>& rotation, const std::int32_t* offsets,
                     double* values) noexcept {
  constexpr std::size_t kPerElement = 3 * TetMesh::kLinear * TetMesh::kLinear;
  for (std::size_t e = 0; e < tets.size(); ++e)
    add_linear_blocks(tets[e], rotation[e], offsets + e * kPerElement, values);
}

// the element's stress-like P = V [mu (H + H^T) + lambda tr(H) I] of H = sum_a u_a g_a^T,
// u_a = R^T x_a - X_a: (K0 u)_a = P g_a and 1/2 u^T K0 u = 1/2 P : H
Eigen::Matrix3d linear_stress(const LinearTet& t, const Eigen::Matrix3d& r, const TetMesh& mesh,
                              std::size_t e, const Eigen::VectorXd& rest, const Eigen::VectorXd& x,
                              Eigen::Matrix3d& h) noexcept {
  const auto el = mesh.element(e);
  h.setZero();
  for (int a = 0; a < TetMesh::kLinear; ++a) {
    const Eigen::Vector3d u = r.transpose() * x.segment<3>(3 * el[a]) - rest.segment<3>(3 * el[a]);
    h.noalias() += u * t.g.col(a).transpose();
  }
  Eigen::Matrix3d p = t.v_mu * (h + h.transpose());
  p.diagonal().array() += t.v_lambda * h.trace();
  return p;
}

}  // namespace

CorotationalFem::CorotationalFem(TetMesh mesh, const std::vector<SoftMaterialDef>& materials)
    : mesh_(std::move(mesh)), materials_(materials) {
  const std::size_t elements = mesh_.element_count();
  if (elements == 0) throw InputError(mesh_.source_name(), 0, 0, "elements", "no elements");
  if (materials_.size() != 1 && materials_.size() != elements)
    throw InputError(mesh_.source_name(), 0, 0, "materials",
                     std::to_string(materials_.size()) + " materials for " +
                         std::to_string(elements) + " elements (one, or one per element)");
  for (std::size_t i = 0; i < materials_.size(); ++i)
    check_soft_material(materials_[i], materials_.size() == 1 ? mesh_.source_name()
                                                              : mesh_.source_name() + ": element " +
                                                                    std::to_string(i));
  const int n = mesh_.nodes_per_element();
  const Eigen::Index dof = dofs();
  rest_.resize(dof);
  for (std::size_t i = 0; i < mesh_.node_count(); ++i)
    rest_.segment<3>(3 * static_cast<Eigen::Index>(i)) = mesh_.nodes()[i];
  mass_ = Eigen::VectorXd::Zero(dof);
  k0_.reserve(elements);
  dm_inverse_.resize(elements);
  rotation_.assign(elements, Eigen::Matrix3d::Identity());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(elements * static_cast<std::size_t>(9 * n * n));
  for (std::size_t e = 0; e < elements; ++e) {
    const auto el = mesh_.element(e);
    k0_.push_back(reference_stiffness(mesh_, e, material(e)));
    Eigen::Matrix3d dm;
    for (int c = 0; c < 3; ++c) dm.col(c) = mesh_.nodes()[el[c + 1]] - mesh_.nodes()[el[0]];
    dm_inverse_[e] = dm.inverse();
    if (n == TetMesh::kLinear) {
      // the gradients of N_1..N_3 are the rows of Dm^-1, N_0's their negative sum
      LinearTet t;
      t.g.rightCols<3>() = dm_inverse_[e].transpose();
      t.g.col(0) = -t.g.rightCols<3>().rowwise().sum();
      const double v = mesh_.volume(e);
      t.v_mu = v * material(e).lame_mu();
      t.v_lambda = v * material(e).lame_lambda();
      linear_.push_back(t);
    }
    const double m = material(e).density_kg_m3 * mesh_.volume(e);
    for (int a = 0; a < n; ++a) {
      const double share = n == TetMesh::kLinear ? 0.25 : (a < 4 ? 1.0 / 36.0 : 4.0 / 27.0);
      mass_.segment<3>(3 * static_cast<Eigen::Index>(el[a])).array() += share * m;
      for (int b = 0; b < n; ++b)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            entries.emplace_back(3 * static_cast<int>(el[a]) + r, 3 * static_cast<int>(el[b]) + c,
                                 0.0);
    }
  }
  pattern_.resize(dof, dof);
  pattern_.setFromTriplets(entries.begin(), entries.end());
  pattern_.makeCompressed();
  const int* outer = pattern_.outerIndexPtr();
  const int* inner = pattern_.innerIndexPtr();
  auto place = [&](Eigen::Index row, Eigen::Index col) {
    const int* first = inner + outer[col];
    const int* last = inner + outer[col + 1];
    const int* it = std::lower_bound(first, last, static_cast<int>(row));
    HAPTO_ASSERT(it != last && *it == row, "an element's entry is in the pattern");
    return static_cast<Eigen::Index>(it - inner);
  };
  diagonal_.resize(static_cast<std::size_t>(dof));
  for (Eigen::Index i = 0; i < dof; ++i) diagonal_[static_cast<std::size_t>(i)] = place(i, i);
  block_offset_.resize(elements * static_cast<std::size_t>(3 * n * n));
  for (std::size_t e = 0; e < elements; ++e) {
    const auto el = mesh_.element(e);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < 3; ++c)
          block_offset_[(e * static_cast<std::size_t>(n * n) +
                         static_cast<std::size_t>(a * n + b)) *
                            3 +
                        static_cast<std::size_t>(c)] =
              static_cast<std::int32_t>(place(3 * el[a], 3 * el[b] + c));
  }
}

void CorotationalFem::reset_rotations() noexcept {
  std::fill(rotation_.begin(), rotation_.end(), Eigen::Matrix3d::Identity());
}

void CorotationalFem::update_rotations(const Eigen::VectorXd& x) noexcept {
  long iterations = 0;
  for (std::size_t e = 0; e < mesh_.element_count(); ++e) {
    const Eigen::Matrix3d f = deformation_gradient(e, x);
    if (f.allFinite()) iterations += polar_update(f, rotation_[e]);
    // (not finite: the caller's finiteness check catches it)
  }
  last_iterations_ = static_cast<double>(iterations) /
                     static_cast<double>(std::max<std::size_t>(1, mesh_.element_count()));
}

Eigen::Matrix3d CorotationalFem::deformation_gradient(std::size_t e,
                                                      const Eigen::VectorXd& x) const noexcept {
  const auto el = mesh_.element(e);
  Eigen::Matrix3d ds;
  const Eigen::Vector3d x0 = x.segment<3>(3 * el[0]);
  for (int c = 0; c < 3; ++c) ds.col(c) = x.segment<3>(3 * el[c + 1]) - x0;
  return ds * dm_inverse_[e];
}

double CorotationalFem::add_elastic_force(const Eigen::VectorXd& x,
                                          Eigen::VectorXd& f) const noexcept {
  if (mesh_.nodes_per_element() != TetMesh::kLinear)
    return add_rotated_force<TetMesh::kQuadratic>(mesh_, k0_, rotation_, rest_, x, f);
  double energy = 0.0;
  for (std::size_t e = 0; e < linear_.size(); ++e) energy += add_linear_force(e, x, f);
  return energy;
}

double CorotationalFem::add_linear_force(std::size_t e, const Eigen::VectorXd& x,
                                         Eigen::VectorXd& f) const noexcept {
  const LinearTet& t = linear_[e];
  const Eigen::Matrix3d& r = rotation_[e];
  Eigen::Matrix3d h;
  const Eigen::Matrix3d p = linear_stress(t, r, mesh_, e, rest_, x, h);
  const Eigen::Matrix3d rp = r * p;
  const auto el = mesh_.element(e);
  for (int a = 0; a < TetMesh::kLinear; ++a) f.segment<3>(3 * el[a]).noalias() -= rp * t.g.col(a);
  return 0.5 * p.cwiseProduct(h).sum();
}

double CorotationalFem::elastic_energy(const Eigen::VectorXd& x) const noexcept {
  double energy = 0.0;
  if (mesh_.nodes_per_element() == TetMesh::kLinear) {
    Eigen::Matrix3d h;
    for (std::size_t e = 0; e < linear_.size(); ++e)
      energy +=
          0.5 *
          linear_stress(linear_[e], rotation_[e], mesh_, e, rest_, x, h).cwiseProduct(h).sum();
    return energy;
  }
  const int n = mesh_.nodes_per_element();
  Eigen::VectorXd local(3 * n);
  for (std::size_t e = 0; e < mesh_.element_count(); ++e) {
    const auto el = mesh_.element(e);
    const Eigen::Matrix3d& r = rotation_[e];
    for (int a = 0; a < n; ++a)
      local.segment<3>(3 * a) =
          r.transpose() * x.segment<3>(3 * el[a]) - rest_.segment<3>(3 * el[a]);
    energy += 0.5 * local.dot(k0_[e] * local);
  }
  return energy;
}

void CorotationalFem::assemble_stiffness(SparseMatrixd& k) const noexcept {
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  if (mesh_.nodes_per_element() == TetMesh::kLinear) {
    assemble_linear(linear_, rotation_, block_offset_.data(), values);
  } else {
    assemble_rotated<TetMesh::kQuadratic>(k0_, rotation_, block_offset_.data(), values);
  }
}

double CorotationalFem::assemble_step(const Eigen::VectorXd& x, bool corotational, SparseMatrixd& k,
                                      Eigen::VectorXd& f) noexcept {
  if (mesh_.nodes_per_element() != TetMesh::kLinear) {
    if (corotational) update_rotations(x);
    assemble_stiffness(k);
    return add_elastic_force(x, f);
  }
  // 4-node elements: each element's rotation, blocks and force while its nodes are in
  // cache, the same arithmetic as the three calls in turn
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  constexpr std::size_t kPerElement = 3 * TetMesh::kLinear * TetMesh::kLinear;
  long iterations = 0;
  double energy = 0.0;
  for (std::size_t e = 0; e < linear_.size(); ++e) {
    if (corotational) {
      const Eigen::Matrix3d df = deformation_gradient(e, x);
      if (df.allFinite()) iterations += polar_update(df, rotation_[e]);
    }
    add_linear_blocks(linear_[e], rotation_[e], block_offset_.data() + e * kPerElement, values);
    energy += add_linear_force(e, x, f);
  }
  if (corotational)
    last_iterations_ = static_cast<double>(iterations) /
                       static_cast<double>(std::max<std::size_t>(1, linear_.size()));
  return energy;
}

void ConstrainedSolver::analyze(const SparseMatrixd& pattern) {
  size_ = pattern.rows();
  ldlt_.analyzePattern(pattern);
  if (constrained_.size() != static_cast<std::size_t>(size_)) {
    constrained_.assign(static_cast<std::size_t>(size_), false);
    zeroed_.clear();
    unit_.clear();
  }
}

void ConstrainedSolver::set_constrained(const SparseMatrixd& p,
                                        const std::vector<bool>& constrained) {
  HAPTO_ASSERT(p.rows() == size_ && constrained.size() == static_cast<std::size_t>(size_),
               "set_constrained after analyze, one flag per degree of freedom");
  constrained_ = constrained;
  zeroed_.clear();
  unit_.clear();
  for (Eigen::Index col = 0; col < p.outerSize(); ++col)
    for (int i = p.outerIndexPtr()[col]; i < p.outerIndexPtr()[col + 1]; ++i) {
      const Eigen::Index row = p.innerIndexPtr()[i];
      if (!constrained_[static_cast<std::size_t>(row)] &&
          !constrained_[static_cast<std::size_t>(col)])
        continue;
      (row == col ? unit_ : zeroed_).push_back(i);
    }
}

bool ConstrainedSolver::solve(SparseMatrixd& a, Eigen::VectorXd& b, const Eigen::VectorXd* held,
                              Eigen::VectorXd& x) {
  if (held != nullptr) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(size_);
    for (Eigen::Index i = 0; i < size_; ++i)
      if (constrained_[static_cast<std::size_t>(i)]) u[i] = (*held)[i];
    b -= a * u;
    for (Eigen::Index i = 0; i < size_; ++i)
      if (constrained_[static_cast<std::size_t>(i)]) b[i] = u[i];
  } else {
    for (Eigen::Index i = 0; i < size_; ++i)
      if (constrained_[static_cast<std::size_t>(i)]) b[i] = 0.0;
  }
  double* values = a.valuePtr();
  for (Eigen::Index i : zeroed_) values[i] = 0.0;
  for (Eigen::Index i : unit_) values[i] = 1.0;
  ldlt_.factorize(a);
  if (ldlt_.info() != Eigen::Success) return false;
  // positive definite: every pivot of D positive
  if (!(ldlt_.vectorD().minCoeff() > 0.0)) return false;
  x = ldlt_.solve(b);
  return x.allFinite();
}

bool ConstrainedSolver::resolve(Eigen::VectorXd b, Eigen::VectorXd& x) {
  for (Eigen::Index i = 0; i < size_; ++i)
    if (constrained_[static_cast<std::size_t>(i)]) b[i] = 0.0;
  x = ldlt_.solve(b);
  return x.allFinite();
}

}  // namespace hapto::engine
