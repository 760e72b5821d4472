// hertz_test.cpp: a rigid sphere pressed into a block, against Hertz.
//
// Expected properties (std::mt19937 seeded 15: E log-uniform in 1 kPa..1 MPa, nu in
// 0.2..0.45, R in 5..20 mm, D/R in 0.02..0.1):
//   - the force is within 10 % of 4/3 E / (1 - nu^2) sqrt(R) D^(3/2);
//   - the contact radius is within a node spacing or two of Hertz's sqrt(R D);
//   - the force is linear in E and grows as D^(3/2) (doubling D: 2^1.5 = 2.83, within 10 %);
//   - a bad indentation (D >= R, a block no larger than the contact) is refused naming its
//     field. (The convergence table of docs/soft.md: SoftConvergence.DISABLED_HertzTable.)
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/soft_validation.hpp"

namespace hapto::engine {
namespace {

IndentDef random_indent(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  IndentDef def;
  def.youngs_modulus_pa = std::exp(std::log(1e3) + u(rng) * std::log(1e3));
  def.poisson_ratio = 0.2 + 0.25 * u(rng);
  def.indenter_radius_m = 0.005 + 0.015 * u(rng);
  def.depth_m = (0.02 + 0.08 * u(rng)) * def.indenter_radius_m;
  return def;
}

TEST(SoftHertz, ForceIsWithinTenPercentOfHertz) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 2; ++trial) {
    const IndentDef def = random_indent(rng);
    const IndentResult r = solve_indentation(def);
    EXPECT_LT(std::abs(r.relative_error), 0.10)
        << "E " << def.youngs_modulus_pa << " nu " << def.poisson_ratio << " R "
        << def.indenter_radius_m << " D/R " << def.depth_m / def.indenter_radius_m;
    const double spacing = 0.5 * r.hertz_contact_radius_m / 2.0;  // 10-node: half a cell
    EXPECT_NEAR(r.contact_radius_m, r.hertz_contact_radius_m, 2.0 * spacing);
    EXPECT_GT(r.contact_nodes, 3u);
    RecordProperty("relative_error_" + std::to_string(trial),
                   std::to_string(100.0 * r.relative_error) + " %");
  }
}

TEST(SoftHertz, ForceScalesWithEAndDepthToTheThreeHalves) {
  IndentDef def;
  def.block_size_m = 10.0 * std::sqrt(def.indenter_radius_m * def.depth_m);
  const IndentResult base = solve_indentation(def);
  def.youngs_modulus_pa *= 3.0;
  EXPECT_NEAR(solve_indentation(def).force_n, 3.0 * base.force_n, 1e-9 * base.force_n);
  def.youngs_modulus_pa /= 3.0;
  def.depth_m *= 2.0;
  const double a0 = std::sqrt(def.indenter_radius_m * def.depth_m / 2.0);
  def.block_size_m = 10.0 * a0;  // the same mesh as the base case
  def.resolution_m = a0 / 2.0;
  EXPECT_NEAR(solve_indentation(def).force_n / base.force_n, std::pow(2.0, 1.5), 0.1 * 2.83);
}

TEST(SoftHertz, BadIndentationIsRefused) {
  IndentDef def;
  def.depth_m = def.indenter_radius_m;
  try {
    solve_indentation(def);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "depth_m");
  }
  def = {};
  def.block_size_m = std::sqrt(def.indenter_radius_m * def.depth_m);
  EXPECT_THROW(solve_indentation(def), InputError);
  def = {};
  def.poisson_ratio = 0.7;
  EXPECT_THROW(solve_indentation(def), InputError);
}

// the convergence table of docs/soft.md:
//   build/bin/soft_tests --gtest_also_run_disabled_tests --gtest_filter='*HertzTable*'
TEST(SoftConvergence, DISABLED_HertzTable) {
  std::printf(
      "element  nu    a/h  block/a  grading  elements  nodes   force/Hertz  error   r_c/a  "
      "solve_ms\n");
  struct Row {
    int per;
    double nu, cells, block, grading;
  };
  const Row rows[] = {{10, 0.3, 1, 40, 2},  {10, 0.3, 2, 40, 2}, {10, 0.3, 3, 40, 2},
                      {10, 0.3, 2, 10, 2},  {10, 0.3, 2, 20, 2}, {10, 0.45, 2, 40, 2},
                      {10, 0.49, 2, 40, 2}, {4, 0.3, 2, 40, 2},  {4, 0.3, 4, 40, 2}};
  for (const Row& row : rows) {
    IndentDef def;
    def.poisson_ratio = row.nu;
    def.nodes_per_element = row.per;
    const double a = std::sqrt(def.indenter_radius_m * def.depth_m);
    def.resolution_m = a / row.cells;
    def.block_size_m = row.block * a;
    def.grading = row.grading;
    const IndentResult r = solve_indentation(def);
    std::printf("%-7s  %.2f  %3.0f  %7.0f  %7.1f  %8zu  %6zu  %11.4f  %+6.2f%%  %5.2f  %8.0f\n",
                row.per == 4 ? "tet4" : "tet10", row.nu, row.cells, row.block, row.grading,
                r.elements, r.nodes, r.force_n / r.hertz_n, 100.0 * r.relative_error,
                r.contact_radius_m / a, r.solve_ms);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace hapto::engine
