// engine_bench.cpp: the haptic tick (point proxy + force + torque) on meshes of growing
// size and on the real meshes of ../shared/meshes, pressing 2 mm in and sliding at
// 0.1 m/s, K = 1000 N/m; and the BVH build.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <fcl/fcl.h>
#include <random>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "hapto/core/clock.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "hapto/lab/touch_probe.hpp"

namespace {

using namespace hapto::engine;
using namespace hapto::lab;

void report(benchmark::State& state, const TouchResult& r) {
  state.counters["triangles"] = static_cast<double>(r.triangles);
  state.counters["tick_p50_us"] = r.tick_us_p50;
  state.counters["tick_p99_us"] = r.tick_us_p99;
  state.counters["tick_max_us"] = r.tick_us_max;
  state.counters["build_ms"] = r.bvh_build_ms;
  state.counters["lost_ticks"] = static_cast<double>(r.contact_lost_ticks);
  state.counters["force_err_pct"] = 100.0 * r.force_rel_error_max;
}

// geodesic spheres of radius 5 cm: 1.3k, 5k, 20k, 82k, 328k, 1.3M triangles
void BM_PointProxyTickSphere(benchmark::State& state) {
  const TriangleMesh mesh = make_icosphere(0.05, static_cast<int>(state.range(0)));
  TouchResult r;
  for (auto _ : state) r = run_touch_probe(mesh, TouchDef{});
  report(state, r);
}
BENCHMARK(BM_PointProxyTickSphere)
    ->Arg(3)
    ->Arg(4)
    ->Arg(5)
    ->Arg(6)
    ->Arg(7)
    ->Arg(8)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// the sphere proxy, r = 1 mm, on the same spheres
void BM_SphereProxyTickSphere(benchmark::State& state) {
  const TriangleMesh mesh = make_icosphere(0.05, static_cast<int>(state.range(0)));
  TouchDef def;
  def.proxy_radius = 0.001;
  TouchResult r;
  for (auto _ : state) r = run_touch_probe(mesh, def);
  report(state, r);
}
BENCHMARK(BM_SphereProxyTickSphere)->Arg(6)->Arg(8)->Iterations(1)->Unit(benchmark::kMillisecond);

// a real mesh scaled so that its mean vertex distance from the centroid is 5 cm; the
// probe's great circle then runs in and out of the surface, so only the tick times mean
// something here (igea.ply is one triangle strip, which assimp 5.2 reads as a single
// triangle: it waits for the scene loader's own PLY path)
void real_mesh(benchmark::State& state, const char* file) {
  const std::string path = std::string(HAPTO_SOURCE_DIR) + "/../shared/meshes/" + file;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/meshes is not there");
    return;
  }
  TriangleMesh mesh = import_mesh(path);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) c += v.cast<double>();
  c /= static_cast<double>(mesh.vertices.size());
  double mean_r = 0.0;
  for (const auto& v : mesh.vertices) mean_r += (v.cast<double>() - c).norm();
  mean_r /= static_cast<double>(mesh.vertices.size());
  for (auto& v : mesh.vertices) v = ((v.cast<double>() - c) * (0.05 / mean_r)).cast<float>();
  TouchResult r;
  for (auto _ : state) r = run_touch_probe(mesh, TouchDef{});
  report(state, r);
}
void BM_PointProxyTickBunny(benchmark::State& s) { real_mesh(s, "stanford-bunny.obj"); }
void BM_PointProxyTickFandisk(benchmark::State& s) { real_mesh(s, "fandisk.obj"); }
void BM_PointProxyTickRockerArm(benchmark::State& s) { real_mesh(s, "rocker-arm.obj"); }
BENCHMARK(BM_PointProxyTickBunny)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointProxyTickFandisk)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointProxyTickRockerArm)->Iterations(1)->Unit(benchmark::kMillisecond);

