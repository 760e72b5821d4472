// run_command.cpp: a scene on the dual-rate engine, with frames, trace and summary.
//
// With the simulated device the run is in virtual time unless --realtime (two threads
// on the wall clock, as with a real device). SIGINT, SIGTERM, SIGHUP or SIGPIPE fades the
// force out, then everything written so far is closed and the summary is still written.
// No output replaces an input or another output (report_files.hpp).
#include "cli/run_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "cli/run_trace.hpp"
#include "hapto/core/clock.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/runtime/run_health.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/view/scene_frames.hpp"
#include "hapto/view/scene_render.hpp"

namespace hapto::cli {

namespace {

// the one piece of process-wide state: a signal asked for a stop
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

// the signals that end a run cleanly: ^C, kill, a closed terminal, a closed pipe
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

struct SignalGuard {
  struct sigaction old[std::size(kStopSignals)]{};
  SignalGuard() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t k = 0; k < std::size(kStopSignals); ++k) {
      sigaction(kStopSignals[k], &sa, &old[k]);
    }
  }
  ~SignalGuard() {
    for (std::size_t k = 0; k < std::size(kStopSignals); ++k) {
      sigaction(kStopSignals[k], &old[k], nullptr);
    }
  }
};

// what the run writes into --out (frames/ is a folder)
const std::vector<std::string> kRunOutputs = {"summary.json", "trace.csv",    "force.png",
                                              "force.svg",    "position.png", "position.svg",
                                              "frames"};

// the files a run reads: the scene and its assets, the device model, the serial port
std::vector<std::string> run_inputs(const engine::SceneModel& scene, bool have_scene,
                                    const device::DeviceSpec& device) {
  std::vector<std::string> in = scene_inputs(scene, have_scene);
  if (!device.file.empty()) in.push_back(device.file);
  return in;
}

// the recording replaces neither an input nor another output, and only an earlier recording
void check_record_path(const std::string& rec, const std::string& out,
                       const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs) {
    if (same_file(rec, in)) {
      throw UsageError("--record: '" + rec + "' is this run's input '" + in +
                       "': a recording never replaces an input");
    }
  }
  for (const std::string& name : kRunOutputs) {
    if (within(rec, std::filesystem::path(out) / name)) {
      throw UsageError("--record: '" + rec + "' is the run's own " + name + " in --out '" + out +
                       "'");
    }
  }
  std::error_code ec;
  if (std::filesystem::is_directory(rec, ec) || within(out, rec)) {
    throw UsageError("--record: '" + rec + "' is a folder");
  }
  if (std::filesystem::is_regular_file(rec, ec) && !engine::is_recording_file(rec)) {
    throw UsageError("--record: '" + rec +
                     "' exists and is not a hapto recording (a recording replaces only an "
                     "earlier recording)");
  }
}

// the recording of a run of `hands` devices: FILE and each other hand's file beside it
// (a device or FIFO takes one hand's stream only: the others need files beside it)
void check_record_paths(const std::string& rec, std::size_t hands, const std::string& out,
                        const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (hands > 1 && std::filesystem::exists(rec, ec) && !std::filesystem::is_regular_file(rec, ec) &&
      !std::filesystem::is_directory(rec, ec)) {
    throw UsageError("--record: '" + rec + "' is not a regular file: a run of " +
                     std::to_string(hands) + " devices writes one file per hand beside it");
  }
  for (std::size_t i = 0; i < hands; ++i)
    check_record_path(engine::recording_hand_path(rec, i), out, inputs);
}

void progress(double done, double total) {
  if (!isatty(2) || total <= 0.0) return;
  const int width = 40;
  const int filled = static_cast<int>(width * std::min(1.0, done / total));
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f s / %.1f s", filled,
               "########################################", width - filled, "", done, total);
  std::fflush(stderr);
}

// a device of the run, opened once: a simulated one held by the scene's scripted hand
// `hand` (the delta of a model, or the ideal point mass), or a real one
std::unique_ptr<device::HapticDevice> open_run_device(const engine::SceneModel& scene,
                                                      const device::DeviceSpec& spec, bool realtime,
                                                      const engine::HapticLoopDef& loop,
                                                      std::size_t hand = 0) {
  switch (spec.kind) {
    case device::DeviceKind::sim:
      return std::make_unique<device::KinematicDevice>(
          engine::open_scene_sim_device(scene, device::device_model_of(spec), !realtime, hand),
          engine::kinematic_def_of(loop));
    case device::DeviceKind::ideal: {
      device::IdealDeviceDef def;
      def.virtual_time = !realtime;
      return engine::open_scene_ideal_device(scene, def, hand);
    }
    case device::DeviceKind::pointer:
      throw UsageError(
          "--device pointer: the pointer is moved in a window: hapto view --device "
          "pointer");
    case device::DeviceKind::serial:
      break;
  }
  auto dev = device::make_haptic_device(spec, engine::kinematic_def_of(loop));
  dev->open();
  return dev;
}

}  // namespace

