// fem_test.cpp: the co-rotational element against its own energy, finite differences, the
// patch test and rigid rotation.
//
// Expected properties (parameters from std::mt19937 seeded 15: E in 1 kPa..1 MPa,
// nu in 0.2..0.45, random deformations and rotation axes):
//   - 4-node: the force is -dE/dx of the co-rotated energy, to finite-difference accuracy,
//     at deformed and rotated states (the polar rotation makes the warped force exact);
//   - the warped stiffness R K0 R^T is the force's Jacobian at any rigidly rotated rest state
//     (finite differences, 1e-6), and off it the difference grows in proportion to the strain
//     (the dropped dR/dx term), for 4- and 10-node elements;
//   - K0 is symmetric, positive semi-definite with exactly 6 zero eigenvalues (rigid modes);
//   - patch test: a uniform strain held on the boundary of a jittered mesh is reproduced at
//     every interior node to 1e-9 relative (4- and 10-node);
//   - rigid rotation: a body turned 90 degrees (random axis) and moved has co-rotated elastic
//     force below 1e-9 of what the linear model gives for that motion;
//   - the sparse K assembled equals the sum of the dense element matrices;
//   - the jittered box (make_jittered_box_tets, which the patch and rotation tests and
//     `hapto soft patch` use) keeps the grid's elements and its face nodes, moves the inside
//     nodes within the jitter, the same for one seed in 4- and 10-node meshes;
//   - the step's one pass (assemble_step: rotations, K, force, energy) gives exactly, bit for
//     bit, what update_rotations, assemble_stiffness, add_elastic_force and elastic_energy
//     give in turn, on a rotated, strained lattice of 4- and 10-node elements.
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/corotational_fem.hpp"
#include "hapto/engine/soft/soft_validation.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {
namespace {

std::mt19937& rng() {
  static std::mt19937 r(15);
  return r;
}
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }
std::string sci(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }

SoftMaterialDef random_material() {
  SoftMaterialDef m;
  m.youngs_modulus_pa = log_uniform(1e3, 1e6);
  m.poisson_ratio = uniform(0.2, 0.45);
  return m;
}

Eigen::Matrix3d random_rotation(double angle) {
  const Eigen::Vector3d axis(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// a box lattice with its interior nodes moved up to 0.2 of a cell (the mesh stays valid)
TetMesh jittered_box(int per, double size, double h) {
  return make_jittered_box_tets({0, 0, 0}, {size, 0.8 * size, 0.6 * size}, h, 0.2, per, rng());
}

TetMesh one_element(int per) {
  const std::vector<Eigen::Vector3d> nodes = {
      {0, 0, 0}, {0.011, 0.001, -0.002}, {0.002, 0.009, 0.001}, {-0.001, 0.002, 0.012}};
  TetMesh linear(nodes, {0, 1, 2, 3}, TetMesh::kLinear);
  return per == TetMesh::kQuadratic ? linear.to_quadratic() : linear;
}

// -(f(x + eps e_i) - f(x - eps e_i)) / (2 eps), rotations updated at each
Eigen::MatrixXd fd_stiffness(CorotationalFem& fem, const Eigen::VectorXd& x, double eps) {
  const Eigen::Index n = x.size();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += eps;
    xm[i] -= eps;
    Eigen::VectorXd fp = Eigen::VectorXd::Zero(n), fm = Eigen::VectorXd::Zero(n);
    fem.update_rotations(xp);
    fem.add_elastic_force(xp, fp);
    fem.update_rotations(xm);
    fem.add_elastic_force(xm, fm);
    k.col(i) = -(fp - fm) / (2.0 * eps);
  }
  fem.update_rotations(x);
  return k;
}

Eigen::MatrixXd dense(const CorotationalFem& fem) {
  SparseMatrixd k = fem.pattern();
  fem.assemble_stiffness(k);
  return Eigen::MatrixXd(k);
}

TEST(CorotationalFem, LinearForceIsMinusTheEnergyGradient) {
  for (int trial = 0; trial < 5; ++trial) {
    CorotationalFem fem(one_element(TetMesh::kLinear), {random_material()});
    const Eigen::Matrix3d q = random_rotation(uniform(0.0, std::numbers::pi));
    Eigen::VectorXd x(fem.dofs());
    for (Eigen::Index i = 0; i < x.size(); i += 3)
      x.segment<3>(i) =
          q * (fem.rest().segment<3>(i) +
               0.002 * Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)));
    fem.update_rotations(x);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(fem.dofs());
    fem.add_elastic_force(x, f);
    const double eps = 1e-7;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      Eigen::VectorXd xp = x, xm = x;
      xp[i] += eps;
      xm[i] -= eps;
      fem.update_rotations(xp);
      const double ep = fem.elastic_energy(xp);
      fem.update_rotations(xm);
      const double em = fem.elastic_energy(xm);
      EXPECT_NEAR(f[i], -(ep - em) / (2 * eps), 1e-6 * f.norm())
          << "trial " << trial << " dof " << i;
    }
  }
}

