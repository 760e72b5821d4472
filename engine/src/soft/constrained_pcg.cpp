// constrained_pcg.cpp: preconditioned conjugate gradients with held entries and normals.
#include "hapto/engine/soft/constrained_pcg.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Cholesky>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

namespace {

// the product by node blocks up to this many nodes, Eigen's above (measured per CG
// iteration, bench_soft's block-Jacobi rows: 2,100 nodes 0.08 against 0.13 ms, 6,076 nodes
// 0.25 against 0.39 ms, 18,900 nodes 2.1 against 1.4 ms: once A is far larger than the
// cache, Eigen's one stream through the values beats the node's three)
constexpr Eigen::Index kNodeBlockProductMaxNodes = 10000;

ConstrainedPcg::Block3f to_block3f(const Eigen::Matrix3d& m) noexcept {
  ConstrainedPcg::Block3f b;
  for (int i = 0; i < 9; ++i) b.m[i] = static_cast<float>(m.data()[i]);
  return b;
}

}  // namespace

void ConstrainedPcg::prepare(const SparseMatrixd& pattern) {
  HAPTO_ASSERT(pattern.rows() == pattern.cols() && pattern.rows() % 3 == 0,
               "a square pattern of whole nodes");
  HAPTO_ASSERT(pattern.isCompressed(), "a compressed pattern");
  size_ = pattern.rows();
  const Eigen::Index nodes = size_ / 3;
  block_places_.assign(static_cast<std::size_t>(9 * nodes), -1);
  const int* outer = pattern.outerIndexPtr();
  const int* inner = pattern.innerIndexPtr();
  for (Eigen::Index col = 0; col < size_; ++col) {
    const Eigen::Index node = col / 3;
    for (int i = outer[col]; i < outer[col + 1]; ++i) {
      const Eigen::Index row = inner[i];
      if (row / 3 != node) continue;
      block_places_[static_cast<std::size_t>(9 * node + 3 * (col % 3) + row % 3)] = i;
    }
  }
  for (Eigen::Index place : block_places_)
    HAPTO_ASSERT(place >= 0, "every node's diagonal block is in the pattern");
  // by node blocks: columns 3J, 3J + 1, 3J + 2 hold the same rows, each row node's three
  // rows in a row
  node_blocks_ = true;
  for (Eigen::Index j = 0; j < nodes && node_blocks_; ++j) {
    const int first = outer[3 * j], count = outer[3 * j + 1] - first;
    if (count % 3 != 0) node_blocks_ = false;
    for (int c = 1; c < 3 && node_blocks_; ++c)
      if (outer[3 * j + c + 1] - outer[3 * j + c] != count) node_blocks_ = false;
    for (int k = 0; k < count && node_blocks_; ++k) {
      const int row = inner[first + k];
      if (row % 3 != k % 3 || row - k % 3 != inner[first + k - k % 3]) node_blocks_ = false;
      for (int c = 1; c < 3 && node_blocks_; ++c)
        if (inner[outer[3 * j + c] + k] != row) node_blocks_ = false;
    }
  }
  block_inverse_.assign(static_cast<std::size_t>(nodes), Eigen::Matrix3d::Identity());
  free_ = Eigen::VectorXd::Ones(size_);
  for (Column& c : columns_) c.r = c.z = c.p = c.q = c.t = Eigen::VectorXd::Zero(size_);
  normal_nodes_.reserve(static_cast<std::size_t>(nodes));
  normals_.reserve(static_cast<std::size_t>(nodes));
  held_a_ = pattern;
  analysed_ = factored_ = false;
  held_off_.clear();
  held_diag_.clear();
}

