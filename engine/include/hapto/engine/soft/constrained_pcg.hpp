// constrained_pcg.hpp: A x = b by conjugate gradients, some degrees of freedom held at 0.
//
//   ConstrainedPcg pcg;
//   pcg.prepare(pattern);                  // once: the diagonal blocks' places
//   pcg.set_constrained(flags);            // the held degrees of freedom
//   pcg.factor(a);                         // optional: an incomplete Cholesky of A, kept
//   PcgResult r = pcg.solve(a, b, x);      // x warm-starts the iteration
//
// The soft body's step matrix (1 + h alpha) M + (h^2 + h beta) K is the mass matrix plus a
// small multiple of the stiffness at tissue moduli and millisecond steps, so a
// preconditioned CG started from the last velocity converges in a few products with A,
// where a factorization per step costs hundreds of them (docs/soft.md, BENCHMARKS.md).
// The preconditioner is an incomplete Cholesky factor of a step matrix (Eigen's, on A's
// own pattern in the nodes' order) when factor() made one and the def asks for it, kept
// across solves while A drifts (its rotations) and refreshed by the caller; otherwise
// block Jacobi, the inverse of each node's 3 x 3 diagonal block. Held rows and columns
// are left out of the iteration (x, r, the search direction and the preconditioned
// residual are 0 there), and so is the normal component of each node given a normal
// (set_normals: a node sliding on a surface, docs/soft.md, Contact). No allocation in
// solve(); solve() never throws.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

namespace hapto::engine {

enum class PcgPreconditioner : std::uint8_t {
  incomplete_cholesky,  // the kept factor when there is one (the default), else block Jacobi
  block_jacobi,         // each node's 3 x 3 diagonal block, from A itself at every solve
};

struct PcgDef {
  double tolerance = 1e-6;    // stop when |r| <= tolerance |b| (b's held entries zero)
  int max_iterations = 2000;  // then converged = false
  PcgPreconditioner preconditioner = PcgPreconditioner::incomplete_cholesky;
  // SoftBody: the factor is refreshed after this many steps, when the step or the held
  // nodes change, or when a solve takes over twice the iterations of the first one on it
  int refresh_steps = 500;
  // SoftBody: above this many nodes block Jacobi all the same (measured, BENCHMARKS.md: the
  // factor's solves cost more than the iterations they save once it outgrows the cache,
  // 30k elements at 10 kPa)
  int incomplete_cholesky_max_nodes = 4000;
  // SoftBody: the factor's coarse correction (a two-level preconditioner, docs/soft.md):
  // the nodes grouped in cubes of this many cells, each group's translations; 0: none.
  // Measured (BENCHMARKS.md): at 3 cells the iterations at 1 MPa halve
  double coarse_group_cells = 3.0;
};

struct PcgResult {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0.0;  // |r| / |b| at the end
};

class ConstrainedPcg {
 public:
  using SparseMatrixd = Eigen::SparseMatrix<double>;
  struct Block3f {  // a 3 x 3 block of the factor, column-major, in single precision
    float m[9] = {};
  };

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
  // up to kMaxColumns systems A x_c = b_c at once, each exactly as solve() would do it alone
  // (bit for bit), in one pass over A and the factor per iteration for all: out[c] each
  static constexpr int kMaxColumns = 3;
  void solve(const SparseMatrixd& a, const Eigen::VectorXd* const* b, Eigen::VectorXd* const* x,
             int count, const PcgDef& def, PcgResult* out) noexcept;

  // the incomplete Cholesky factor of a (the prepared pattern; held rows and columns taken
  // as the identity's) that solve() preconditions with from now on; false (and no factor:
  // block Jacobi) when it fails. Allocates; never throws
  bool factor(const SparseMatrixd& a) noexcept;
  bool factored() const noexcept { return factored_; }
  // a coarse space for a two-level preconditioner beside the factor: the nodes (positions,
  // 3 per node) grouped in cubes of side size_m, each group's three translations (P). With
  // each factor() the Galerkin projection P^T A P (held rows out) is made and factorized
  // (dense Cholesky), and the preconditioner becomes the factor's plus P (P^T A P)^-1 P^T
  // (additive, symmetric). size_m <= 0, or more than kMaxCoarseGroups groups: none
  static constexpr int kMaxCoarseGroups = 200;
  void set_coarse_groups(const Eigen::VectorXd& positions, double size_m);
  int coarse_groups() const noexcept { return groups_; }
  void drop_factor() noexcept { factored_ = false; }

  // the nodes whose velocity along a unit normal is held at 0 (they slide on a surface);
  // replaces the last list; at most one per node, no allocation after prepare()
  void set_normals(const std::vector<std::uint32_t>& nodes,
                   const std::vector<Eigen::Vector3d>& normals) noexcept;

 private:
  struct Column {  // one right-hand side's iteration
    Eigen::VectorXd r, z, p, q, t;
  };
  // z = F B^-1 r per column (B: the factor, or the diagonal blocks; F: the filter); r . z
  // into rz
  void precondition(Column* const* columns, int count, bool ic, double* rz) noexcept;
  // one step along p with q = A p: x += alpha p, r -= alpha F q; returns |r|
  double update(Column& column, double alpha, Eigen::VectorXd& x) noexcept;
  bool invert_blocks(const SparseMatrixd& a) noexcept;
  void filter(Eigen::VectorXd& v) const noexcept;  // held entries and normals to 0
  void block_factor();                             // ic_'s L into the node blocks
  // z_c <- L^-T L^-1 z_c for count columns
  void block_solve(Eigen::VectorXd* const* z, int count) const noexcept;
  // q_c = A p_c, pq[c] = p_c . q_c, for count columns; by node columns: a node's three
  // columns share their rows, in triples (the pattern's, checked by prepare()), so one row
  // index serves a 3 x 3 block
  void product(const SparseMatrixd& a, const Eigen::VectorXd* const* p, Eigen::VectorXd* const* q,
               int count, double* pq) const noexcept;

  Eigen::Index size_ = 0;
  std::vector<Eigen::Index> block_places_;      // 9 per node, column-major in the block
  std::vector<Eigen::Matrix3d> block_inverse_;  // per node
  Eigen::VectorXd free_;                        // 1 on free degrees of freedom, 0 on held
  std::array<Column, kMaxColumns> columns_;
  std::vector<std::uint32_t> normal_nodes_;
  std::vector<Eigen::Vector3d> normals_;
  // the incomplete factor, and A with the held rows and columns as the identity's
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>> ic_;
  // its L by 3 x 3 node blocks (a node's three columns together: a ninth of the indices, and
  // the products in registers), which precondition() solves with: per node J, the inverse
  // of its lower-triangular diagonal block, and the blocks (I, J), I > J, below it
  std::vector<Block3f> diagonal_inverse_, below_;
  std::vector<int> below_start_, below_row_;
  std::vector<int> slot_;  // factor(): per node, its block's place in the column being built
  SparseMatrixd held_a_;
  std::vector<Eigen::Index> held_off_, held_diag_;  // value places in held_a_
  bool analysed_ = false, factored_ = false;
  std::vector<int> group_;  // per node, its coarse group
  int groups_ = 0;
  bool coarse_ = false;  // the coarse operator is factorized
  Eigen::LLT<Eigen::MatrixXd> coarse_llt_;
  Eigen::VectorXd coarse_r_;
  void factor_coarse();
  double add_coarse(const Eigen::VectorXd& r, Eigen::VectorXd& z) noexcept;  // returns r . dz
  bool node_blocks_ = false;  // the pattern is by node blocks (product() may use them)
};

}  // namespace hapto::engine
