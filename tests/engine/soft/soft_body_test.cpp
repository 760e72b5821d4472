// soft_body_test.cpp: the implicit step, fixed nodes, and the blow-up guard.
//
// Expected properties:
//   - a damped cantilever under gravity, stepped at 1 ms, settles where the static solve of
//     the same mesh puts it (within 2 % of the tip sag); the clamped nodes never move;
//   - a free body falls as backward Euler says (v_n = n g h, exactly for the centre of mass)
//     and stays undeformed (no elastic energy: the co-rotation keeps a rigid motion free);
//   - across E 1 kPa..1 MPa (seeded), a block resting on its fixed base is stable at the
//     1 ms physics step: no fault, finite, its kinetic energy decays;
//   - a NaN force, a force that throws nodes past max_speed_m_s, a bad dt: each freezes the
//     body, counts one fault, leaves its last finite positions, and later steps do nothing;
//   - a fixed node out of range, a bad material are refused naming the field;
//   - the blow-up guard's elastic energy (the step's quadratic model, no element pass) is
//     the elastic energy where the step ended, for 4- and 10-node elements, while a swung
//     cantilever turns its elements.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/soft_body.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {
namespace {

TEST(SoftBody, DampedCantileverSettlesAtTheStaticSag) {
  SoftBodyDef def;
  def.material.youngs_modulus_pa = 1e6;
  def.material.poisson_ratio = 0.3;
  def.material.rayleigh_beta_s = 0.005;
  def.material.rayleigh_alpha_per_s = 5.0;
  TetMesh mesh = make_box_tets({0, -0.01, -0.01}, {0.06, 0.01, 0.01}, 0.01, TetMesh::kQuadratic);
  SoftBody body(mesh, def);
  body.fix_in_box({-1, -1, -1}, {1e-9, 1, 1});
  ASSERT_GT(body.fixed_count(), 0u);
  for (int i = 0; i < 500; ++i) body.step(0.001);
  ASSERT_FALSE(body.frozen()) << to_string(body.last_fault());
  // the static sag of the same model: K u = M g with the clamp held
  const CorotationalFem& fem = body.fem();
  CorotationalFem linear(mesh, {def.material});
  SparseMatrixd k = linear.pattern();
  linear.assemble_stiffness(k);
  std::vector<bool> held(static_cast<std::size_t>(linear.dofs()));
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    held[3 * i] = held[3 * i + 1] = held[3 * i + 2] = body.is_fixed(i);
  ConstrainedSolver solver;
  solver.analyze(linear.pattern());
  solver.set_constrained(linear.pattern(), held);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(linear.dofs()), u;
  for (Eigen::Index i = 2; i < g.size(); i += 3) g[i] = -9.81 * fem.lumped_mass()[i];
  ASSERT_TRUE(solver.solve(k, g, nullptr, u));
  double tip_static = 0.0, tip_dynamic = 0.0;
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    if (mesh.nodes()[i].x() > 0.06 - 1e-9) {
      tip_static = std::min(tip_static, u[3 * static_cast<Eigen::Index>(i) + 2]);
      tip_dynamic = std::min(tip_dynamic, body.position(i).z() - mesh.nodes()[i].z());
    }
  ASSERT_LT(tip_static, -1e-4);  // a real sag
  EXPECT_NEAR(tip_dynamic, tip_static, 0.02 * std::abs(tip_static));
  for (std::size_t i = 0; i < mesh.node_count(); ++i) {
    if (body.is_fixed(i)) {
      EXPECT_EQ(body.position(i), mesh.nodes()[i]);
    }
  }
}

TEST(SoftBody, FreeBodyFallsAsBackwardEulerSaysAndStaysUndeformed) {
  SoftBodyDef def;
  def.material.rayleigh_beta_s = 0.0;
  // (the scheme's exactness, not the solver's: each step's residual, up to the tolerance
  // times |b|, moves the centre of mass, so the solve is asked for far below 1e-9 here)
  def.pcg.tolerance = 1e-13;
  SoftBody body(make_box_tets({0, 0, 0}, {0.02, 0.02, 0.02}, 0.01), def);
  const double h = 0.002;
  const int steps = 50;
  for (int i = 0; i < steps; ++i) body.step(h);
  ASSERT_FALSE(body.frozen());
  const Eigen::VectorXd& m = body.fem().lumped_mass();
  double vz = 0.0, dz = 0.0;
  for (Eigen::Index i = 2; i < m.size(); i += 3) {
    vz += m[i] * body.velocities()[i];
    dz += m[i] * (body.positions()[i] - body.fem().rest()[i]);
  }
  vz /= body.mass_kg();
  dz /= body.mass_kg();
  EXPECT_NEAR(vz, -9.81 * h * steps, 1e-9);
  EXPECT_NEAR(dz, -9.81 * h * h * steps * (steps + 1) / 2.0, 1e-9);
  EXPECT_LT(body.elastic_energy(), 1e-12 * body.kinetic_energy());
}

TEST(SoftBody, TheGuardsEnergyIsTheElasticEnergyWhereTheStepEnds) {
  for (int nodes : {TetMesh::kLinear, TetMesh::kQuadratic}) {
    SoftBodyDef def;
    def.material.youngs_modulus_pa = 2e4;
    def.material.poisson_ratio = 0.4;
    def.gravity_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
    SoftBody body(make_box_tets({0, -0.01, -0.01}, {0.08, 0.01, 0.01}, 0.01, nodes), def);
    body.fix_in_box({-1, -1, -1}, {1e-9, 1, 1});
    double largest = 0.0;
    for (int i = 0; i < 120; ++i) {
      body.step(0.002);
      ASSERT_FALSE(body.frozen()) << to_string(body.last_fault());
      const double e = body.elastic_energy();
      largest = std::max(largest, e);
      EXPECT_NEAR(body.last_elastic_energy_j(), e, 1e-9 * e + 1e-18) << nodes << " step " << i;
    }
    EXPECT_GT(largest, 1e-6) << nodes;  // (a real bend: the soft beam droops)
  }
}

TEST(SoftBody, StableAtThePhysicsStepAcrossStiffness) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    SoftBodyDef def;
    def.material.youngs_modulus_pa = std::exp(std::log(1e3) + u(rng) * std::log(1e3));
    def.material.poisson_ratio = 0.2 + 0.25 * u(rng);
    SoftBody body(make_box_tets({0, 0, 0}, {0.04, 0.04, 0.03}, 0.01), def);
    body.fix_below_z(1e-9);
    double peak = 0.0;
    for (int i = 0; i < 300; ++i) {
      body.step(0.001);
      peak = std::max(peak, body.kinetic_energy());
    }
    EXPECT_FALSE(body.frozen()) << def.material.youngs_modulus_pa << " "
                                << to_string(body.last_fault());
    EXPECT_EQ(body.faults(), 0u);
    EXPECT_TRUE(body.positions().allFinite());
    EXPECT_LT(body.kinetic_energy(), 0.5 * peak) << def.material.youngs_modulus_pa;
  }
}