void ConstrainedPcg::set_constrained(const std::vector<bool>& constrained) {
  HAPTO_ASSERT(constrained.size() == static_cast<std::size_t>(size_),
               "one flag per degree of freedom, after prepare");
  for (Eigen::Index i = 0; i < size_; ++i)
    free_[i] = constrained[static_cast<std::size_t>(i)] ? 0.0 : 1.0;
  held_off_.clear();
  held_diag_.clear();
  const int* outer = held_a_.outerIndexPtr();
  const int* inner = held_a_.innerIndexPtr();
  for (Eigen::Index col = 0; col < size_; ++col)
    for (int i = outer[col]; i < outer[col + 1]; ++i) {
      const Eigen::Index row = inner[i];
      if (free_[row] != 0.0 && free_[col] != 0.0) continue;
      (row == col ? held_diag_ : held_off_).push_back(i);
    }
  factored_ = false;  // made for other held rows
}

void ConstrainedPcg::set_normals(const std::vector<std::uint32_t>& nodes,
                                 const std::vector<Eigen::Vector3d>& normals) noexcept {
  normal_nodes_.clear();
  normals_.clear();
  const std::size_t n = std::min(nodes.size(), normals.size());
  for (std::size_t k = 0; k < n && k < normal_nodes_.capacity(); ++k) {
    if (3 * static_cast<Eigen::Index>(nodes[k]) >= size_) continue;
    normal_nodes_.push_back(nodes[k]);
    normals_.push_back(normals[k]);
  }
}

void ConstrainedPcg::filter(Eigen::VectorXd& v) const noexcept {
  v.array() *= free_.array();
  for (std::size_t k = 0; k < normal_nodes_.size(); ++k) {
    auto s = v.segment<3>(3 * static_cast<Eigen::Index>(normal_nodes_[k]));
    s -= normals_[k] * normals_[k].dot(s);
  }
}

namespace {

// q_c = A p_c for C columns by node blocks, one pass over A; pq[c] = p_c . q_c. Each
// column's arithmetic is what one column alone does, in the same order (bit for bit)
template <int C>
void node_block_product(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd* const* p,
                        Eigen::VectorXd* const* q, double* pq) noexcept {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  const double* pv[C];
  double* qv[C];
  for (int c = 0; c < C; ++c) {
    pv[c] = p[c]->data();
    qv[c] = q[c]->data();
    pq[c] = 0.0;
  }
  const Eigen::Index nodes = a.rows() / 3;
  for (Eigen::Index j = 0; j < nodes; ++j) {
    const int first = outer[3 * j], count = outer[3 * j + 1] - first;
    const double* c0 = values + first;
    const double* c1 = values + outer[3 * j + 1];
    const double* c2 = values + outer[3 * j + 2];
    const int* rows = inner + first;
    double s[C][3] = {};
    for (int k = 0; k < count; k += 3)
      for (int c = 0; c < C; ++c) {
        const double* pk = pv[c] + rows[k];
        s[c][0] += c0[k] * pk[0] + c0[k + 1] * pk[1] + c0[k + 2] * pk[2];
        s[c][1] += c1[k] * pk[0] + c1[k + 1] * pk[1] + c1[k + 2] * pk[2];
        s[c][2] += c2[k] * pk[0] + c2[k + 1] * pk[1] + c2[k + 2] * pk[2];
      }
    for (int c = 0; c < C; ++c) {
      qv[c][3 * j] = s[c][0];
      qv[c][3 * j + 1] = s[c][1];
      qv[c][3 * j + 2] = s[c][2];
      pq[c] += pv[c][3 * j] * s[c][0] + pv[c][3 * j + 1] * s[c][1] + pv[c][3 * j + 2] * s[c][2];
    }
  }
}

}  // namespace

void ConstrainedPcg::product(const SparseMatrixd& a, const Eigen::VectorXd* const* p,
                             Eigen::VectorXd* const* q, int count, double* pq) const noexcept {
  if (!node_blocks_ || size_ > 3 * kNodeBlockProductMaxNodes) {
    for (int c = 0; c < count; ++c) {
      // (A is symmetric: A^T p reads each stored column once and writes one entry, where
      // A p would scatter into q)
      q[c]->noalias() = a.transpose() * *p[c];
      pq[c] = p[c]->dot(*q[c]);
    }
    return;
  }
  switch (count) {
    case 0:
      return;
    case 1:
      return node_block_product<1>(a, p, q, pq);
    case 2:
      return node_block_product<2>(a, p, q, pq);
    default:
      return node_block_product<3>(a, p, q, pq);
  }
}

