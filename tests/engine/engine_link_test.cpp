// engine_link_test.cpp: the dual-rate engine on the serial link when the link goes bad.
//
//   Engine (haptic thread, real time) <== pty ==> hapto-emulator (--close-after-ms 500 |
//                                                  --corrupt-every 40)
//
// Expected properties: when the emulator closes the link mid-run, every later tick reads
// nothing and commands zero torque (counted as device faults), the loop keeps its
// period and stop() returns promptly; when it corrupts every 40th frame, the corrupt
// frames are dropped by the decoder, nothing non-finite reaches the torques, and the
// loop keeps running. And the user's path: `hapto run --device serial:PATH` on the
// emulator runs the scene in real time.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../cli/run_hapto.hpp"
#include "hapto/device/device.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "tests/device/emulator_process.hpp"
#include "tests/wait_until.hpp"

namespace hapto::engine {
namespace {

using testing_emulator::Emulator;

SceneModel floor_scene() {
  return compile_scene(parse_scene_text(
      "name: floor\nwalls:\n"
      "  - { point_m: [0.045, 0.0, -0.01], normal: [0, 0, 1], stiffness_n_per_m: 800 }\n",
      "floor.yaml"));
}

EngineDef realtime_def(const SceneModel& scene) {
  EngineDef def = engine_def_for(scene);
  def.haptic.sched_fifo = false;
  def.haptic.lock_memory = false;
  def.frame_rate_hz = 0.0;
  return def;
}

// the floor scene in real time on the emulator (started with `flags`) until `done` holds
// of the running loop (readiness, not a wall-clock time: a loaded machine gets there late)
struct LinkRun {
  bool done = false;  // `done` held before the hang bound
  LoopCounters counters;
  bool ramped_down = false;        // stop() faded out, not cut short by its bound
  device::JointCommand last_sent;  // the last command sent
};
template <typename Done>
LinkRun run_on_emulator(const std::vector<std::string>& flags, Done done) {
  Emulator emu(flags);
  const SceneModel scene = floor_scene();
  auto dev = device::open_device("serial:" + emu.path());
  dev->open();
  Engine engine(scene, *dev, realtime_def(scene));
  engine.start();
  LinkRun out;
  out.done = hapto_test::wait_until([&] { return done(engine.haptic()); });
  engine.stop();
  out.ramped_down = engine.stopped();
  out.counters = engine.haptic().counters();
  out.last_sent = dev->last_sent();
  return out;
}

TEST(EngineLink, LinkClosedMidRunGivesZeroTorqueAndTheLoopGoesOn) {
  // 300 failed reads after the close at 0.5 s: the loop went on ticking without a link
  const LinkRun run = run_on_emulator({"--close-after-ms", "500"}, [](const HapticLoop& loop) {
    return loop.device_faults_now() > 300;
  });
  ASSERT_TRUE(run.done);
  EXPECT_TRUE(run.ramped_down);  // stop() returned by fading out, the link gone
  const LoopCounters& c = run.counters;
  EXPECT_GT(c.ticks, c.device_faults);  // the ticks before the close read the link
  EXPECT_EQ(c.non_finite, 0u);
  EXPECT_EQ(run.last_sent.tau.norm(), 0.0);
}

TEST(EngineLink, CorruptFramesAreDroppedAndNothingNonFiniteIsSent) {
  // 1000 ticks: ~25 corrupt frames among them
  const LinkRun run = run_on_emulator(
      {"--corrupt-every", "40"}, [](const HapticLoop& loop) { return loop.ticks_now() >= 1000; });
  ASSERT_TRUE(run.done);
  const LoopCounters& c = run.counters;
  EXPECT_GE(c.ticks, 1000u);
  EXPECT_EQ(c.non_finite, 0u);
  EXPECT_EQ(c.kinematic_faults, 0u);
  EXPECT_TRUE(run.last_sent.tau.allFinite());
}

// where a `hapto run` of this test process writes (a folder it may create)
std::filesystem::path run_out_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("hapto_run_" + name + "_" + std::to_string(getpid()));
}

// `hapto run scenes/wall.yaml --device serial:PTY` on the emulator for seconds, --json
hapto_test::Result hapto_run_wall_scene(const Emulator& emu, double seconds,
                                        const std::filesystem::path& out) {
  return hapto_test::run("run " HAPTO_SOURCE_DIR "/scenes/wall.yaml --device serial:" + emu.path() +
                         " --duration " + std::to_string(seconds) + " --no-frames --json --out " +
                         out.string());
}

//   hapto run scenes/wall.yaml --device serial:PTY  <== pty ==>  hapto-emulator
// Expected properties: exit 0, a real-time run (the serial device forces it) at the
// scene's 1 kHz, device faults only from the odd late frame, nothing non-finite, the
// summary written.
TEST(EngineLink, HaptoRunDrivesTheEmulatorOverTheSerialLink) {
  // (the emulator's watchdog at 1 s rather than 10 ms: on this shared 2-core machine both
  // processes' threads stall for tens of milliseconds under a parallel ctest, and each
  // such stall would trip it; what trips it is tested in serial_test.cpp)
  // (and the firmware's loop in the real-time class where allowed, as on the
  // microcontroller: beside other load the pace is the subject, not the machine)
  Emulator emu({"--watchdog-ms", "1000", "--sched-fifo", "70"});
  const std::filesystem::path out = run_out_dir("serial");
  const hapto_test::Result r = hapto_run_wall_scene(emu, 1.0, out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"mode\": \"realtime\""), std::string::npos) << r.out;
  EXPECT_GT(hapto_test::json_number(r.out, "ticks"), 600.0);  // of ~1000: sanitizer margin
  // the rate counts the ticks the device served: a late frame is a tick not served
  const double served =
      hapto_test::json_number(r.out, "served_ticks") / hapto_test::json_number(r.out, "ticks");
  EXPECT_NEAR(hapto_test::json_number(r.out, "haptic_rate_hz"), 1000.0 * served, 50.0);
  // a state frame the emulator sends late (its own tick stalled on this shared machine) is
  // a failed read on the host: zero torque that tick, counted. 0-4 % of the ticks here
  // under a parallel ctest beside other real-time tests; most ticks must have read
  EXPECT_LT(hapto_test::json_number(r.out, "device_faults"),
            0.25 * hapto_test::json_number(r.out, "ticks"));
  EXPECT_EQ(hapto_test::json_number(r.out, "non_finite"), 0.0);
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
  std::filesystem::remove_all(out);
}

