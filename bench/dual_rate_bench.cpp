// dual_rate_bench.cpp: the dual-rate engine's costs.
//
//  - the haptic tick (compute time, period jitter) on the wall clock with physics and
//    frames running on the other thread, against physics and frames off (same scene);
//  - Bullet's step for 10, 100 and 1000 pegs standing on a plate (the peg-in-hole family);
//  - the haptic tick while a soft block of 1.5k-11k elements steps at 200 Hz beside it;
//  - the default main job end to end (virtual time, frames on).
// Counters are in microseconds (tick_*, period_*) or milliseconds (step, job).
#include <benchmark/benchmark.h>

#include <Eigen/LU>

#include <unistd.h>
#include <cmath>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "hapto/core/clock.hpp"
#include "hapto/core/input_files.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/view/scene_frames.hpp"

namespace {

using namespace hapto;

engine::SceneModel default_scene() {
  return engine::load_scene(HAPTO_SOURCE_DIR "/scenes/default.yaml");
}

// a device on the wall clock whose handle follows the scene's hand path exactly (inverse
// kinematics, no dynamics): its read() costs ~0.1 us, so the tick's compute time is the
// engine's own (the simulated device integrates its plant inside read() in real time)
class PathDevice final : public device::Device {
 public:
  explicit PathDevice(const engine::RunDef& run)
      : Device(device::default_device_model()), hand_(engine::scripted_hand(run)) {}
  void open() override { t0_ = monotonic_seconds(); }
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(device::JointSample& s) noexcept override {
    s.t = monotonic_seconds() - t0_;
    Eigen::Vector3d p, v;
    hand_.target(s.t, p, v);
    const device::IkResult ik = device::inverse_kinematics(model().geometry, p);
    if (ik.status != device::KinStatus::ok) return false;
    s.alpha = ik.alpha;
    s.alpha_dot = device::jacobian(model().geometry, ik.alpha, p).inverse() * v;
    s.sequence = ++sequence_;
    return true;
  }

 protected:
  bool send(const device::JointCommand&) noexcept override { return true; }

