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
//     solver's tolerance over 200 steps of a sagging cantilever;
//   - the coarse correction (groups of cells, their translations) takes the iterations of a
//     stiff clamped beam at a 5 ms step to under 3/4 of the factor's alone at 3 cells, fewer
//     at 2 and more at 6, to the same solution (the factorization's, 1e-8); groups of one
//     node (too many) leave the factor alone;
//   - three systems solved at once (the contact model's loads) are, bit for bit, the three
//     solves alone, with the factor and with block Jacobi, nodes sliding on normals, one
//     right-hand side zero and the others stopping after different iteration counts.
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
  Eigen::VectorXd rest;  // the nodes at rest, 3 per node
};
const Eigen::VectorXd& mesh_rest_of(const StepSystem& s) { return s.rest; }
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
  s.rest = fem.rest();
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

TEST(SoftPcg, TheCoarseCorrectionCutsTheIterationsOfAStiffBlockToTheSameSolution) {
  // (a longer block than step_system's: the long modes the groups carry)
  SoftMaterialDef m;
  m.youngs_modulus_pa = 1e6;
  m.poisson_ratio = 0.45;
  CorotationalFem fem(make_box_tets({0, 0, 0}, {0.08, 0.02, 0.02}, 0.004, TetMesh::kLinear), {m});
  SparseMatrixd a = fem.pattern();
  fem.assemble_stiffness(a);
  const double h = 5e-3;
  a *= h * h;
  for (std::size_t i = 0; i < fem.diagonal().size(); ++i)
    a.valuePtr()[fem.diagonal()[i]] += fem.lumped_mass()[static_cast<Eigen::Index>(i)];
  std::vector<bool> held(static_cast<std::size_t>(fem.dofs()), false);
  for (Eigen::Index i = 0; i < fem.dofs(); i += 3)
    if (fem.rest()[i] < 1e-9) held[i] = held[i + 1] = held[i + 2] = true;  // a clamped end
  Eigen::VectorXd b = Eigen::VectorXd::Zero(fem.dofs());
  for (Eigen::Index i = 2; i < b.size(); i += 3) b[i] = -9.81 * h * fem.lumped_mass()[i];
  PcgDef def;
  def.tolerance = 1e-10;
  std::vector<int> iterations;
  std::vector<Eigen::VectorXd> solutions;
  // none, 3 cells (the default), one per node (too many), one for all, 2 and 6 cells
  for (const double group_m : {0.0, 0.012, 1e-4, 1e3, 0.008, 0.024}) {
    ConstrainedPcg pcg;
    pcg.prepare(a);
    pcg.set_constrained(held);
    pcg.set_coarse_groups(fem.rest(), group_m);
    if (group_m == 0.012) {
      EXPECT_GT(pcg.coarse_groups(), 1);
    } else if (group_m == 1e-4) {
      EXPECT_EQ(pcg.coarse_groups(), 0);  // one per node: too many
    }
    ASSERT_TRUE(pcg.factor(a));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
    const PcgResult r = pcg.solve(a, b, x, def);
    ASSERT_TRUE(r.converged) << group_m;
    iterations.push_back(r.iterations);
    solutions.push_back(x);
  }
  EXPECT_LT(4 * iterations[1], 3 * iterations[0]) << iterations[0] << " " << iterations[1];
  EXPECT_EQ(iterations[2], iterations[0]);  // no coarse space
  EXPECT_LT(iterations[3], iterations[0]);  // (one group: the translation alone)
  // a richer coarse space (smaller groups) does better
  EXPECT_LT(iterations[4], iterations[1]);
  EXPECT_LT(iterations[1], iterations[5]);
  ConstrainedSolver direct;
  direct.analyze(a);
  direct.set_constrained(a, held);
  SparseMatrixd a_direct = a;
  Eigen::VectorXd b_direct = b, y;
  ASSERT_TRUE(direct.solve(a_direct, b_direct, nullptr, y));
  for (const Eigen::VectorXd& x : solutions) EXPECT_LT((x - y).norm(), 1e-8 * y.norm());
}

TEST(SoftPcg, ThreeSystemsAtOnceAreTheThreeSolvesAloneBitForBit) {
  StepSystem s = step_system(1e5, 2e-3);
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::VectorXd> b(3, Eigen::VectorXd::Zero(s.b.size()));
  std::vector<Eigen::VectorXd> start(3, Eigen::VectorXd::Zero(s.b.size()));
  b[0] = s.b;  // b[1] stays zero: done before the first iteration
  for (Eigen::Index i = 0; i < s.b.size(); ++i) {
    b[2][i] = 1e-3 * u(rng);
    start[0][i] = 1e-2 * u(rng);
  }
  // some nodes slide on a normal
  std::vector<std::uint32_t> nodes;
  std::vector<Eigen::Vector3d> normals;
  for (std::uint32_t n = 5; n < s.b.size() / 3; n += 17) {
    nodes.push_back(n);
    normals.push_back(Eigen::Vector3d(u(rng), u(rng), 1.0).normalized());
  }
  for (const bool factor : {true, false}) {
    ConstrainedPcg pcg;
    pcg.prepare(s.a);
    pcg.set_constrained(s.held);
    pcg.set_normals(nodes, normals);
    if (factor) {
      pcg.set_coarse_groups(mesh_rest_of(s), 0.012);  // (the two-level one)
      ASSERT_GT(pcg.coarse_groups(), 1);
      ASSERT_TRUE(pcg.factor(s.a));
    }
    PcgDef def;
    def.preconditioner =
        factor ? PcgPreconditioner::incomplete_cholesky : PcgPreconditioner::block_jacobi;
    std::vector<Eigen::VectorXd> alone = start, together = start;
    std::vector<PcgResult> alone_result;
    for (int c = 0; c < 3; ++c) alone_result.push_back(pcg.solve(s.a, b[c], alone[c], def));
    const Eigen::VectorXd* bs[3] = {&b[0], &b[1], &b[2]};
    Eigen::VectorXd* xs[3] = {&together[0], &together[1], &together[2]};
    PcgResult together_result[3];
    pcg.solve(s.a, bs, xs, 3, def, together_result);
    EXPECT_NE(alone_result[0].iterations, alone_result[2].iterations) << factor;
    EXPECT_EQ(alone_result[1].iterations, 0) << factor;
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(alone_result[c].converged) << factor << " column " << c;
      EXPECT_EQ(together_result[c].converged, alone_result[c].converged) << factor << c;
      EXPECT_EQ(together_result[c].iterations, alone_result[c].iterations) << factor << c;
      EXPECT_EQ(together_result[c].relative_residual, alone_result[c].relative_residual)
          << factor << c;
      EXPECT_EQ(together[c], alone[c]) << factor << " column " << c;
    }
  }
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
