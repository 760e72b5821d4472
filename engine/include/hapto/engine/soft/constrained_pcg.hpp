// constrained_pcg.hpp: A x = b by conjugate gradients, some degrees of freedom held at 0.
//
//   ConstrainedPcg pcg;
//   pcg.prepare(pattern);                  // once: the diagonal blocks' places
//   pcg.set_constrained(flags);            // the held degrees of freedom
//   PcgResult r = pcg.solve(a, b, x);      // x warm-starts the iteration
//
// The soft body's step matrix (1 + h alpha) M + (h^2 + h beta) K is the mass matrix plus a
// small multiple of the stiffness at tissue moduli and millisecond steps, so its condition
// number is near 1 and a preconditioned CG started from the last velocity converges in a
// few products with A, where a factorization per step costs hundreds of them
// (docs/soft.md, BENCHMARKS.md). The preconditioner is block Jacobi: the inverse of each
// node's 3 x 3 diagonal block. Held rows and columns are left out of the iteration (x, r,
// the search direction and the preconditioned residual are 0 there). No allocation after
// prepare(); solve() never throws.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace hapto::engine {

struct PcgDef {
  double tolerance = 1e-6;    // stop when |r| <= tolerance |b| (b's held entries zero)
  int max_iterations = 2000;  // then converged = false
};

struct PcgResult {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0.0;  // |r| / |b| at the end
};

class ConstrainedPcg {
 public:
  using SparseMatrixd = Eigen::SparseMatrix<double>;

  // the places of every node's diagonal 3 x 3 block in pattern's values (rows in
  // consecutive triples, one per node), and the work vectors
  void prepare(const SparseMatrixd& pattern);
  // which degrees of freedom are held at 0 (one flag per row)
  void set_constrained(const std::vector<bool>& constrained);
  // A x = b on the free degrees of freedom, from x; x's held entries are set to 0. A must
  // have the prepared pattern and be symmetric positive definite on the free ones; a
  // breakdown (A not so, or a non-finite value) ends it with converged = false
  PcgResult solve(const SparseMatrixd& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                  const PcgDef& def = {}) noexcept;

 private:
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const noexcept;
  bool invert_blocks(const SparseMatrixd& a) noexcept;

  Eigen::Index size_ = 0;
  std::vector<Eigen::Index> block_places_;      // 9 per node, column-major in the block
  std::vector<Eigen::Matrix3d> block_inverse_;  // per node
  Eigen::VectorXd free_;                        // 1 on free degrees of freedom, 0 on held
  Eigen::VectorXd r_, z_, p_, q_;
};

}  // namespace hapto::engine
