// pcg_test.cpp: the soft body's conjugate-gradient solve against the factorization.
//
// Setup: the step matrix A = M + h^2 K of a co-rotated block (seeded deformation, so R != I
// and the blocks couple x, y, z), its base nodes held.
// Expected properties:
//   - PCG's solution equals the sparse LDL^T solution of the same held system to the
//     tolerance asked; held entries are exactly 0;
//   - started from the solution it stops at once; the iterations fall as the step matrix
//     nears the mass matrix (smaller E): at 10 kPa under half those at 1 MPa;
//   - a matrix that is not positive definite ends it unconverged, with no throw or crash;
//   - a soft body stepped by PCG follows the one stepped by the factorization to the
//     solver's tolerance over 200 steps of a sagging cantilever.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/engine/soft/constrained_pcg.hpp"
#include "hapto/engine/soft/corotational_fem.hpp"
#include "hapto/engine/soft/soft_body.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {
namespace {

// A = M + h^2 K of a 3 x 2 x 2 cm block of modulus E, deformed by a seeded perturbation
// (rotations updated), held below z = 1e-9
struct StepSystem {
  SparseMatrixd a;
  Eigen::VectorXd b;
  std::vector<bool> held;
};
StepSystem step_system(double youngs_pa, double h_s) {
  SoftMaterialDef m;
  m.youngs_modulus_pa = youngs_pa;
  m.poisson_ratio = 0.45;
  CorotationalFem fem(make_box_tets({0, 0, 0}, {0.03, 0.02, 0.02}, 0.004, TetMesh::kLinear), {m});
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> jitter(-5e-4, 5e-4);
  Eigen::VectorXd x = fem.rest();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += jitter(rng);
  fem.update_rotations(x);
  StepSystem s;
  s.a = fem.pattern();
  fem.assemble_stiffness(s.a);
  s.a *= h_s * h_s;
  for (std::size_t i = 0; i < fem.diagonal().size(); ++i)
    s.a.valuePtr()[fem.diagonal()[i]] += fem.lumped_mass()[static_cast<Eigen::Index>(i)];
  s.b = Eigen::VectorXd::Zero(fem.dofs());
  for (Eigen::Index i = 0; i < s.b.size(); ++i) s.b[i] = jitter(rng) * 1e-2;
  s.held.assign(static_cast<std::size_t>(fem.dofs()), false);
  for (Eigen::Index i = 2; i < x.size(); i += 3)
    if (fem.rest()[i] < 1e-9)
      s.held[static_cast<std::size_t>(i - 2)] = s.held[static_cast<std::size_t>(i - 1)] =
          s.held[static_cast<std::size_t>(i)] = true;
  return s;
}

Eigen::VectorXd mesh_rest(const SoftBody& b) { return b.fem().rest(); }

PcgResult solve_pcg(StepSystem& s, Eigen::VectorXd& x, const PcgDef& def = {}) {
  ConstrainedPcg pcg;
  pcg.prepare(s.a);
  pcg.set_constrained(s.held);
  return pcg.solve(s.a, s.b, x, def);
}

TEST(SoftPcg, EqualsTheFactorizationOnTheHeldSystem) {
  StepSystem s = step_system(1e6, 1e-3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.b.size());
  PcgDef def;
  def.tolerance = 1e-12;
  const PcgResult r = solve_pcg(s, x, def);
  ASSERT_TRUE(r.converged) << r.iterations << " iterations, residual " << r.relative_residual;
  ConstrainedSolver direct;
  direct.analyze(s.a);
  direct.set_constrained(s.a, s.held);
  SparseMatrixd a = s.a;
  Eigen::VectorXd b = s.b, y;
  ASSERT_TRUE(direct.solve(a, b, nullptr, y));
  EXPECT_LT((x - y).norm(), 1e-9 * y.norm());
  for (std::size_t i = 0; i < s.held.size(); ++i) {
    if (s.held[i]) {
      EXPECT_EQ(x[static_cast<Eigen::Index>(i)], 0.0);
    }
  }
}

TEST(SoftPcg, IterationsFollowTheConditioningAndAWarmStartStopsAtOnce) {
  // CG's iterations grow as the square root of the condition number, here 1 + O(h^2 E):
  // from 1 MPa to 10 kPa they fall, to well under half
  std::vector<int> iterations;
  for (double e : {1e6, 1e5, 1e4}) {
    StepSystem s = step_system(e, 1e-3);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(s.b.size());
    const PcgResult cold = solve_pcg(s, x);
    ASSERT_TRUE(cold.converged) << "E " << e << ": " << cold.iterations << " iterations, residual "
                                << cold.relative_residual;
    if (!iterations.empty()) {
      EXPECT_LT(cold.iterations, iterations.back()) << "E " << e;
    }
    iterations.push_back(cold.iterations);
    const PcgResult warm = solve_pcg(s, x);  // from its own solution
    EXPECT_TRUE(warm.converged);
    EXPECT_LE(warm.iterations, 1) << "E " << e;
  }
  EXPECT_LT(2 * iterations.back(), iterations.front());
}

TEST(SoftPcg, AMatrixNotPositiveDefiniteEndsItUnconverged) {
  StepSystem s = step_system(1e5, 1e-3);
  s.a *= -1.0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.b.size());
  const PcgResult r = solve_pcg(s, x);
  EXPECT_FALSE(r.converged);
}

TEST(SoftPcg, ABodySteppedByPcgFollowsTheFactorization) {
  SoftBodyDef def;
  def.material.youngs_modulus_pa = 2e5;
  def.material.poisson_ratio = 0.4;
  def.material.rayleigh_alpha_per_s = 2.0;
  def.pcg.tolerance = 1e-10;
  const TetMesh mesh =
      make_box_tets({0, -0.01, -0.01}, {0.08, 0.01, 0.01}, 0.005, TetMesh::kLinear);
  SoftBody pcg(mesh, def);
  def.solver = SoftSolver::direct;
  SoftBody direct(mesh, def);
  for (SoftBody* b : {&pcg, &direct}) b->fix_in_box({-1, -1, -1}, {1e-9, 1, 1});
  double sag = 0.0;
  for (int k = 0; k < 200; ++k) {
    pcg.step(1e-3);
    direct.step(1e-3);
    sag = std::max(sag, (direct.positions() - mesh_rest(direct)).norm());
  }
  ASSERT_FALSE(pcg.frozen() || direct.frozen());
  EXPECT_EQ(pcg.pcg_fallbacks(), 0u);
  EXPECT_GT(pcg.last_pcg_iterations(), 0);
  ASSERT_GT(sag, 1e-4);  // it moved
  EXPECT_LT((pcg.positions() - direct.positions()).norm(), 1e-6 * sag);
}

}  // namespace
}  // namespace hapto::engine