void write_devices_json(Json& j, const engine::Engine& engine,
                        const std::vector<std::string>& device_names) {
  j.begin_array("devices");
  for (std::size_t i = 0; i < engine.hand_count(); ++i) {
    const engine::HapticLoop& hand = engine.haptic(i);
    j.begin_object();
    j.value("name", device_names[i]);
    j.value("ticks", static_cast<long long>(hand.counters().ticks));
    j.value("max_force_n", hand.max_force_n());
    j.value("missed_deadlines", static_cast<long long>(hand.counters().missed_deadlines));
    j.value("watchdog_events", static_cast<long long>(hand.counters().watchdog_events));
    j.value("device_faults", static_cast<long long>(hand.counters().device_faults));
    j.end_object();
  }
  j.end_array();
}

SceneChoice choose_scene_and_device(const Args& args) {
  SceneChoice c;
  c.have_scene = !args.positional().empty();
  c.scene_file = c.have_scene ? args.positional()[0] : "scenes/default.yaml";
  c.scene = c.have_scene ? engine::load_scene(c.scene_file)
                         : engine::compile_scene(engine::parse_scene_text(
                               embedded_default_scene_yaml(), "scenes/default.yaml (embedded)"));
  c.device_name = args.text("--device", c.scene.def.device);
  const engine::SceneDef& d = c.scene.def;
  c.device_spec = args.has("--device")
                      ? device::parse_device_spec(c.device_name, "--device")
                      : device::parse_device_spec(c.device_name, d.device_at.file, d.device_at.line,
                                                  d.device_at.column, d.device_at.field);
  return c;
}