bool ConstrainedPcg::factor(const SparseMatrixd& a) noexcept {
  factored_ = false;
  if (a.rows() != size_ || a.nonZeros() != held_a_.nonZeros()) return false;
  try {
    std::copy(a.valuePtr(), a.valuePtr() + a.nonZeros(), held_a_.valuePtr());
    double* values = held_a_.valuePtr();
    for (Eigen::Index i : held_off_) values[i] = 0.0;
    for (Eigen::Index i : held_diag_) values[i] = 1.0;
    if (!analysed_) {
      ic_.analyzePattern(held_a_);
      analysed_ = true;
    }
    ic_.factorize(held_a_);
    factored_ = ic_.info() == Eigen::Success && ic_.matrixL().coeffs().allFinite();
    if (factored_) block_factor();
    if (factored_) factor_coarse();
  } catch (...) {
    factored_ = false;  // out of memory: block Jacobi
  }
  return factored_;
}

void ConstrainedPcg::set_coarse_groups(const Eigen::VectorXd& positions, double size_m) {
  const Eigen::Index nodes = positions.size() / 3;
  group_.assign(static_cast<std::size_t>(nodes), -1);
  groups_ = 0;
  coarse_ = false;
  if (!(size_m > 0.0) || !std::isfinite(size_m) || nodes == 0 || nodes * 3 != size_) return;
  Eigen::Vector3d lo = positions.segment<3>(0);
  for (Eigen::Index n = 0; n < nodes; ++n) lo = lo.cwiseMin(positions.segment<3>(3 * n));
  std::map<std::array<long, 3>, int> index;
  for (Eigen::Index n = 0; n < nodes; ++n) {
    const Eigen::Vector3d c = (positions.segment<3>(3 * n) - lo) / size_m;
    const std::array<long, 3> key = {static_cast<long>(c.x()), static_cast<long>(c.y()),
                                     static_cast<long>(c.z())};
    const auto it = index.emplace(key, static_cast<int>(index.size())).first;
    group_[static_cast<std::size_t>(n)] = it->second;
  }
  if (index.size() > static_cast<std::size_t>(kMaxCoarseGroups)) {
    group_.clear();  // (its dense factor would cost more than it saves)
    return;
  }
  groups_ = static_cast<int>(index.size());
  coarse_r_ = Eigen::VectorXd::Zero(3 * groups_);
}

void ConstrainedPcg::factor_coarse() {
  coarse_ = false;
  if (groups_ == 0) return;
  // A_c = P^T F A F P, P: each free node moves with its group's translation
  Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(3 * groups_, 3 * groups_);
  const int* outer = held_a_.outerIndexPtr();
  const int* inner = held_a_.innerIndexPtr();
  const double* values = held_a_.valuePtr();
  for (Eigen::Index col = 0; col < size_; ++col) {
    if (free_[col] == 0.0) continue;
    const int gc = group_[static_cast<std::size_t>(col / 3)];
    for (int i = outer[col]; i < outer[col + 1]; ++i) {
      const Eigen::Index row = inner[i];
      if (free_[row] == 0.0) continue;
      ac(3 * group_[static_cast<std::size_t>(row / 3)] + row % 3, 3 * gc + col % 3) += values[i];
    }
  }
  for (Eigen::Index i = 0; i < ac.rows(); ++i)
    if (ac(i, i) == 0.0) ac(i, i) = 1.0;  // a group of held nodes only
  coarse_llt_.compute(ac);
  coarse_ = coarse_llt_.info() == Eigen::Success;
}