// the per-tick queries alone, Embree against FCL, near a sphere's surface
struct QueryMesh {
  TriangleMesh mesh;
  std::unique_ptr<MeshBvh> bvh;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fcl_model;
  std::vector<Eigen::Vector3d> points;  // 1 mm outside, spread over the sphere
  explicit QueryMesh(int level)
      : mesh(make_icosphere(0.05, level)), bvh(std::make_unique<MeshBvh>(mesh)) {
    for (int k = 0; k < 256; ++k) {
      const double a = 0.37 * k, b = 0.11 * k;
      points.push_back(0.051 * Eigen::Vector3d(std::cos(a) * std::sin(b + 0.3),
                                               std::sin(a) * std::sin(b + 0.3), std::cos(b + 0.3)));
    }
  }
  void build_fcl() {
    std::vector<fcl::Vector3d> pts;
    std::vector<fcl::Triangle> tris;
    for (const auto& v : mesh.vertices) pts.emplace_back(v.cast<double>());
    for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    fcl_model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    fcl_model->beginModel();
    fcl_model->addSubModel(pts, tris);
    fcl_model->endModel();
  }
};

void BM_QueryEmbreeSegmentCast(benchmark::State& state) {
  const QueryMesh q(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& p = q.points[k++ & 255];
    benchmark::DoNotOptimize(q.bvh->cast(p, 0.97 * p));  // a 2.5 mm segment through the surface
  }
}
BENCHMARK(BM_QueryEmbreeSegmentCast)->Arg(6)->Arg(8);

