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

void ConstrainedPcg::product(const SparseMatrixd& a, const Eigen::VectorXd& p,
                             Eigen::VectorXd& q) const noexcept {
  if (!node_blocks_ || size_ > 3 * kNodeBlockProductMaxNodes) {
    // (A is symmetric: A^T p reads each stored column once and writes one entry, where
    // A p would scatter into q)
    q.noalias() = a.transpose() * p;
    return;
  }
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  const double* pv = p.data();
  const Eigen::Index nodes = size_ / 3;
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
  diagonal_inverse_.assign(static_cast<std::size_t>(nodes), Eigen::Matrix3d::Zero());
  below_.clear();
  below_row_.clear();
  below_start_.assign(static_cast<std::size_t>(nodes) + 1, 0);
  slot_.assign(static_cast<std::size_t>(nodes), -1);
  const int* outer = l.outerIndexPtr();
  const int* inner = l.innerIndexPtr();
  const double* values = l.valuePtr();
  for (int j = 0; j < nodes; ++j) {
    const std::size_t first = below_.size();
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
          at = static_cast<int>(below_.size());
          below_.push_back(Eigen::Matrix3d::Zero());
          below_row_.push_back(node);
        }
        below_[static_cast<std::size_t>(at)](r, c) = values[k];
      }
    }
    for (std::size_t k = first; k < below_.size(); ++k)
      slot_[static_cast<std::size_t>(below_row_[k])] = -1;
    below_start_[static_cast<std::size_t>(j) + 1] = static_cast<int>(below_.size());
    diagonal_inverse_[static_cast<std::size_t>(j)] =
        d.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
  }
}

void ConstrainedPcg::block_solve(Eigen::VectorXd& z) const noexcept {
  const int nodes = static_cast<int>(diagonal_inverse_.size());
  double* y = z.data();
  for (int j = 0; j < nodes; ++j) {  // L y = z, by columns
    Eigen::Map<Eigen::Vector3d> yj(y + 3 * j);
    yj = diagonal_inverse_[static_cast<std::size_t>(j)] * Eigen::Vector3d(yj);
    for (int k = below_start_[static_cast<std::size_t>(j)];
         k < below_start_[static_cast<std::size_t>(j) + 1]; ++k)
      Eigen::Map<Eigen::Vector3d>(y + 3 * below_row_[static_cast<std::size_t>(k)]).noalias() -=
          below_[static_cast<std::size_t>(k)] * yj;
  }
  for (int j = nodes - 1; j >= 0; --j) {  // L^T z = y, by the same columns
    Eigen::Vector3d yj = Eigen::Map<const Eigen::Vector3d>(y + 3 * j);
    for (int k = below_start_[static_cast<std::size_t>(j)];
         k < below_start_[static_cast<std::size_t>(j) + 1]; ++k)
      yj.noalias() -=
          below_[static_cast<std::size_t>(k)].transpose() *
          Eigen::Map<const Eigen::Vector3d>(y + 3 * below_row_[static_cast<std::size_t>(k)]);
    Eigen::Map<Eigen::Vector3d>(y + 3 * j) =
        diagonal_inverse_[static_cast<std::size_t>(j)].transpose() * yj;
  }
}

void ConstrainedPcg::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z, bool ic) noexcept {
  if (ic) {
    // z = S L^-T L^-1 S r, Eigen's IncompleteCholesky::solve by node blocks and without its
    // temporaries (natural ordering: no permutation)
    const auto& scale = ic_.scalingS();
    z = scale.cwiseProduct(r);
    block_solve(z);
    z.array() *= scale.array();
  } else {
    for (std::size_t node = 0; node < block_inverse_.size(); ++node) {
      const Eigen::Index i = static_cast<Eigen::Index>(3 * node);
      z.segment<3>(i).noalias() = block_inverse_[node] * r.segment<3>(i);
    }
  }
  filter(z);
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
  precondition(r_, z_, ic);
  p_ = z_;
  double rz = r_.dot(z_);
  while (r_norm > goal && out.iterations < def.max_iterations) {
    product(a, p_, q_);
    filter(q_);
    const double pq = p_.dot(q_);
    if (!(pq > 0.0) || !std::isfinite(pq)) break;  // not positive definite, or not finite
    const double alpha = rz / pq;
    x.noalias() += alpha * p_;
    r_.noalias() -= alpha * q_;
    r_norm = r_.norm();
    ++out.iterations;
    precondition(r_, z_, ic);
    const double rz_next = r_.dot(z_);
    p_ = z_ + (rz_next / rz) * p_;
    rz = rz_next;
  }
  out.relative_residual = r_norm / b_norm;
  out.converged = r_norm <= goal && x.allFinite();
  return out;
}

}  // namespace hapto::engine
