// constrained_pcg.cpp: preconditioned conjugate gradients with held entries and normals.
#include "hapto/engine/soft/constrained_pcg.hpp"

#include <algorithm>
#include <cmath>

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
  r_ = z_ = p_ = q_ = t_ = Eigen::VectorXd::Zero(size_);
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

double ConstrainedPcg::product(const SparseMatrixd& a, const Eigen::VectorXd& p,
                               Eigen::VectorXd& q) const noexcept {
  if (!node_blocks_ || size_ > 3 * kNodeBlockProductMaxNodes) {
    // (A is symmetric: A^T p reads each stored column once and writes one entry, where
    // A p would scatter into q)
    q.noalias() = a.transpose() * p;
    return p.dot(q);
  }
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  const double* pv = p.data();
  const Eigen::Index nodes = size_ / 3;
  double pq = 0.0;
  for (Eigen::Index j = 0; j < nodes; ++j) {
    const int first = outer[3 * j], count = outer[3 * j + 1] - first;
    const double* c0 = values + first;
    const double* c1 = values + outer[3 * j + 1];
    const double* c2 = values + outer[3 * j + 2];
    const int* rows = inner + first;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (int k = 0; k < count; k += 3) {
      const double* pk = pv + rows[k];
      s0 += c0[k] * pk[0] + c0[k + 1] * pk[1] + c0[k + 2] * pk[2];
      s1 += c1[k] * pk[0] + c1[k + 1] * pk[1] + c1[k + 2] * pk[2];
      s2 += c2[k] * pk[0] + c2[k + 1] * pk[1] + c2[k + 2] * pk[2];
    }
    q[3 * j] = s0;
    q[3 * j + 1] = s1;
    q[3 * j + 2] = s2;
    pq += pv[3 * j] * s0 + pv[3 * j + 1] * s1 + pv[3 * j + 2] * s2;
  }
  return pq;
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
  } catch (...) {
    factored_ = false;  // out of memory: block Jacobi
  }
  return factored_;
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

void ConstrainedPcg::block_solve(Eigen::VectorXd& z) const noexcept {
  // (the blocks in single precision: half the bytes, and each solve streams them twice; the
  // arithmetic stays double, and both sweeps use the same blocks, so the preconditioner is
  // still the symmetric (L L^T)^-1 of the rounded factor)
  const int nodes = static_cast<int>(diagonal_inverse_.size());
  double* y = z.data();
  for (int j = 0; j < nodes; ++j) {  // L y = z, by columns
    double* yj = y + 3 * j;
    const float* d = diagonal_inverse_[static_cast<std::size_t>(j)].m;
    const double y0 = d[0] * yj[0] + d[3] * yj[1] + d[6] * yj[2];
    const double y1 = d[1] * yj[0] + d[4] * yj[1] + d[7] * yj[2];
    const double y2 = d[2] * yj[0] + d[5] * yj[1] + d[8] * yj[2];
    yj[0] = y0;
    yj[1] = y1;
    yj[2] = y2;
    const int end = below_start_[static_cast<std::size_t>(j) + 1];
    for (int k = below_start_[static_cast<std::size_t>(j)]; k < end; ++k) {
      const float* b = below_[static_cast<std::size_t>(k)].m;
      double* yr = y + 3 * below_row_[static_cast<std::size_t>(k)];
      yr[0] -= b[0] * y0 + b[3] * y1 + b[6] * y2;
      yr[1] -= b[1] * y0 + b[4] * y1 + b[7] * y2;
      yr[2] -= b[2] * y0 + b[5] * y1 + b[8] * y2;
    }
  }
  for (int j = nodes - 1; j >= 0; --j) {  // L^T z = y, by the same columns
    double* yj = y + 3 * j;
    double y0 = yj[0], y1 = yj[1], y2 = yj[2];
    const int end = below_start_[static_cast<std::size_t>(j) + 1];
    for (int k = below_start_[static_cast<std::size_t>(j)]; k < end; ++k) {
      const float* b = below_[static_cast<std::size_t>(k)].m;
      const double* yr = y + 3 * below_row_[static_cast<std::size_t>(k)];
      y0 -= b[0] * yr[0] + b[1] * yr[1] + b[2] * yr[2];
      y1 -= b[3] * yr[0] + b[4] * yr[1] + b[5] * yr[2];
      y2 -= b[6] * yr[0] + b[7] * yr[1] + b[8] * yr[2];
    }
    const float* d = diagonal_inverse_[static_cast<std::size_t>(j)].m;  // D^-T
    yj[0] = d[0] * y0 + d[1] * y1 + d[2] * y2;
    yj[1] = d[3] * y0 + d[4] * y1 + d[5] * y2;
    yj[2] = d[6] * y0 + d[7] * y1 + d[8] * y2;
  }
}