int run_run_command(const std::vector<std::string>& argv) {
  Args args(
      "run", argv,
      {{"--duration", "S", "seconds to run (default: the scene's; a real device: until ^C)"},
       {"--device", "NAME", "sim, sim:MODEL.yaml, ideal or serial:PATH (default: the scene's)"},
       {"--realtime", "", "run on the wall clock, two threads (a real device always does)"},
       {"--virtual-time", "", "run the simulated device on virtual time (the default)"},
       {"--out", "DIR", "output folder (default hapto-out/run)"},
       {"--record", "FILE", "record the run for replay (hapto replay)"},
       {"--size", "WxH", "frame size (default 640x480)"},
       {"--no-frames", "", "run without rendering"},
       kForceFlag,
       {"--json", "", "print the summary as one JSON object on stdout"}},
      1);
  if (args.help()) {
    std::cout << args.usage(
        "hapto run [SCENE]: the scene on the dual-rate engine: the haptic loop at its rate\n"
        "beside Bullet and frames. No SCENE: the embedded scenes/default.yaml. Writes frames/,\n"
        "trace.csv, force.png, position.png and summary.json into the output folder.");
    return 0;
  }
  // the scene, the device, the mode
  const SceneChoice choice = choose_scene_and_device(args);
  const bool have_scene = choice.have_scene;
  const std::string& scene_file = choice.scene_file;
  const engine::SceneModel& scene = choice.scene;
  const std::string& device_name = choice.device_name;
  const device::DeviceSpec& device_spec = choice.device_spec;
  const bool simulated = device_spec.simulated();
  if (args.has("--realtime") && args.has("--virtual-time")) {
    throw UsageError("--realtime and --virtual-time: choose one");
  }
  if (!simulated && args.has("--virtual-time")) {
    throw UsageError("--virtual-time: only the simulated device runs on virtual time");
  }
  const bool realtime = !simulated || args.has("--realtime");
  const double duration =
      args.number("--duration", simulated ? scene.def.run.duration_s : 0.0, 0.0, 86400.0);
  if ((simulated || duration != 0.0) && duration < 1e-3) {
    throw UsageError(
        "--duration: expected 0.001 <= S <= 86400 seconds (0 on a real device: "
        "until stopped)");
  }
  int width = 640, height = 480;
  args.frame_size(width, height);
  // the outputs: none replaces an input or another output (the default folder is reused)
  const std::string out = args.text("--out", "hapto-out/run");
  const std::vector<std::string> inputs = run_inputs(scene, have_scene, device_spec);
  // with several devices, one file per hand: FILE and its siblings (docs/engine.md)
  const std::size_t hands = 1 + scene.def.more_hands.size();
  if (args.has("--record")) check_record_paths(args.text("--record"), hands, out, inputs);
  engine::EngineDef def = engine::engine_def_for(scene);
  if (args.has("--no-frames")) def.frame_rate_hz = 0.0;
  // the devices: the first as --device or the scene says, the others as their devices[i]
  std::vector<std::unique_ptr<device::HapticDevice>> devices;
  std::vector<std::string> device_names{device_name};
  devices.push_back(open_run_device(scene, device_spec, realtime, def.haptic));
  for (std::size_t i = 0; i < scene.def.more_hands.size(); ++i) {
    const engine::SceneHandDef& h = scene.def.more_hands[i];
    const device::DeviceSpec spec = device::parse_device_spec(
        h.device, h.device_at.file, h.device_at.line, h.device_at.column, h.device_at.field);
    if (spec.simulated() != simulated)
      throw UsageError(h.device_at.file + ":" + std::to_string(h.device_at.line) + ": " +
                       h.device_at.field + ": '" + h.device + "' beside '" + device_name +
                       "': a run's devices are all simulated or all real");
    devices.push_back(open_run_device(scene, spec, realtime, def.more_hands[i], i + 1));
    device_names.push_back(h.device);
  }
  prepare_out_dir(args, "hapto-out/run", kRunOutputs, inputs);

  // the engine, its frames and its trace
  std::vector<device::HapticDevice*> device_ptrs;
  for (const auto& d : devices) device_ptrs.push_back(d.get());
  engine::Engine engine(scene, device_ptrs, def);
  if (args.has("--record")) {
    try {
      engine.record(args.text("--record"), scene_file, device_names);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--record: ") + e.what());
    }
  }
  view::SceneFramesDef fd;
  fd.folder = (std::filesystem::path(out) / "frames").string();
  fd.width = width;
  fd.height = height;
  fd.enabled = def.frame_rate_hz > 0.0;
  view::SceneFrames frames(scene, fd);
  if (def.frame_rate_hz > 0.0) {
    engine.set_frame_sink([&frames](const engine::FrameInput& in) { frames.frame(in); });
    engine.set_frame_thread_end([&frames] { frames.finish(); });
  }
  RunTrace trace(static_cast<std::size_t>(std::min(duration, 600.0) * def.haptic.rate_hz) + 16);
  engine.set_trace_sink([&trace](const engine::HapticState& s) { trace.add(s); });

  // run until the duration or a signal; a stop fades the force out first
  SignalGuard signals;
  double t0 = monotonic_seconds();
  double ran = 0.0;
  if (!realtime) {
    const double chunk = 0.05;
    while (ran < duration - 1e-9 && !g_stop_signal) {
      const double step = std::min(chunk, duration - ran);
      engine.run_for(step);
      ran += step;
      progress(ran, duration);
    }
    if (g_stop_signal) {
      engine.request_stop();
      for (int k = 0; k < 100 && !engine.stopped(); ++k) engine.run_for(0.01);
    }
    frames.finish();
  } else {
    engine.start();
    t0 = monotonic_seconds();  // the loop runs from here (start() sets up memory locking first)
    while (!g_stop_signal && (duration <= 0.0 || monotonic_seconds() - t0 < duration)) {
      sleep_until_seconds(monotonic_seconds() + 0.02);
      progress(monotonic_seconds() - t0, duration);
    }
    engine.stop();
    ran = monotonic_seconds() - t0;
  }
  if (isatty(2)) std::fprintf(stderr, "\n");
  const double wall_s = monotonic_seconds() - t0;

  // files: the trace and its plots, then the summary (each written whole or not at all)
  std::string files_error;
  try {
    trace.write_files(out);
  } catch (const std::exception& e) {
    files_error = e.what();
  }
  const engine::HapticLoop& loop = engine.haptic();
  const engine::LoopCounters& c = loop.counters();
  const engine::RunHealth health = engine::assess_run(loop, scene);
  const double haptic_rate = health.haptic_rate_hz;
  Json j;
  j.begin_object();
  j.value("scene", scene_file);
  j.value("device", device_name);
  j.value("mode", realtime ? "realtime" : "virtual-time");
  j.value("duration_s", realtime ? ran : duration);
  j.value("wall_time_s", wall_s);
  j.value("haptic_rate_hz", haptic_rate);
  j.value("ticks", static_cast<long long>(c.ticks));
  j.value("tick_us_p50", 1e6 * loop.compute_time().quantile(0.5));
  j.value("tick_us_p99", 1e6 * loop.compute_time().quantile(0.99));
  j.value("tick_us_p99_9", 1e6 * loop.compute_time().quantile(0.999));
  j.value("tick_us_max", 1e6 * loop.compute_time().max());
  j.value("period_us_p99", 1e6 * loop.period().quantile(0.99));
  for (const engine::FaultCounter& f : engine::fault_counters(c))
    j.value(f.key, static_cast<long long>(f.value));
  j.value("device_failed", health.device_failed);
  j.begin_array("warnings");
  for (const std::string& w : health.warnings) j.value(nullptr, w);
  j.end_array();
  j.value("max_force_n", trace.max_force_n());
  j.value("energy_into_hand_j", trace.energy_into_hand_j());
  j.value("frames_rendered", frames.frames_written());
  j.value("physics_steps", static_cast<long long>(engine.counters().physics_steps));
  j.value("physics_step_us_p50", 1e6 * engine.physics_step_time().quantile(0.5));
  j.value("physics_step_us_p99", 1e6 * engine.physics_step_time().quantile(0.99));
  j.value("dynamic_bodies",
          static_cast<long long>(engine.physics() ? engine.physics()->bodies().size() : 0));
  // the soft bodies (docs/soft.md, In scenes): each soft step's time, the bodies frozen by a
  // blow-up and their faults, the largest node displacement from rest at the end
  const engine::SoftWorld* soft = engine.soft();
  j.value("soft_bodies", static_cast<long long>(soft ? soft->size() : 0));
  j.value("soft_faults", static_cast<long long>(soft ? soft->faults() : 0));
  j.value("soft_frozen", static_cast<long long>(soft ? soft->frozen() : 0));
  j.value("soft_steps", static_cast<long long>(soft ? soft->step_time().count() : 0));
  j.value("soft_step_ms_p50", soft ? 1e3 * soft->step_time().quantile(0.5) : 0.0);
  j.value("soft_step_ms_p99", soft ? 1e3 * soft->step_time().quantile(0.99) : 0.0);
  j.value("soft_step_ms_max", soft ? soft->step_ms_max() : 0.0);
  double soft_max_m = 0.0;
  for (std::size_t i = 0; soft && i < soft->size(); ++i)
    soft_max_m = std::max(soft_max_m, soft->max_displacement_m(i));
  j.value("soft_max_displacement_m", soft_max_m);
  // every device (the keys above are the first's)
  write_devices_json(j, engine, device_names);
  j.value("renderer", frames.renderer_name());
  if (frames.error()) j.value("frames_error", *frames.error());
  if (engine.recorder()) {
    j.value("recording", engine.recorder()->path());
    j.begin_array("recordings");  // every hand's file, the first's first
    for (std::size_t i = 0; engine.recorder(i); ++i) j.value(nullptr, engine.recorder(i)->path());
    j.end_array();
  }
  if (!engine.recording_error().empty()) j.value("recording_error", engine.recording_error());
  if (!files_error.empty()) j.value("files_error", files_error);
  j.value("stopped_by_signal", g_stop_signal != 0);
  j.value("out_dir", out);
  j.end_object();
  const std::string summary_error = write_summary_json(out, j.str());
  if (args.has("--json")) {
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "hapto run: %s on %s (%s), %.2f s: %llu ticks at %.0f Hz, tick p50 %.1f us "
        "p99 %.1f us max %.1f us; %llu missed deadlines, %llu watchdog events, faults: %llu "
        "device, %llu kinematic, %llu joint limit, %llu non-finite, %llu runaway; max force "
        "%.2f N; %d frames, %llu physics steps -> %s\n",
        scene_file.c_str(), device_name.c_str(), realtime ? "real time" : "virtual time",
        realtime ? ran : duration, static_cast<unsigned long long>(c.ticks), haptic_rate,
        1e6 * loop.compute_time().quantile(0.5), 1e6 * loop.compute_time().quantile(0.99),
        1e6 * loop.compute_time().max(), static_cast<unsigned long long>(c.missed_deadlines),
        static_cast<unsigned long long>(c.watchdog_events),
        static_cast<unsigned long long>(c.device_faults),
        static_cast<unsigned long long>(c.kinematic_faults),
        static_cast<unsigned long long>(c.joint_limit_faults),
        static_cast<unsigned long long>(c.non_finite), static_cast<unsigned long long>(c.runaway),
        trace.max_force_n(), frames.frames_written(),
        static_cast<unsigned long long>(engine.counters().physics_steps), out.c_str());
  }
  for (const std::string* e :
       {static_cast<const std::string*>(&files_error),
        static_cast<const std::string*>(&summary_error), &engine.recording_error()}) {
    if (!e->empty()) std::fprintf(stderr, "hapto run: %s\n", e->c_str());
  }
  if (frames.error()) std::fprintf(stderr, "hapto run: %s\n", frames.error()->c_str());
  std::fflush(stdout);  // while SIGPIPE still stops cleanly; main reports a failed write
  for (const std::string& w : health.warnings)
    std::fprintf(stderr, "hapto run: warning: %s\n", w.c_str());
  if (!files_error.empty() || !summary_error.empty()) return 4;
  return health.device_failed ? 1 : 0;  // a run the device did not serve is no good run
}

}  // namespace hapto::cli
