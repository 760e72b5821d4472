// passivity_bench.cpp: how long the passivity bench's measurements take.
//
// One 1-DOF boundary (bisection over 20 s contact runs, to 0.1 %), the largest passive K
// (every standard imposed motion per step), the exact boundary, the 20 x 20 K-B map with
// its 20 row boundaries on one and on two threads (also with Coulomb friction, which
// steps the plant 20 times per period), and one 10 s run of the simulated delta.
// Goals: a boundary under 1 s, the 20 x 20 map under 30 s on this machine's two cores.
#include <benchmark/benchmark.h>

#include "hapto/device/model/model_io.hpp"
#include "hapto/lab/passivity_device.hpp"
#include "hapto/lab/passivity_exact.hpp"
#include "hapto/lab/passivity_search.hpp"
#include "hapto/lab/passivity_sweep.hpp"

namespace {

namespace pv = hapto::lab::passivity;

pv::AxisPlantDef plant(double coulomb = 0.0) {
  pv::AxisPlantDef p;
  p.mass_kg = 0.1;
  p.damping_n_s_per_m = 1.0;
  p.coulomb_n = coulomb;
  return p;
}

void BM_ExactBoundary(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(pv::exact_k_crit(plant(), pv::RenderDef{}));
}
BENCHMARK(BM_ExactBoundary)->Unit(benchmark::kMicrosecond);

void BM_StableBoundary(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(pv::find_k_stable(plant(), pv::RenderDef{}, pv::ContactRunDef{}));
}
BENCHMARK(BM_StableBoundary)->Unit(benchmark::kMillisecond);

void BM_PassiveBoundary(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(pv::find_k_passive(plant(), pv::RenderDef{}));
}
BENCHMARK(BM_PassiveBoundary)->Unit(benchmark::kMillisecond);

// range(0): threads; range(1): 1 with Coulomb friction (0.05 N)
void BM_KbMap20x20(benchmark::State& state) {
  pv::MapDef map;
  map.threads = static_cast<int>(state.range(0));
  const pv::AxisPlantDef p = plant(state.range(1) != 0 ? 0.05 : 0.0);
  int runs = 0;
  for (auto _ : state) runs = pv::sweep_k_b(p, pv::RenderDef{}, pv::ContactRunDef{}, map).runs;
  state.counters["contact_runs"] = runs;
}
BENCHMARK(BM_KbMap20x20)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DeltaAxisRun10s(benchmark::State& state) {
  const hapto::device::DeviceModel model = hapto::device::default_device_model();
  const pv::DeviceAxisDef def;
  for (auto _ : state) benchmark::DoNotOptimize(pv::run_device_axis(model, def, 3000.0));
}
BENCHMARK(BM_DeltaAxisRun10s)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