double ConstrainedPcg::add_coarse(const Eigen::VectorXd& r, Eigen::VectorXd& z) noexcept {
  coarse_r_.setZero();
  const Eigen::Index nodes = size_ / 3;
  for (Eigen::Index n = 0; n < nodes; ++n)
    coarse_r_.segment<3>(3 * group_[static_cast<std::size_t>(n)]) += r.segment<3>(3 * n);
  const double* f = free_.data();
  coarse_llt_.solveInPlace(coarse_r_);  // (now the coarse correction)
  double dot = 0.0;
  for (Eigen::Index n = 0; n < nodes; ++n) {
    const auto c = coarse_r_.segment<3>(3 * group_[static_cast<std::size_t>(n)]);
    for (int k = 0; k < 3; ++k) {
      const double dz = f[3 * n + k] * c[k];
      z[3 * n + k] += dz;
      dot += r[3 * n + k] * dz;
    }
  }
  return dot;
}

bool ConstrainedPcg::invert_blocks(const SparseMatrixd& a) noexcept {
  const double* values = a.valuePtr();
  for (std::size_t node = 0; node < block_inverse_.size(); ++node) {
    Eigen::Matrix3d block;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) {
        const Eigen::Index i = static_cast<Eigen::Index>(3 * node) + r;
        const Eigen::Index j = static_cast<Eigen::Index>(3 * node) + c;
        // a held row or column: the identity's entry, so the block stays invertible
        block(r, c) = free_[i] != 0.0 && free_[j] != 0.0
                          ? values[block_places_[9 * node + 3 * c + r]]
                          : (r == c ? 1.0 : 0.0);
      }
    // (Cholesky: scale-free, and it says whether the block is positive definite, as the
    // diagonal blocks of a positive definite matrix are)
    const Eigen::LLT<Eigen::Matrix3d> llt(block);
    if (llt.info() != Eigen::Success) return false;
    block_inverse_[node] = llt.solve(Eigen::Matrix3d::Identity());
    if (!block_inverse_[node].allFinite()) return false;
  }
  return true;
}

void ConstrainedPcg::block_factor() {
  const SparseMatrixd& l = ic_.matrixL();
  const int nodes = static_cast<int>(size_ / 3);
  diagonal_inverse_.assign(static_cast<std::size_t>(nodes), Block3f{});
  below_.clear();
  below_row_.clear();
  below_start_.assign(static_cast<std::size_t>(nodes) + 1, 0);
  slot_.assign(static_cast<std::size_t>(nodes), -1);
  std::vector<Eigen::Matrix3d> column;  // this node column's blocks, in double
  const int* outer = l.outerIndexPtr();
  const int* inner = l.innerIndexPtr();
  const double* values = l.valuePtr();
  for (int j = 0; j < nodes; ++j) {
    const std::size_t first = below_row_.size();
    column.clear();
    Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 3; ++c) {
      const int col = 3 * j + c;
      for (int k = outer[col]; k < outer[col + 1]; ++k) {
        const int node = inner[k] / 3, r = inner[k] % 3;
        if (node == j) {
          d(r, c) = values[k];
          continue;
        }
        int& at = slot_[static_cast<std::size_t>(node)];
        if (at < 0) {
          at = static_cast<int>(column.size());
          column.push_back(Eigen::Matrix3d::Zero());
          below_row_.push_back(node);
        }
        column[static_cast<std::size_t>(at)](r, c) = values[k];
      }
    }
    for (std::size_t k = first; k < below_row_.size(); ++k)
      slot_[static_cast<std::size_t>(below_row_[k])] = -1;
    for (const Eigen::Matrix3d& b : column) below_.push_back(to_block3f(b));
    below_start_[static_cast<std::size_t>(j) + 1] = static_cast<int>(below_.size());
    diagonal_inverse_[static_cast<std::size_t>(j)] =
        to_block3f(d.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity()));
  }
}