double ConstrainedPcg::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z,
                                   bool ic) noexcept {
  const Eigen::Index n = size_;
  const double* f = free_.data();
  const double* rv = r.data();
  double* zv = z.data();
  double rz = 0.0;
  if (ic) {
    // z = S L^-T L^-1 S r, Eigen's IncompleteCholesky::solve by node blocks and without its
    // temporaries (natural ordering: no permutation), the held entries then set to 0
    const double* scale = ic_.scalingS().data();
    for (Eigen::Index i = 0; i < n; ++i) zv[i] = scale[i] * rv[i];
    block_solve(z);
    for (Eigen::Index i = 0; i < n; ++i) {
      zv[i] *= scale[i] * f[i];
      rz += rv[i] * zv[i];
    }
  } else {
    for (std::size_t node = 0; node < block_inverse_.size(); ++node) {
      const Eigen::Index i = static_cast<Eigen::Index>(3 * node);
      z.segment<3>(i).noalias() = block_inverse_[node] * r.segment<3>(i);
      for (Eigen::Index k = i; k < i + 3; ++k) {
        zv[k] *= f[k];
        rz += rv[k] * zv[k];
      }
    }
  }
  // the normals last: r has no part along them, so r . z is as it was
  for (std::size_t k = 0; k < normal_nodes_.size(); ++k) {
    auto s = z.segment<3>(3 * static_cast<Eigen::Index>(normal_nodes_[k]));
    s -= normals_[k] * normals_[k].dot(s);
  }
  return rz;
}

double ConstrainedPcg::update(double alpha, Eigen::VectorXd& x) noexcept {
  // x += alpha p, r -= alpha F q (F: the filter; p is already in its range), and |r|^2
  const Eigen::Index n = size_;
  const double* f = free_.data();
  const double* pv = p_.data();
  const double* qv = q_.data();
  double* xv = x.data();
  double* rv = r_.data();
  double rr = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    xv[i] += alpha * pv[i];
    rv[i] -= alpha * f[i] * qv[i];
    rr += rv[i] * rv[i];
  }
  for (std::size_t k = 0; k < normal_nodes_.size(); ++k) {
    auto s = r_.segment<3>(3 * static_cast<Eigen::Index>(normal_nodes_[k]));
    const double before = s.squaredNorm();
    s -= normals_[k] * normals_[k].dot(s);
    rr += s.squaredNorm() - before;
  }
  return std::sqrt(std::max(0.0, rr));
}

PcgResult ConstrainedPcg::solve(const SparseMatrixd& a, const Eigen::VectorXd& b,
                                Eigen::VectorXd& x, const PcgDef& def) noexcept {
  PcgResult out;
  if (a.rows() != size_ || b.size() != size_ || x.size() != size_) return out;
  const bool ic = factored_ && def.preconditioner == PcgPreconditioner::incomplete_cholesky;
  if (!ic && !invert_blocks(a)) return out;
  filter(x);
  // r = b - A x on the free entries (x is 0 on the held ones, so they add nothing)
  product(a, x, q_);
  r_ = b - q_;
  filter(r_);
  t_ = b;
  filter(t_);
  const double b_norm = t_.norm();
  if (!std::isfinite(b_norm) || !r_.allFinite()) return out;
  if (b_norm == 0.0) {
    x.setZero();
    out.converged = true;
    return out;
  }
  const double goal = def.tolerance * b_norm;
  double r_norm = r_.norm();
  double rz = precondition(r_, z_, ic);
  p_ = z_;
  while (r_norm > goal && out.iterations < def.max_iterations) {
    // (p is in the filter's range, so p . F A p = p . A p: q is filtered in update())
    const double pq = product(a, p_, q_);
    if (!(pq > 0.0) || !std::isfinite(pq)) break;  // not positive definite, or not finite
    const double alpha = rz / pq;
    r_norm = update(alpha, x);
    ++out.iterations;
    if (r_norm <= goal) break;
    const double rz_next = precondition(r_, z_, ic);
    const double beta = rz_next / rz;
    p_ = z_ + beta * p_;
    rz = rz_next;
  }
  out.relative_residual = r_norm / b_norm;
  out.converged = r_norm <= goal && x.allFinite();
  return out;
}

}  // namespace hapto::engine