TEST(CorotationalFem, WarpedStiffnessIsTheJacobianAtRotatedRestAndDriftsWithStrain) {
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic}) {
    CorotationalFem fem(one_element(per), {random_material()});
    const Eigen::Matrix3d q = random_rotation(uniform(0.5, 3.0));
    const Eigen::VectorXd dir =
        Eigen::VectorXd::NullaryExpr(fem.dofs(), [] { return uniform(-1, 1); });
    double error[3];
    const double strains[3] = {0.0, 1e-3, 1e-2};
    for (int s = 0; s < 3; ++s) {
      Eigen::VectorXd x(fem.dofs());
      for (Eigen::Index i = 0; i < x.size(); i += 3)
        x.segment<3>(i) = q * (fem.rest().segment<3>(i) + 0.01 * strains[s] * dir.segment<3>(i));
      fem.update_rotations(x);
      const Eigen::MatrixXd k = dense(fem);
      const Eigen::MatrixXd k_fd = fd_stiffness(fem, x, 1e-8);
      error[s] = (k - k_fd).norm() / k.norm();
    }
    EXPECT_LT(error[0], 1e-6) << per;
    EXPECT_LT(error[1], 1e-2) << per;
    EXPECT_GT(error[2], error[1]) << per;
    // in proportion to the strain: 10x the strain, about 10x the difference
    EXPECT_NEAR(error[2] / error[1], 10.0, 3.0) << per << ": " << error[1] << " " << error[2];
  }
}

TEST(CorotationalFem, ElementStiffnessHasExactlySixRigidModes) {
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic}) {
    const CorotationalFem fem(one_element(per), {random_material()});
    const Eigen::MatrixXd& k = fem.element_stiffness(0);
    EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues();
    const double top = ev.maxCoeff();
    int zero = 0;
    for (Eigen::Index i = 0; i < ev.size(); ++i) {
      EXPECT_GT(ev[i], -1e-10 * top);
      zero += std::abs(ev[i]) < 1e-10 * top ? 1 : 0;
    }
    EXPECT_EQ(zero, 6) << per;
  }
}

TEST(CorotationalFem, SparseAssemblyIsTheSumOfElementMatrices) {
  const TetMesh mesh = jittered_box(TetMesh::kQuadratic, 0.02, 0.01);
  CorotationalFem fem(mesh, {random_material()});
  Eigen::VectorXd x = fem.rest();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += 1e-4 * uniform(-1, 1);
  fem.update_rotations(x);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(fem.dofs(), fem.dofs());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto el = mesh.element(e);
    const Eigen::Matrix3d& r = fem.rotations()[e];
    for (int a = 0; a < 10; ++a)
      for (int b = 0; b < 10; ++b)
        sum.block<3, 3>(3 * el[a], 3 * el[b]) +=
            r * fem.element_stiffness(e).block<3, 3>(3 * a, 3 * b) * r.transpose();
  }
  EXPECT_LT((dense(fem) - sum).norm(), 1e-12 * sum.norm());
}