void BM_QueryEmbreeClosestPoint(benchmark::State& state) {
  const QueryMesh q(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(q.bvh->closest(q.points[k++ & 255], 0.002));
}
BENCHMARK(BM_QueryEmbreeClosestPoint)->Arg(6)->Arg(8);

void BM_QueryFclSphereDistance(benchmark::State& state) {
  QueryMesh q(static_cast<int>(state.range(0)));
  const auto t0 = std::chrono::steady_clock::now();
  q.build_fcl();
  state.counters["fcl_build_ms"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  fcl::CollisionObjectd mesh(q.fcl_model);
  auto ball = std::make_shared<fcl::Sphered>(0.001);
  std::size_t k = 0;
  for (auto _ : state) {
    fcl::CollisionObjectd sphere(ball, fcl::Transform3d(Eigen::Translation3d(q.points[k++ & 255])));
    fcl::DistanceRequestd req(true);
    fcl::DistanceResultd res;
    fcl::distance(&sphere, &mesh, req, res);
    benchmark::DoNotOptimize(res.min_distance);
  }
}
BENCHMARK(BM_QueryFclSphereDistance)->Arg(6);

void BM_BvhBuild(benchmark::State& state) {
  const TriangleMesh mesh = make_icosphere(0.05, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    MeshBvh bvh(mesh);
    benchmark::DoNotOptimize(&bvh);
    state.counters["memory_mb"] = static_cast<double>(bvh.memory_bytes()) / 1e6;
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_BvhBuild)->Arg(5)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond);

// the loop's period on this machine in real time, with the other core idle or loaded
void BM_LoopJitter(benchmark::State& state) {
  const hapto::device::DeviceModel model = hapto::device::default_device_model();
  hapto::device::SimDef def;
  def.virtual_time = false;
  hapto::device::SimDevice dev(model, def);
  dev.open();
  dev.clamp_to_sensor(model.workspace.centre);
  HapticWorldDef wd;
  wd.meshes.push_back({std::make_shared<const MeshBvh>(make_icosphere(
                           0.05, 6, model.workspace.centre + Eigen::Vector3d(0, 0, -0.051))),
                       Eigen::Isometry3d::Identity(), Material{}});
  const HapticWorld world(std::move(wd));
  std::atomic<bool> stop{false};
  std::thread load;
  if (state.range(0) != 0) {
    load = std::thread([&stop] {
      volatile double x = 1.0;
      while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
    });
  }
  auto loop = std::make_unique<HapticLoop>(dev, world);
  for (auto _ : state) {
    loop->start();
    std::this_thread::sleep_for(std::chrono::seconds(10));
    loop->stop();
  }
  stop.store(true);
  if (load.joinable()) load.join();
  const DurationHistogram& p = loop->period();
  state.counters["period_p50_us"] = 1e6 * p.quantile(0.5);
  state.counters["period_p99_us"] = 1e6 * p.quantile(0.99);
  state.counters["period_p999_us"] = 1e6 * p.quantile(0.999);
  state.counters["period_max_us"] = 1e6 * p.max();
  state.counters["compute_p999_us"] = 1e6 * loop->compute_time().quantile(0.999);
  state.counters["missed"] = static_cast<double>(loop->counters().missed_deadlines);
  state.counters["watchdog"] = static_cast<double>(loop->counters().watchdog_events);
  state.counters["ticks"] = static_cast<double>(loop->counters().ticks);
  state.SetLabel(std::string("fifo: ") + loop->realtime().sched_fifo);
}
BENCHMARK(BM_LoopJitter)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

// the machine's own tail under BM_LoopJitter: a bare 1 kHz loop of absolute-deadline
// sleeps (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC) that does nothing, on a thread
// set up as HapticLoop's (memory locked, SCHED_FIFO at HapticLoopDef's priority, no
// pinning), 10 s with the other core idle (0) or loaded (1); its period is recorded as
// the loop's is (wake-up to wake-up), so the two tails compare in one run
void BM_SleepJitterBaseline(benchmark::State& state) {
  const HapticLoopDef loop_def;
  const double period_s = 1.0 / loop_def.rate_hz;
  std::atomic<bool> stop{false};
  std::thread load;
  if (state.range(0) != 0) {
    load = std::thread([&stop] {
      volatile double x = 1.0;
      while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
    });
  }
  auto period = std::make_unique<DurationHistogram>();
  std::uint64_t ticks = 0, missed = 0;
  std::string fifo = "not requested", memory_lock = "not requested";
  for (auto _ : state) {
    std::thread bare([&] {
      if (loop_def.lock_memory) {
        memory_lock = mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? "ok" : std::strerror(errno);
      }
      if (loop_def.sched_fifo) {
        sched_param sp{};
        sp.sched_priority = loop_def.fifo_priority;
        const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
        fifo = rc == 0 ? "ok" : std::strerror(rc);
      }
      const double start = hapto::monotonic_seconds();
      double deadline = start + period_s, last = -1.0;
      while (hapto::monotonic_seconds() - start < 10.0) {
        const double now = hapto::monotonic_seconds();
        if (last >= 0.0) period->record(now - last);
        last = now;
        ++ticks;
        if (now > deadline) {
          ++missed;
          if (now > deadline + 10.0 * period_s) deadline = now;  // as HapticLoop::run
        } else {
          hapto::sleep_until_seconds(deadline);
        }
        deadline += period_s;
      }
    });
    bare.join();
  }
  stop.store(true);
  if (load.joinable()) load.join();
  state.counters["period_p50_us"] = 1e6 * period->quantile(0.5);
  state.counters["period_p99_us"] = 1e6 * period->quantile(0.99);
  state.counters["period_p999_us"] = 1e6 * period->quantile(0.999);
  state.counters["period_max_us"] = 1e6 * period->max();
  state.counters["missed"] = static_cast<double>(missed);
  state.counters["ticks"] = static_cast<double>(ticks);
  state.SetLabel("fifo: " + fifo + ", mlock: " + memory_lock);
}
BENCHMARK(BM_SleepJitterBaseline)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

// a world of n x n small boxes 2 cm apart (and a floor): short segments (a tick's proxy
// sweep) over it, every object tested (0) or culled by FCL's dynamic AABB tree (1)
void BM_WorldCastManyObjects(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  HapticWorldDef def;
  for (int i = 0; i < side * side; ++i) {
    PrimitiveDef p;
    p.kind = ShapeKind::box;
    p.half_extent = Eigen::Vector3d(0.005, 0.005, 0.005);
    p.X_WS.translation() = Eigen::Vector3d(0.02 * (i % side), 0.02 * (i / side), 0.0);
    def.primitives.push_back(p);
  }
  if (state.range(1) == 0) def.broadphase_min_objects = 1 << 30;
  const HapticWorld world(std::move(def));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.02 * side);
  std::vector<Eigen::Vector3d> a(256);
  for (auto& p : a) p = Eigen::Vector3d(u(rng), u(rng), 0.008);
  std::size_t k = 0, hits = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& p = a[k++ & 255];
    hits += world.cast(p, p + Eigen::Vector3d(0.001, 0.0, -0.004)).hit ? 1 : 0;
  }
  benchmark::DoNotOptimize(hits);
  state.counters["objects"] = side * side;
}
BENCHMARK(BM_WorldCastManyObjects)
    ->Args({4, 0})
    ->Args({4, 1})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({32, 0})
    ->Args({32, 1})
    ->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();