 private:
  device::HandDef hand_;
  double t0_ = 0.0;
  std::uint32_t sequence_ = 0;
};

// the default scene in real time for `seconds`; physics and frames on or off
void BM_HapticTickRealTime(benchmark::State& state) {
  const bool others = state.range(0) != 0;
  const double seconds = 10.0;
  const engine::SceneModel scene = default_scene();
  for (auto _ : state) {
    PathDevice dev(scene.def.run);
    dev.open();
    engine::EngineDef def = engine::engine_def_for(scene);
    def.physics_enabled = others;
    def.frame_rate_hz = others ? 30.0 : 0.0;
    engine::Engine eng(scene, dev, def);
    view::SceneFramesDef fd;
    fd.folder = (std::filesystem::temp_directory_path() / "hapto_bench_frames").string();
    view::SceneFrames frames(scene, fd);
    if (others) {
      eng.set_frame_sink([&frames](const engine::FrameInput& in) { frames.frame(in); });
      eng.set_frame_thread_end([&frames] { frames.finish(); });
    }
    eng.start();
    sleep_until_seconds(monotonic_seconds() + seconds);
    eng.stop();
    const engine::HapticLoop& loop = eng.haptic();
    state.counters["tick_p50_us"] = 1e6 * loop.compute_time().quantile(0.5);
    state.counters["tick_p99_us"] = 1e6 * loop.compute_time().quantile(0.99);
    state.counters["tick_p99_9_us"] = 1e6 * loop.compute_time().quantile(0.999);
    state.counters["tick_max_us"] = 1e6 * loop.compute_time().max();
    state.counters["period_p50_us"] = 1e6 * loop.period().quantile(0.5);
    state.counters["period_p99_us"] = 1e6 * loop.period().quantile(0.99);
    state.counters["period_p99_9_us"] = 1e6 * loop.period().quantile(0.999);
    state.counters["period_max_us"] = 1e6 * loop.period().max();
    state.counters["missed"] = static_cast<double>(loop.counters().missed_deadlines);
    state.counters["frames"] = frames.frames_written();
    state.counters["steps"] = static_cast<double>(eng.counters().physics_steps);
    state.SetLabel("SCHED_FIFO: " + loop.realtime().sched_fifo);
  }
}
BENCHMARK(BM_HapticTickRealTime)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

// scenes/soft_block.yaml on cells of `resolution_m`, stepped at 200 Hz (step_s 5 ms), the
// hand pressing from 1.4 s to the end (20 s)
engine::SceneModel soft_block(double resolution_m) {
  std::string text = read_text_file(HAPTO_SOURCE_DIR "/scenes/soft_block.yaml");
  const auto replace = [&text](const std::string& a, const std::string& b) {
    text.replace(text.find(a), a.size(), b);
  };
  replace("resolution_m: 0.005", "resolution_m: " + std::to_string(resolution_m));
  replace("step_s: 0.004", "step_s: 0.005");
  replace("{ t_s: 2.4,", "{ t_s: 20.0,");
  replace("{ t_s: 2.8,", "{ t_s: 20.4,");
  return engine::compile_scene(
      engine::parse_scene_text(text, HAPTO_SOURCE_DIR "/scenes/soft_block.yaml"));
}

// the haptic tick in real time while a soft block of cells of range(0) um steps on the
// other thread (asked for at 200 Hz) and, when range(1) is 1, frames render off-screen at
// 30 Hz (EGL, PNGs written) on that thread too; the hand presses the block for the last
// 8.6 of 10 s (its contact model's three solves a step)
void BM_SoftTickRealTime(benchmark::State& state) {
  const double seconds = 10.0;
  const engine::SceneModel scene = soft_block(1e-6 * static_cast<double>(state.range(0)));
  const bool with_frames = state.range(1) != 0;
  for (auto _ : state) {
    PathDevice dev(scene.def.run);
    dev.open();
    engine::EngineDef def = engine::engine_def_for(scene);
    def.frame_rate_hz = with_frames ? 30.0 : 0.0;
    engine::Engine eng(scene, dev, def);
    view::SceneFramesDef fd;
    fd.folder = (std::filesystem::temp_directory_path() / "hapto_bench_soft_frames").string();
    view::SceneFrames frames(scene, fd);
    if (with_frames) {
      eng.set_frame_sink([&frames](const engine::FrameInput& in) { frames.frame(in); });
      eng.set_frame_thread_end([&frames] { frames.finish(); });
    }
    const double t0 = monotonic_seconds();
    eng.start();
    sleep_until_seconds(t0 + seconds);
    eng.stop();
    const double wall = monotonic_seconds() - t0;
    const engine::HapticLoop& loop = eng.haptic();
    const engine::SoftWorld& soft = *eng.soft();
    state.counters["elements"] = static_cast<double>(scene.soft[0]->mesh.element_count());
    state.counters["nodes"] = static_cast<double>(scene.soft[0]->mesh.node_count());
    state.counters["tick_p50_us"] = 1e6 * loop.compute_time().quantile(0.5);
    state.counters["tick_p99_us"] = 1e6 * loop.compute_time().quantile(0.99);
    state.counters["tick_p99_9_us"] = 1e6 * loop.compute_time().quantile(0.999);
    state.counters["tick_max_us"] = 1e6 * loop.compute_time().max();
    state.counters["period_p99_9_us"] = 1e6 * loop.period().quantile(0.999);
    state.counters["missed"] = static_cast<double>(loop.counters().missed_deadlines);
    state.counters["soft_hz"] = static_cast<double>(soft.body(0).steps()) / wall;
    // (the histogram's bins end at 10 ms: the mean and the largest step, not quantiles)
    state.counters["soft_step_ms_mean"] = 1e3 * soft.step_time().mean();
    state.counters["soft_step_ms_max"] = soft.step_ms_max();
    state.counters["soft_busy"] =
        soft.step_time().mean() * static_cast<double>(soft.body(0).steps()) / wall;
    state.counters["dropped_steps"] = static_cast<double>(eng.counters().physics_dropped_steps);
    state.counters["frames"] = frames.frames_written();
    state.counters["fps"] = frames.frames_written() / wall;
    state.SetLabel("SCHED_FIFO: " + loop.realtime().sched_fifo);
  }
}
// 10,800 elements (2.7 mm cells), 5,184 (3.4 mm), 3,000 (4 mm), 1,536 (5 mm, the
// shipped), 648 (6.7 mm), 450 (8 mm)
BENCHMARK(BM_SoftTickRealTime)
    ->Args({2700, 1})
    ->Args({3400, 1})
    ->Args({4000, 1})
    ->Args({5000, 1})
    ->Args({6700, 1})
    ->Args({8000, 1})
    ->Args({2700, 0})
    ->Args({3400, 0})
    ->Args({4000, 0})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// n pegs (10 mm square, 40 mm tall) standing in a grid on a plate
engine::SceneModel peg_field(int n) {
  std::string yaml = "name: pegs\nobjects:\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    const double x = 0.02 * (i % side - side / 2), y = 0.02 * (i / side - side / 2);
    yaml += "  - name: peg" + std::to_string(i) +
            "\n    primitive: box\n    half_extent_m: [0.005, 0.005, 0.02]\n"
            "    pose: { position_m: [" +
            std::to_string(x) + ", " + std::to_string(y) +
            ", 0.023] }\n    body: { dynamic: true, mass_kg: 0.03, shape: box }\n";
  }
  const double half = 0.01 * side + 0.02;
  yaml += "  - name: plate\n    primitive: box\n    half_extent_m: [" + std::to_string(half) +
          ", " + std::to_string(half) + ", 0.003]\n";
  return engine::compile_scene(engine::parse_scene_text(yaml, "pegs.yaml"));
}