TEST(SoftValidation, JitteredBoxKeepsItsFacesAndMovesOnlyTheInsideWithinTheJitter) {
  const Eigen::Vector3d lo(-0.01, 0.0, 0.002), hi(0.02, 0.012, 0.02);
  const double h = 0.006;
  const TetMesh grid = make_box_tets(lo, hi, h);
  std::mt19937 a(7), b(7);
  const TetMesh one = make_jittered_box_tets(lo, hi, h, 0.2, TetMesh::kLinear, a);
  const TetMesh two = make_jittered_box_tets(lo, hi, h, 0.2, TetMesh::kQuadratic, b);
  ASSERT_EQ(one.node_count(), grid.node_count());
  EXPECT_EQ(one.connectivity(), grid.connectivity());
  EXPECT_EQ(two.element_count(), grid.element_count());
  EXPECT_TRUE(two.quadratic());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < grid.node_count(); ++i) {
    const Eigen::Vector3d& p = grid.nodes()[i];
    const Eigen::Vector3d d = one.nodes()[i] - p;
    const bool face =
        ((p - lo).array().abs() < 1e-12).any() || ((p - hi).array().abs() < 1e-12).any();
    if (face) {
      EXPECT_EQ(d.norm(), 0.0) << i;
    }
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.2 * h) << i;
    EXPECT_EQ((two.nodes()[i] - one.nodes()[i]).norm(), 0.0) << i;  // the same seed, the same move
    moved += d.norm() > 0.0 ? 1 : 0;
  }
  EXPECT_GT(moved, 0u);
  EXPECT_THROW(make_jittered_box_tets(lo, hi, h, -0.1, TetMesh::kLinear, a), InputError);
  EXPECT_THROW(make_jittered_box_tets(lo, hi, h, 0.2, 7, a), InputError);
}

TEST(SoftValidation, PatchTestReproducesAUniformStrainInside) {
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic})
    for (int trial = 0; trial < 3; ++trial) {
      const TetMesh mesh = jittered_box(per, 0.03, 0.006);
      Eigen::Matrix3d g;
      for (int i = 0; i < 9; ++i) g.data()[i] = 0.01 * uniform(-1, 1);
      const double error = patch_test(mesh, random_material(), g);
      EXPECT_LT(error, 1e-9) << per << " trial " << trial;
      RecordProperty("patch_max_rel_error_" + std::to_string(per) + "_" + std::to_string(trial),
                     sci(error));
    }
}

TEST(SoftValidation, RigidRotationHasNoElasticForce) {
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic})
    for (int trial = 0; trial < 3; ++trial) {
      const TetMesh mesh = jittered_box(per, 0.03, 0.01);
      const Eigen::Vector3d t(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      const double rel =
          rotation_test(mesh, random_material(), random_rotation(std::numbers::pi / 2), t);
      EXPECT_LT(rel, 1e-9) << per << " trial " << trial;
      RecordProperty("rotation_max_rel_force_" + std::to_string(per) + "_" + std::to_string(trial),
                     sci(rel));
    }
}

}  // namespace
TEST(CorotationalFem, TheStepsOnePassIsTheThreeCallsExactly) {
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic}) {
    const TetMesh mesh = jittered_box(per, 0.03, 0.01);
    CorotationalFem separate(mesh, {random_material()});
    CorotationalFem fused = separate;
    const Eigen::Matrix3d q = random_rotation(uniform(0.5, 3.0));
    Eigen::VectorXd x = separate.rest();
    for (Eigen::Index i = 0; i < x.size(); i += 3)
      x.segment<3>(i) =
          q * (x.segment<3>(i) +
               1e-3 * Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)));
    for (int step = 0; step < 2; ++step) {  // (the second from the first one's rotations)
      separate.update_rotations(x);
      SparseMatrixd k_separate = separate.pattern(), k_fused = fused.pattern();
      separate.assemble_stiffness(k_separate);
      Eigen::VectorXd f_separate = Eigen::VectorXd::Constant(x.size(), 0.5);
      Eigen::VectorXd f_fused = f_separate;
      const double e_separate = separate.add_elastic_force(x, f_separate);
      const double e_fused = fused.assemble_step(x, true, k_fused, f_fused);
      for (std::size_t e = 0; e < mesh.element_count(); ++e)
        ASSERT_EQ(fused.rotations()[e], separate.rotations()[e]) << per << " element " << e;
      for (Eigen::Index i = 0; i < k_fused.nonZeros(); ++i)
        ASSERT_EQ(k_fused.valuePtr()[i], k_separate.valuePtr()[i]) << per << " entry " << i;
      EXPECT_EQ(f_fused, f_separate) << per;
      EXPECT_EQ(e_fused, e_separate) << per;
      EXPECT_NEAR(e_separate, separate.elastic_energy(x), 1e-12 * e_separate) << per;
      EXPECT_GT(e_separate, 0.0) << per;
      for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += 2e-4 * uniform(-1, 1);
    }
  }
}

}  // namespace hapto::engine
