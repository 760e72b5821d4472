// soft_bench.cpp: one implicit step of a soft body, by element count, solver and modulus.
//
// The body: a block of 5 mm Kuhn-split cells (6 linear tets each) fixed at its base, under
// gravity, pressed on its top by a force that swings at 5 Hz (a palpating hand), stepped at
// the 1 ms physics step (and 5 ms: 200 Hz): every timed step is a new solve, never a
// settled one. Its material is tissue (E = 10 kPa, liver-like) or stiff (1 MPa), nu = 0.45,
// 1000 kg/m^3.
// Counters: elements, nodes, the PCG's iterations per step, the step's parts, and the
// incomplete Cholesky factorizations made over the run (refreshes).
// Goal (issue 15): one step of a 10,000-element body at or below 5 ms on one core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hapto/engine/runtime/soft_world.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/engine/soft/soft_body.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace {

using hapto::engine::PcgPreconditioner;
using hapto::engine::SoftBody;
using hapto::engine::SoftBodyDef;
using hapto::engine::SoftSolver;
using hapto::engine::TetMesh;

// cells along x, y, z for about 1k, 10k, 30k and 100k elements (6 per cell)
constexpr int kCells[4][3] = {{12, 4, 4}, {20, 9, 9}, {30, 13, 13}, {44, 19, 20}};

std::vector<double> lines(int cells, double spacing) {
  std::vector<double> v(static_cast<std::size_t>(cells) + 1);
  for (int i = 0; i <= cells; ++i) v[static_cast<std::size_t>(i)] = i * spacing;
  return v;
}

void BM_SoftStep(benchmark::State& state) {
  const int* cells = kCells[state.range(0)];
  const auto solver = static_cast<SoftSolver>(state.range(1));
  const double youngs = static_cast<double>(state.range(2));
  const double tolerance = std::pow(10.0, -static_cast<double>(state.range(3)));
  const auto preconditioner = static_cast<PcgPreconditioner>(state.range(4));
  constexpr double kSpacing = 0.005;
  const double kStep = 1e-6 * static_cast<double>(state.range(5));
  const TetMesh mesh = hapto::engine::make_grid_tets(
      lines(cells[0], kSpacing), lines(cells[1], kSpacing), lines(cells[2], kSpacing));
  SoftBodyDef def;
  def.material.youngs_modulus_pa = youngs;
  def.material.poisson_ratio = 0.45;
  def.material.density_kg_m3 = 1000.0;
  def.material.rayleigh_alpha_per_s = 1.0;
  def.solver = solver;
  def.pcg.tolerance = tolerance;
  def.pcg.preconditioner = preconditioner;
  // (the factor at every size, to measure it: by default bodies above 4,000 nodes take
  // block Jacobi, from what this measures)
  def.pcg.incomplete_cholesky_max_nodes = std::numeric_limits<int>::max();
  SoftBody body(mesh, def);
  body.fix_below_z(1e-9);
  // the hand: the top nodes near the centre of the top face
  const double top = cells[2] * kSpacing;
  const Eigen::Vector3d centre(0.5 * cells[0] * kSpacing, 0.5 * cells[1] * kSpacing, top);
  std::vector<std::size_t> pressed;
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    if ((mesh.nodes()[i] - centre).norm() < 2.5 * kSpacing) pressed.push_back(i);
  long step = 0;
  const auto press = [&] {
    const double t = static_cast<double>(step++) * kStep;
    const double f = -0.2 * (1.0 + std::sin(2.0 * 3.14159265358979 * 5.0 * t));
    for (std::size_t i : pressed)
      body.set_external_force(i, Eigen::Vector3d(0, 0, f / static_cast<double>(pressed.size())));
  };
  for (int k = 0; k < 20; ++k) {  // past the first steps (the factorization's analysis)
    press();
    body.step(kStep);
  }
  double iterations = 0.0, assembly = 0.0, solve = 0.0, rotation_iterations = 0.0;
  for (auto _ : state) {
    press();
    body.step(kStep);
    iterations += body.last_pcg_iterations();
    assembly += body.last_assembly_ms();
    solve += body.last_solve_ms();
    rotation_iterations += body.fem().last_rotation_iterations();
  }
  if (body.frozen()) state.SkipWithError("the body froze");
  const auto n = static_cast<double>(state.iterations());
  state.counters["elements"] = static_cast<double>(mesh.element_count());
  state.counters["nodes"] = static_cast<double>(mesh.node_count());
  state.counters["pcg_iterations"] = iterations / n;
  state.counters["assembly_ms"] = assembly / n;
  state.counters["solve_ms"] = solve / n;
  state.counters["fallbacks"] = static_cast<double>(body.pcg_fallbacks());
  state.counters["rotation_iterations"] = rotation_iterations / n;
  state.counters["refreshes"] = static_cast<double>(body.preconditioner_refreshes());
}

