// beam_test.cpp: the cantilever against Euler-Bernoulli.
//
// Expected properties (std::mt19937 seeded 15: E log-uniform in 1 kPa..1 MPa, nu in
// 0.2..0.45, slenderness L/H in 10..40, W/H in 0.5..1.5, loads for a tip deflection of about
// 1e-3 L):
//   - with 10-node tets at the default resolution (cells of H/2), the tip deflection is within
//     3 % of F L^3 / (3 E I), I = W H^3 / 12;
//   - the deflection is linear in the load and in 1/E (a small-strain solve);
//   - 4-node tets lock: at the same cells they are far stiffer (deflection < 60 % of EB), and
//     they approach EB from below as the cells shrink (the measured table is in docs/soft.md:
//     SoftConvergence.DISABLED_BeamTable prints it).
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/soft_validation.hpp"

namespace hapto::engine {
namespace {

BeamDef random_beam(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BeamDef def;
  def.youngs_modulus_pa = std::exp(std::log(1e3) + u(rng) * std::log(1e3));
  def.poisson_ratio = 0.2 + 0.25 * u(rng);
  def.height_m = 0.004 + 0.006 * u(rng);
  def.length_m = (10.0 + 30.0 * u(rng)) * def.height_m;
  def.width_m = (0.5 + u(rng)) * def.height_m;
  const double inertia = def.width_m * std::pow(def.height_m, 3) / 12.0;
  def.load_n =
      1e-3 * def.length_m * 3.0 * def.youngs_modulus_pa * inertia / std::pow(def.length_m, 3);
  return def;
}

TEST(SoftBeam, QuadraticTetsAreWithinThreePercentOfEulerBernoulli) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 8; ++trial) {
    const BeamDef def = random_beam(rng);
    const BeamResult r = solve_cantilever(def);
    EXPECT_LT(std::abs(r.relative_error), 0.03)
        << "E " << def.youngs_modulus_pa << " nu " << def.poisson_ratio << " L/H "
        << def.length_m / def.height_m << " W/H " << def.width_m / def.height_m;
    RecordProperty("relative_error_" + std::to_string(trial),
                   std::to_string(100.0 * r.relative_error) + " %");
  }
}

TEST(SoftBeam, DeflectionIsLinearInTheLoadAndTheCompliance) {
  std::mt19937 rng(16);
  BeamDef def = random_beam(rng);
  const double base = solve_cantilever(def).tip_deflection_m;
  def.load_n *= 3.0;
  EXPECT_NEAR(solve_cantilever(def).tip_deflection_m, 3.0 * base, 1e-9 * std::abs(base));
  def.youngs_modulus_pa *= 2.0;
  EXPECT_NEAR(solve_cantilever(def).tip_deflection_m, 1.5 * base, 1e-9 * std::abs(base));
}

TEST(SoftBeam, LinearTetsLockInBendingAndApproachFromBelow) {
  BeamDef def;
  def.length_m = 0.1;
  def.height_m = def.width_m = 0.01;
  def.nodes_per_element = TetMesh::kLinear;
  double last = 0.0;
  for (double cells : {2.0, 4.0}) {
    def.resolution_m = def.height_m / cells;
    const BeamResult r = solve_cantilever(def);
    EXPECT_LT(r.tip_deflection_m, 0.99 * r.euler_bernoulli_m) << cells;
    EXPECT_GT(r.tip_deflection_m, last) << cells;
    if (cells == 2.0) {
      EXPECT_LT(r.tip_deflection_m, 0.6 * r.euler_bernoulli_m);
    }
    last = r.tip_deflection_m;
  }
}

TEST(SoftBeam, BadBeamIsRefusedNamingTheField) {
  BeamDef def;
  def.length_m = -1.0;
  try {
    solve_cantilever(def);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "length_m");
  }
  def = {};
  def.poisson_ratio = 0.5;
  EXPECT_THROW(solve_cantilever(def), InputError);
}

// the convergence table of docs/soft.md:
//   build/bin/soft_tests --gtest_also_run_disabled_tests --gtest_filter='*BeamTable*'
TEST(SoftConvergence, DISABLED_BeamTable) {
  std::printf("element  L/H  nu    cells/H  elements  nodes   tip/EB   error    solve_ms\n");
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic})
    for (double slender : {10.0, 40.0})
      for (double nu : {0.3, 0.45, 0.49, 0.499})
        for (double cells : {1.0, 2.0, 4.0, 8.0}) {
          if (slender == 40.0 && cells > 4.0) continue;
          if (nu != 0.3 && nu != 0.45 && cells != 2.0) continue;
          BeamDef def;
          def.height_m = def.width_m = 0.01;
          def.length_m = slender * def.height_m;
          def.poisson_ratio = nu;
          def.nodes_per_element = per;
          def.resolution_m = def.height_m / cells;
          const BeamResult r = solve_cantilever(def);
          std::printf("%-7s  %3.0f  %.3f  %7.0f  %8zu  %6zu  %.4f  %+7.2f%%  %8.1f\n",
                      per == 4 ? "tet4" : "tet10", slender, nu, cells, r.elements, r.nodes,
                      r.tip_deflection_m / r.euler_bernoulli_m, 100.0 * r.relative_error,
                      r.solve_ms);
        }
}

}  // namespace
}  // namespace hapto::engine