namespace {

// z_c <- L^-T L^-1 z_c for C columns, one pass over the blocks each way; each column's
// arithmetic is what one column alone does (bit for bit). The blocks are in single
// precision (half the bytes, and each solve streams them twice); the arithmetic stays
// double, and both sweeps use the same blocks, so the preconditioner is still the
// symmetric (L L^T)^-1 of the rounded factor
template <int C>
void node_block_solve(const std::vector<ConstrainedPcg::Block3f>& diagonal_inverse,
                      const std::vector<ConstrainedPcg::Block3f>& below,
                      const std::vector<int>& below_start, const std::vector<int>& below_row,
                      Eigen::VectorXd* const* z) noexcept {
  const int nodes = static_cast<int>(diagonal_inverse.size());
  double* y[C];
  for (int c = 0; c < C; ++c) y[c] = z[c]->data();
  for (int j = 0; j < nodes; ++j) {  // L y = z, by columns
    const float* d = diagonal_inverse[static_cast<std::size_t>(j)].m;
    double yj[C][3];
    for (int c = 0; c < C; ++c) {
      double* v = y[c] + 3 * j;
      yj[c][0] = d[0] * v[0] + d[3] * v[1] + d[6] * v[2];
      yj[c][1] = d[1] * v[0] + d[4] * v[1] + d[7] * v[2];
      yj[c][2] = d[2] * v[0] + d[5] * v[1] + d[8] * v[2];
      v[0] = yj[c][0];
      v[1] = yj[c][1];
      v[2] = yj[c][2];
    }
    const int end = below_start[static_cast<std::size_t>(j) + 1];
    for (int k = below_start[static_cast<std::size_t>(j)]; k < end; ++k) {
      const float* b = below[static_cast<std::size_t>(k)].m;
      const int row = 3 * below_row[static_cast<std::size_t>(k)];
      for (int c = 0; c < C; ++c) {
        double* yr = y[c] + row;
        yr[0] -= b[0] * yj[c][0] + b[3] * yj[c][1] + b[6] * yj[c][2];
        yr[1] -= b[1] * yj[c][0] + b[4] * yj[c][1] + b[7] * yj[c][2];
        yr[2] -= b[2] * yj[c][0] + b[5] * yj[c][1] + b[8] * yj[c][2];
      }
    }
  }
  for (int j = nodes - 1; j >= 0; --j) {  // L^T z = y, by the same columns
    double yj[C][3];
    for (int c = 0; c < C; ++c)
      for (int i = 0; i < 3; ++i) yj[c][i] = y[c][3 * j + i];
    const int end = below_start[static_cast<std::size_t>(j) + 1];
    for (int k = below_start[static_cast<std::size_t>(j)]; k < end; ++k) {
      const float* b = below[static_cast<std::size_t>(k)].m;
      const int row = 3 * below_row[static_cast<std::size_t>(k)];
      for (int c = 0; c < C; ++c) {
        const double* yr = y[c] + row;
        yj[c][0] -= b[0] * yr[0] + b[1] * yr[1] + b[2] * yr[2];
        yj[c][1] -= b[3] * yr[0] + b[4] * yr[1] + b[5] * yr[2];
        yj[c][2] -= b[6] * yr[0] + b[7] * yr[1] + b[8] * yr[2];
      }
    }
    const float* d = diagonal_inverse[static_cast<std::size_t>(j)].m;  // D^-T
    for (int c = 0; c < C; ++c) {
      double* v = y[c] + 3 * j;
      v[0] = d[0] * yj[c][0] + d[1] * yj[c][1] + d[2] * yj[c][2];
      v[1] = d[3] * yj[c][0] + d[4] * yj[c][1] + d[5] * yj[c][2];
      v[2] = d[6] * yj[c][0] + d[7] * yj[c][1] + d[8] * yj[c][2];
    }
  }
}

}  // namespace

void ConstrainedPcg::block_solve(Eigen::VectorXd* const* z, int count) const noexcept {
  switch (count) {
    case 0:
      return;
    case 1:
      return node_block_solve<1>(diagonal_inverse_, below_, below_start_, below_row_, z);
    case 2:
      return node_block_solve<2>(diagonal_inverse_, below_, below_start_, below_row_, z);
    default:
      return node_block_solve<3>(diagonal_inverse_, below_, below_start_, below_row_, z);
  }
}