// how far the force in trace.csv rises above the fade-in's line rate_n_per_s (t - t_resume)
// over the ramp_s after the first tick past t_resume, the device time the link resumed;
// the force of that first tick goes to *first_n [N]
double above_fade_in(const std::filesystem::path& trace_csv, double t_after, double rate_n_per_s,
                     double ramp_s, double* first_n) {
  std::ifstream in(trace_csv);
  std::string line;
  std::getline(in, line);  // the header: t_s, tool (3), proxy (3), force (3), ...
  double worst = -1e300, t_resume = -1.0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() < 10 || v[0] <= t_after) continue;
    const double t = v[0], f = std::sqrt(v[7] * v[7] + v[8] * v[8] + v[9] * v[9]);
    if (t_resume < 0.0) {
      t_resume = t;
      *first_n = f;
    }
    if (t > t_resume + ramp_s) break;
    worst = std::max(worst, f - rate_n_per_s * (t - t_resume));
  }
  return worst;
}

//   hapto run scenes/wall.yaml --device serial:PTY  <== pty ==>  hapto-emulator
//                                                    --stall-after-ms 200 --stall-ms 600
// An emulated hand (300 N/m) holds the handle where it starts, 1.5 cm above the floor.
// Expected properties: during the stall every read fails (zero torque, counted) and the
// limp handle sinks under the hand into the floor; when frames resume the force fades
// back in as at start: under the line max_force_n per force_ramp_s (20 N per 0.5 s) from
// the first frame after the stall. (Before, it jumped 0 -> 20 N in one tick.) The run is
// judged good unless the device faulted on most ticks (a loaded machine can make the
// emulator lag that much: then the run must say its device failed).
TEST(EngineLink, HaptoRunDrivesTheEmulatorThroughAStallAndTheForceFadesBackIn) {
  Emulator emu({"--watchdog-ms", "1000", "--hand", "300", "--stall-after-ms", "200", "--stall-ms",
                "600", "--sched-fifo", "70"});
  const std::filesystem::path out = run_out_dir("stall");
  const hapto_test::Result r = hapto_run_wall_scene(emu, 3.0, out);
  // the run's verdict: a good run, or (a machine so loaded that the emulator lagged beyond
  // the stall on most ticks) a run that says its device failed; never anything else
  const bool failed = r.out.find("\"device_failed\": true") != std::string::npos;
  ASSERT_TRUE(r.status == 0 ? !failed : (r.status == 1 && failed)) << r.out;
  ASSERT_GT(hapto_test::json_number(r.out, "device_faults"), 300.0) << r.out;  // the stall
  ASSERT_GT(hapto_test::json_number(r.out, "served_ticks"), 300.0) << r.out;   // and after it
  EXPECT_GT(hapto_test::json_number(r.out, "max_force_n"), 3.0) << r.out;      // it came back
  // after device time 0.8 s the frames come again: under the line 20 N per 0.5 s from there
  double first_n = -1.0;
  EXPECT_LT(above_fade_in(out / "trace.csv", 0.8, 20.0 / 0.5, 0.5, &first_n), 0.05) << r.out;
  EXPECT_LT(first_n, 0.05);  // (it was 20 N at once)
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace hapto::engine