void BM_BulletStepPegs(benchmark::State& state) {
  const engine::SceneModel scene = peg_field(static_cast<int>(state.range(0)));
  engine::PhysicsWorld world(scene);
  for (int k = 0; k < 200; ++k) world.step();  // settle
  for (auto _ : state) world.step();
  state.counters["bodies"] = static_cast<double>(world.bodies().size());
}
BENCHMARK(BM_BulletStepPegs)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// resident memory of this process [MB]
double rss_mb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

// the soak (not a test): the default scene in real time with physics and frames for
// HAPTO_SOAK_S seconds (default 600), its hand path repeated; memory after a 30 s warm-up
// and at the end
void BM_Soak(benchmark::State& state) {
  const char* env = std::getenv("HAPTO_SOAK_S");
  const double seconds = env ? std::atof(env) : 600.0;
  const engine::SceneModel scene = default_scene();
  for (auto _ : state) {
    engine::RunDef run = scene.def.run;
    // the hand path, over and over
    const std::vector<engine::HandWaypoint> once = run.hand;
    const double period = once.back().t_s + 0.5;
    for (int rep = 1; rep * period < seconds + period; ++rep) {
      for (engine::HandWaypoint w : once) {
        w.t_s += rep * period;
        run.hand.push_back(w);
      }
    }
    PathDevice dev(run);
    dev.open();
    engine::Engine eng(scene, dev, engine::engine_def_for(scene));
    view::SceneFramesDef fd;
    fd.folder = (std::filesystem::temp_directory_path() / "hapto_soak_frames").string();
    fd.width = 320;
    fd.height = 240;
    view::SceneFrames frames(scene, fd);
    eng.set_frame_sink([&frames](const engine::FrameInput& in) { frames.frame(in); });
    eng.set_frame_thread_end([&frames] { frames.finish(); });
    eng.start();
    const double t0 = monotonic_seconds();
    sleep_until_seconds(t0 + std::min(30.0, seconds));
    const double rss_warm = rss_mb();
    sleep_until_seconds(t0 + seconds);
    const double rss_end = rss_mb();
    eng.stop();
    const engine::HapticLoop& loop = eng.haptic();
    state.counters["seconds"] = seconds;
    state.counters["missed"] = static_cast<double>(loop.counters().missed_deadlines);
    state.counters["watchdog"] = static_cast<double>(loop.counters().watchdog_events);
    state.counters["tick_p99_9_us"] = 1e6 * loop.compute_time().quantile(0.999);
    state.counters["period_max_us"] = 1e6 * loop.period().max();
    state.counters["frames"] = frames.frames_written();
    state.counters["steps"] = static_cast<double>(eng.counters().physics_steps);
    state.counters["rss_warm_mb"] = rss_warm;
    state.counters["rss_growth_mb"] = rss_end - rss_warm;
  }
}
BENCHMARK(BM_Soak)->Iterations(1)->Unit(benchmark::kSecond);

// `hapto run` on the embedded default, the program as a user runs it (4 s of virtual time,
// frames on; the process's start-up included)
void BM_MainJobDefault(benchmark::State& state) {
  const std::string out = (std::filesystem::temp_directory_path() / "hapto_bench_run").string();
  const std::string cmd = std::string(HAPTO_PROGRAM) + " run --out " + out + " --force >/dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("hapto run failed");
  }
}
BENCHMARK(BM_MainJobDefault)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