void expect_frozen_finite(SoftBody& body, const Eigen::VectorXd& before, SoftFault why) {
  EXPECT_TRUE(body.frozen());
  EXPECT_EQ(body.faults(), 1u);
  EXPECT_EQ(body.last_fault(), why) << to_string(body.last_fault());
  EXPECT_TRUE(body.positions().allFinite());
  EXPECT_TRUE(body.velocities().allFinite());
  EXPECT_EQ(body.positions(), before);  // the last good state, undone to it
  const std::uint64_t steps = body.steps();
  body.step(0.001);  // frozen: nothing happens, no second fault
  EXPECT_EQ(body.steps(), steps);
  EXPECT_EQ(body.faults(), 1u);
  EXPECT_EQ(body.positions(), before);
}

TEST(SoftBody, BlowUpsAreFrozenAndCountedWithNoNaNOut) {
  const TetMesh mesh = make_box_tets({0, 0, 0}, {0.03, 0.03, 0.03}, 0.01);
  SoftBodyDef def;
  {
    SoftBody body(mesh, def);
    body.fix_below_z(1e-9);
    for (int i = 0; i < 5; ++i) body.step(0.001);
    const Eigen::VectorXd before = body.positions();
    body.set_external_force(mesh.node_count() - 1,
                            {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
    body.step(0.001);
    expect_frozen_finite(body, before, SoftFault::non_finite);
  }
  {
    SoftBody body(mesh, def);
    body.fix_below_z(1e-9);
    body.step(0.001);
    const Eigen::VectorXd before = body.positions();
    body.set_external_force(mesh.node_count() - 1, {0.0, 0.0, 1e12});  // an absurd push
    body.step(0.001);
    expect_frozen_finite(body, before, SoftFault::too_fast);
  }
  {
    SoftBodyDef tight = def;
    tight.max_energy_j = 1e-12;  // any motion is "too much energy"
    SoftBody body(mesh, tight);
    const Eigen::VectorXd before = body.positions();
    body.step(0.01);
    expect_frozen_finite(body, before, SoftFault::energy);
  }
  {
    SoftBody body(mesh, def);
    const Eigen::VectorXd before = body.positions();
    body.step(std::numeric_limits<double>::infinity());
    expect_frozen_finite(body, before, SoftFault::bad_step);
  }
  {  // a NaN state is refused at the door
    SoftBody body(mesh, def);
    Eigen::VectorXd x = body.positions();
    x[4] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(body.set_state(x, body.velocities()));
    EXPECT_TRUE(body.positions().allFinite());
  }
}

TEST(SoftBody, BadInputIsRefusedNamingTheField) {
  const TetMesh mesh = make_box_tets({0, 0, 0}, {0.02, 0.02, 0.02}, 0.01);
  SoftBodyDef def;
  def.name = "liver";
  SoftBody body(mesh, def);
  try {
    body.fix_nodes({0, 99999});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "liver");
    EXPECT_EQ(e.field(), "fixed");
  }
  def.material.youngs_modulus_pa = -5.0;
  try {
    SoftBody bad(mesh, def);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "liver");
    EXPECT_EQ(e.field(), "youngs_modulus_pa");
  }
  def = {};
  def.element_materials.resize(3);
  EXPECT_THROW(SoftBody(mesh, def), InputError);
}

}  // namespace
}  // namespace hapto::engine