void ConstrainedPcg::precondition(Column* const* columns, int count, bool ic, double* rz) noexcept {
  const Eigen::Index n = size_;
  const double* f = free_.data();
  if (ic) {
    // z = S L^-T L^-1 S r, Eigen's IncompleteCholesky::solve by node blocks and without its
    // temporaries (natural ordering: no permutation), the held entries then set to 0
    const double* scale = ic_.scalingS().data();
    Eigen::VectorXd* z[kMaxColumns] = {};
    for (int c = 0; c < count; ++c) {
      const double* rv = columns[c]->r.data();
      double* zv = columns[c]->z.data();
      for (Eigen::Index i = 0; i < n; ++i) zv[i] = scale[i] * rv[i];
      z[c] = &columns[c]->z;
    }
    block_solve(z, count);
    for (int c = 0; c < count; ++c) {
      const double* rv = columns[c]->r.data();
      double* zv = columns[c]->z.data();
      double dot = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        zv[i] *= scale[i] * f[i];
        dot += rv[i] * zv[i];
      }
      rz[c] = dot;
      if (coarse_) rz[c] += add_coarse(columns[c]->r, columns[c]->z);
    }
  } else {
    for (int c = 0; c < count; ++c) {
      const Eigen::VectorXd& r = columns[c]->r;
      Eigen::VectorXd& z = columns[c]->z;
      double dot = 0.0;
      for (std::size_t node = 0; node < block_inverse_.size(); ++node) {
        const Eigen::Index i = static_cast<Eigen::Index>(3 * node);
        z.segment<3>(i).noalias() = block_inverse_[node] * r.segment<3>(i);
        for (Eigen::Index k = i; k < i + 3; ++k) {
          z[k] *= f[k];
          dot += r[k] * z[k];
        }
      }
      rz[c] = dot;
    }
  }
  // the normals last: r has no part along them, so r . z is as it was
  for (int c = 0; c < count; ++c)
    for (std::size_t k = 0; k < normal_nodes_.size(); ++k) {
      auto s = columns[c]->z.segment<3>(3 * static_cast<Eigen::Index>(normal_nodes_[k]));
      s -= normals_[k] * normals_[k].dot(s);
    }
}

double ConstrainedPcg::update(Column& column, double alpha, Eigen::VectorXd& x) noexcept {
  // x += alpha p, r -= alpha F q (F: the filter; p is already in its range), and |r|^2
  const Eigen::Index n = size_;
  const double* f = free_.data();
  const double* pv = column.p.data();
  const double* qv = column.q.data();
  double* xv = x.data();
  double* rv = column.r.data();
  double rr = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    xv[i] += alpha * pv[i];
    rv[i] -= alpha * f[i] * qv[i];
    rr += rv[i] * rv[i];
  }
  for (std::size_t k = 0; k < normal_nodes_.size(); ++k) {
    auto s = column.r.segment<3>(3 * static_cast<Eigen::Index>(normal_nodes_[k]));
    const double before = s.squaredNorm();
    s -= normals_[k] * normals_[k].dot(s);
    rr += s.squaredNorm() - before;
  }
  return std::sqrt(std::max(0.0, rr));
}

PcgResult ConstrainedPcg::solve(const SparseMatrixd& a, const Eigen::VectorXd& b,
                                Eigen::VectorXd& x, const PcgDef& def) noexcept {
  const Eigen::VectorXd* bs[1] = {&b};
  Eigen::VectorXd* xs[1] = {&x};
  PcgResult out;
  solve(a, bs, xs, 1, def, &out);
  return out;
}

