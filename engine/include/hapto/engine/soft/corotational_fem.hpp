// corotational_fem.hpp: linear elasticity on tetrahedra with co-rotation (docs/soft.md).
//
// Each element keeps its reference stiffness K0 (4-node: exact; 10-node: the 4-point rule,
// exact for straight edges) and a rotation R, the rotation of the polar decomposition of
// the deformation gradient of its corner tetrahedron (Newton's polar iteration on R_last^T F,
// two or three steps from the last R; an SVD for an inverted element). Then
//   f_e = -R K0 (R^T x_e - X_e),   K = sum_e R K0 R^T   (stiffness warping),
// and for 4-node elements f is exactly -dE/dx of E = 1/2 sum (R^T x - X)^T K0 (R^T x - X).
// K goes into one sparse matrix whose pattern is built once: assembling only adds values at
// precomputed places, so a solver's symbolic analysis is done once and reused every step.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "hapto/engine/soft/soft_material.hpp"
#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine {

using SparseMatrixd = Eigen::SparseMatrix<double>;

// a 4-node element as the step uses it: its shape functions' gradients (columns, constant
// over the element) and its volume times the Lame parameters
struct LinearTet {
  Eigen::Matrix<double, 3, 4> g = Eigen::Matrix<double, 3, 4>::Zero();  // [1/m]
  double v_mu = 0.0, v_lambda = 0.0;                                    // [N m]
};

class CorotationalFem {
 public:
  // one material for every element, or one per element (inclusions); each is checked
  // (hapto::InputError naming the element when one of many is bad)
  CorotationalFem(TetMesh mesh, const std::vector<SoftMaterialDef>& materials);

  const TetMesh& mesh() const noexcept { return mesh_; }
  Eigen::Index dofs() const noexcept { return 3 * static_cast<Eigen::Index>(mesh_.node_count()); }
  const Eigen::VectorXd& rest() const noexcept { return rest_; }  // X: x, y, z per node

  // each element's rotation at positions x (3 per node); reset: all I (linear elasticity)
  void update_rotations(const Eigen::VectorXd& x) noexcept;
  void reset_rotations() noexcept;
  const std::vector<Eigen::Matrix3d>& rotations() const noexcept { return rotation_; }

  // f += -sum R K0 (R^T x - X), at the current rotations; returns the elastic energy at x
  // (as elastic_energy(x), from the same pass)
  double add_elastic_force(const Eigen::VectorXd& x, Eigen::VectorXd& f) const noexcept;
  // 1/2 sum (R^T x - X)^T K0 (R^T x - X) [J]
  double elastic_energy(const Eigen::VectorXd& x) const noexcept;
  // K = sum R K0 R^T into k, which must be a copy of pattern() (its values are overwritten)
  void assemble_stiffness(SparseMatrixd& k) const noexcept;
  // a step's terms at x: the rotations (when corotational), K into k and the elastic force
  // added to f; returns the elastic energy. The same values as update_rotations,
  // assemble_stiffness and add_elastic_force in turn, in one pass over 4-node elements
  double assemble_step(const Eigen::VectorXd& x, bool corotational, SparseMatrixd& k,
                       Eigen::VectorXd& f) noexcept;
  // the pattern of K (and of M + h^2 K): every 3 x 3 block two nodes of an element share
  const SparseMatrixd& pattern() const noexcept { return pattern_; }
  // the place of each diagonal entry in pattern().valuePtr()
  const std::vector<Eigen::Index>& diagonal() const noexcept { return diagonal_; }

  // the lumped mass per degree of freedom [kg] (4-node: V/4 per corner; 10-node: HRZ,
  // rho V / 36 per corner and 4 rho V / 27 per mid-edge node)
  const Eigen::VectorXd& lumped_mass() const noexcept { return mass_; }
  const Eigen::MatrixXd& element_stiffness(std::size_t e) const noexcept { return k0_[e]; }
  const SoftMaterialDef& material(std::size_t e) const noexcept {
    return materials_[materials_.size() == 1 ? 0 : e];
  }
  // the average polar iterations per element of the last update_rotations (performance)
  double last_rotation_iterations() const noexcept { return last_iterations_; }

 private:
  TetMesh mesh_;
  std::vector<SoftMaterialDef> materials_;
  Eigen::VectorXd rest_, mass_;
  std::vector<Eigen::MatrixXd> k0_;
  std::vector<LinearTet> linear_;  // 4-node meshes: the gradients the step works with
  std::vector<Eigen::Matrix3d> dm_inverse_, rotation_;
  SparseMatrixd pattern_;
  std::vector<Eigen::Index> diagonal_;
  // per element, per node pair (a, b), per column c: where (3 n_a, 3 n_b + c) is stored
  std::vector<std::int32_t> block_offset_;  // (32 bits: half the bytes the assembly reads)
  double last_iterations_ = 0.0;

  Eigen::Matrix3d deformation_gradient(std::size_t e, const Eigen::VectorXd& x) const noexcept;
  // 4-node element e's force at x (its rotation now) added to f; returns its energy
  double add_linear_force(std::size_t e, const Eigen::VectorXd& x,
                          Eigen::VectorXd& f) const noexcept;
};

// A x = b for a symmetric positive definite A of a fixed pattern, with some degrees of
// freedom held at given values (their rows and columns are taken out, keeping the pattern).
// Sparse LDL^T (Eigen's SimplicialLDLT, AMD ordering): the pattern analysed once, the
// values factorized per solve.
class ConstrainedSolver {
 public:
  void analyze(const SparseMatrixd& pattern);
  // which degrees of freedom are held (one flag per row of the analysed pattern)
  void set_constrained(const SparseMatrixd& pattern, const std::vector<bool>& constrained);
  const std::vector<bool>& constrained() const noexcept { return constrained_; }
  // solves A x = b with x[c] = held[c] for the held c (held may be null: all zero); A's
  // held rows and columns are zeroed (diagonal 1), b is changed. false if A is not positive
  // definite or the result is not finite
  bool solve(SparseMatrixd& a, Eigen::VectorXd& b, const Eigen::VectorXd* held, Eigen::VectorXd& x);
  // another right-hand side on the matrix last factorized (held values zero)
  bool resolve(Eigen::VectorXd b, Eigen::VectorXd& x);

 private:
  Eigen::SimplicialLDLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  std::vector<bool> constrained_;
  std::vector<Eigen::Index> zeroed_, unit_;  // value places
  Eigen::Index size_ = 0;
};

}  // namespace hapto::engine
