// constrained_pcg.cpp: block-Jacobi preconditioned conjugate gradients with held entries.
#include "hapto/engine/soft/constrained_pcg.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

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
  block_inverse_.assign(static_cast<std::size_t>(nodes), Eigen::Matrix3d::Identity());
  free_ = Eigen::VectorXd::Ones(size_);
  r_ = z_ = p_ = q_ = Eigen::VectorXd::Zero(size_);
}

void ConstrainedPcg::set_constrained(const std::vector<bool>& constrained) {
  HAPTO_ASSERT(constrained.size() == static_cast<std::size_t>(size_),
               "one flag per degree of freedom, after prepare");
  for (Eigen::Index i = 0; i < size_; ++i)
    free_[i] = constrained[static_cast<std::size_t>(i)] ? 0.0 : 1.0;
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

void ConstrainedPcg::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const noexcept {
  for (std::size_t node = 0; node < block_inverse_.size(); ++node) {
    const Eigen::Index i = static_cast<Eigen::Index>(3 * node);
    z.segment<3>(i).noalias() = block_inverse_[node] * r.segment<3>(i);
  }
  z.array() *= free_.array();
}

PcgResult ConstrainedPcg::solve(const SparseMatrixd& a, const Eigen::VectorXd& b,
                                Eigen::VectorXd& x, const PcgDef& def) noexcept {
  PcgResult out;
  if (a.rows() != size_ || b.size() != size_ || x.size() != size_) return out;
  if (!invert_blocks(a)) return out;
  x.array() *= free_.array();
  // r = b - A x on the free entries (x is 0 on the held ones, so they add nothing)
  q_.noalias() = a * x;
  r_ = (b - q_).cwiseProduct(free_);
  const double b_norm = b.cwiseProduct(free_).norm();
  if (!std::isfinite(b_norm) || !r_.allFinite()) return out;
  if (b_norm == 0.0) {
    x.setZero();
    out.converged = true;
    return out;
  }
  const double goal = def.tolerance * b_norm;
  double r_norm = r_.norm();
  precondition(r_, z_);
  p_ = z_;
  double rz = r_.dot(z_);
  while (r_norm > goal && out.iterations < def.max_iterations) {
    // (A is symmetric: A^T p reads each stored column once and writes one entry, where
    // A p would scatter into q)
    q_.noalias() = a.transpose() * p_;
    q_.array() *= free_.array();
    const double pq = p_.dot(q_);
    if (!(pq > 0.0) || !std::isfinite(pq)) break;  // not positive definite, or not finite
    const double alpha = rz / pq;
    x.noalias() += alpha * p_;
    r_.noalias() -= alpha * q_;
    r_norm = r_.norm();
    ++out.iterations;
    precondition(r_, z_);
    const double rz_next = r_.dot(z_);
    p_ = z_ + (rz_next / rz) * p_;
    rz = rz_next;
  }
  out.relative_residual = r_norm / b_norm;
  out.converged = r_norm <= goal && x.allFinite();
  return out;
}

}  // namespace hapto::engine