void ConstrainedPcg::solve(const SparseMatrixd& a, const Eigen::VectorXd* const* b,
                           Eigen::VectorXd* const* x, int count, const PcgDef& def,
                           PcgResult* out) noexcept {
  for (int c = 0; c < count; ++c) out[c] = PcgResult{};
  if (count < 1 || count > kMaxColumns || a.rows() != size_) return;
  for (int c = 0; c < count; ++c)
    if (b[c]->size() != size_ || x[c]->size() != size_) return;
  const bool ic = factored_ && def.preconditioner == PcgPreconditioner::incomplete_cholesky;
  if (!ic && !invert_blocks(a)) return;
  // each column: r = b - A x on the free entries (x is 0 on the held ones, so they add
  // nothing), and its goal; the ones not done yet stay in `live`
  double goal[kMaxColumns] = {}, b_norm[kMaxColumns] = {}, r_norm[kMaxColumns] = {};
  double rz[kMaxColumns] = {};
  double dots[kMaxColumns] = {};
  bool started[kMaxColumns] = {};
  int live_index[kMaxColumns] = {}, live = 0;
  Column* cols[kMaxColumns] = {};
  const Eigen::VectorXd* in[kMaxColumns] = {};
  Eigen::VectorXd* result[kMaxColumns] = {};
  for (int c = 0; c < count; ++c) {
    filter(*x[c]);
    in[c] = x[c];
    result[c] = &columns_[static_cast<std::size_t>(c)].q;
  }
  product(a, in, result, count, dots);
  for (int c = 0; c < count; ++c) {
    Column& col = columns_[static_cast<std::size_t>(c)];
    col.r = *b[c] - col.q;
    filter(col.r);
    col.t = *b[c];
    filter(col.t);
    b_norm[c] = col.t.norm();
    if (!std::isfinite(b_norm[c]) || !col.r.allFinite()) continue;
    if (b_norm[c] == 0.0) {
      x[c]->setZero();
      out[c].converged = true;
      continue;
    }
    goal[c] = def.tolerance * b_norm[c];
    r_norm[c] = col.r.norm();
    started[c] = true;
    live_index[live++] = c;
  }
  // the first search directions
  for (int k = 0; k < live; ++k) cols[k] = &columns_[static_cast<std::size_t>(live_index[k])];
  precondition(cols, live, ic, dots);
  for (int k = 0; k < live; ++k) {
    rz[live_index[k]] = dots[k];
    cols[k]->p = cols[k]->z;
  }
  // (a column leaves when it converges, breaks down or runs out of iterations: the others
  // go on as they would alone)
  const auto keep = [&](auto still) {
    int kept = 0;
    for (int k = 0; k < live; ++k)
      if (still(live_index[k])) live_index[kept++] = live_index[k];
    live = kept;
    for (int k = 0; k < live; ++k) cols[k] = &columns_[static_cast<std::size_t>(live_index[k])];
  };
  keep([&](int c) { return r_norm[c] > goal[c] && out[c].iterations < def.max_iterations; });
  while (live > 0) {
    // (p is in the filter's range, so p . F A p = p . A p: q is filtered in update())
    for (int k = 0; k < live; ++k) {
      in[k] = &cols[k]->p;
      result[k] = &cols[k]->q;
    }
    product(a, in, result, live, dots);
    bool broke[kMaxColumns] = {};
    for (int k = 0; k < live; ++k) {
      const int c = live_index[k];
      const double pq = dots[k];
      if (!(pq > 0.0) || !std::isfinite(pq)) {  // not positive definite, or not finite
        broke[c] = true;
        continue;
      }
      r_norm[c] = update(*cols[k], rz[c] / pq, *x[c]);
      ++out[c].iterations;
    }
    keep([&](int c) { return !broke[c] && r_norm[c] > goal[c]; });
    if (live == 0) break;
    precondition(cols, live, ic, dots);
    for (int k = 0; k < live; ++k) {
      const int c = live_index[k];
      const double beta = dots[k] / rz[c];
      cols[k]->p = cols[k]->z + beta * cols[k]->p;
      rz[c] = dots[k];
    }
    keep([&](int c) { return out[c].iterations < def.max_iterations; });
  }
  for (int c = 0; c < count; ++c) {
    if (!started[c]) continue;
    out[c].relative_residual = r_norm[c] / b_norm[c];
    out[c].converged = r_norm[c] <= goal[c] && x[c]->allFinite();
  }
}

}  // namespace hapto::engine