// (size index, solver, E [Pa], -log10 of the PCG's tolerance, preconditioner, step [us]);
// block Jacobi (what the step used before the kept incomplete Cholesky) beside the
// default; the factorization only up to 10k elements (30k: seconds a step); the 10k body
// also at the 5 ms step of a 200 Hz physics rate
void soft_step_args(benchmark::internal::Benchmark* b) {
  const int pcg = static_cast<int>(SoftSolver::pcg);
  const int ic = static_cast<int>(PcgPreconditioner::incomplete_cholesky);
  const int jacobi = static_cast<int>(PcgPreconditioner::block_jacobi);
  for (int size = 0; size < 4; ++size)
    for (int youngs : {10000, 1000000}) {
      b->Args({size, pcg, youngs, 6, ic, 1000});
      b->Args({size, pcg, youngs, 6, jacobi, 1000});
      if (size == 1) {
        for (int t : {4, 8}) b->Args({size, pcg, youngs, t, ic, 1000});
        b->Args({size, pcg, youngs, 6, ic, 5000});
      }
      if (size < 2) b->Args({size, static_cast<int>(SoftSolver::direct), youngs, 6, ic, 1000});
    }
}
BENCHMARK(BM_SoftStep)->Apply(soft_step_args)->Unit(benchmark::kMillisecond);

// the shipped palpation liver (scenes/palpation.yaml: E = 5 kPa with its 50 kPa tumour, tet4
// cells of 6 mm, its 8 ms step) in a SoftWorld, a hand pressing 0.5 N over the tumour: one
// world step is the body's step and the contact model's three solves, as `hapto palpate`
// and `hapto run` step it
void BM_SoftWorldStepPalpation(benchmark::State& state) {
  const hapto::engine::SceneModel scene =
      hapto::engine::load_scene(HAPTO_SOURCE_DIR "/scenes/palpation.yaml");
  hapto::engine::SoftWorld world(scene);
  const hapto::engine::SoftObjectModel& liver = world.model(0);
  // the hand on the highest rest node within 1 cm of the tumour's vertical
  const Eigen::Vector3d tumour(0.012, 0.006, 0.008);
  Eigen::Vector3d top = tumour;
  for (const Eigen::Vector3d& p : liver.mesh.nodes())
    if ((p - tumour).head<2>().norm() < 0.01 && p.z() > top.z()) top = p;
  hapto::engine::HapticState hand;
  hand.in_contact = true;
  hand.contact_object = world.world_object(0);
  hand.contact_point_W = top;
  hand.proxy_W = top;
  hand.contact_triangle = std::numeric_limits<std::uint32_t>::max();  // (the patch)
  hand.force_W = Eigen::Vector3d(0, 0, 0.5);
  const int per_step = liver.physics_steps_per_step;
  for (int k = 0; k < 20 * per_step; ++k) world.step(hand);
  double iterations = 0.0;
  long steps = 0;
  for (auto _ : state) {
    for (int k = 0; k < per_step; ++k) world.step(hand);
    iterations += world.body(0).last_pcg_iterations();
    ++steps;
  }
  if (world.faults() != 0) state.SkipWithError("the liver froze");
  state.counters["elements"] = static_cast<double>(liver.mesh.element_count());
  state.counters["nodes"] = static_cast<double>(liver.mesh.node_count());
  state.counters["step_ms"] = 1e3 * world.step_time().mean();
  state.counters["pcg_iterations"] = iterations / static_cast<double>(steps);
}
BENCHMARK(BM_SoftWorldStepPalpation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
