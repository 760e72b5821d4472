// view_command.cpp: `hapto view [SCENE]`: the scene on the real-time engine in a window.
//
// The engine runs its two threads on the wall clock as `hapto run --realtime` does; the
// window is drawn on this (the main) thread from what the physics/graphics thread hands the
// frame sink. Closing the window, the quit key, --duration or SIGINT/SIGTERM/SIGHUP all end
// the run the same way: Engine::stop() fades the force out, the recording is drained and
// closed, and the summary is written. No display: the reason, exit status 2.
#include "cli/view_command.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "cli/run_command.hpp"
#include "hapto/core/clock.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/device/sim/pointer_device.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/view/live_view.hpp"

namespace hapto::cli {

namespace {

volatile std::sig_atomic_t g_view_signal = 0;
extern "C" void on_view_signal(int sig) { g_view_signal = sig; }

struct ViewSignals {
  static constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old[3]{};
  ViewSignals() {
    g_view_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_view_signal;
    sigemptyset(&sa.sa_mask);
    for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &sa, &old[k]);
  }
  ~ViewSignals() {
    for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &old[k], nullptr);
  }
};

// the pointer: in the box of the scene's device (its model's workspace; the built-in
// model's for a device without one), starting where the scene's hand starts
std::unique_ptr<device::PointerDevice> open_pointer(const engine::SceneModel& scene,
                                                    double rate_hz) {
  device::PointerDeviceDef def;
  const std::optional<device::DeviceModel> model = engine::simulated_device_model(scene.def.device);
  def.workspace = model ? model->workspace : device::default_device_model().workspace;
  def.start_position = def.workspace.centre;
  const device::HandDef hand = engine::scripted_hand(scene.def.run);
  if (hand.active && hand.target) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    hand.target(0.0, def.start_position, v);
  }
  def.rate_hz = rate_hz;
  auto dev = std::make_unique<device::PointerDevice>(def);
  dev->open();
  return dev;
}

std::unique_ptr<device::HapticDevice> open_view_device(const engine::SceneModel& scene,
                                                       const device::DeviceSpec& spec,
                                                       const engine::HapticLoopDef& loop) {
  switch (spec.kind) {
    case device::DeviceKind::sim:
      return std::make_unique<device::KinematicDevice>(
          engine::open_scene_sim_device(scene, device::device_model_of(spec), false),
          engine::kinematic_def_of(loop));
    case device::DeviceKind::ideal: {
      device::IdealDeviceDef def;
      def.virtual_time = false;
      return engine::open_scene_ideal_device(scene, def);
    }
    case device::DeviceKind::pointer:
      return open_pointer(scene, loop.rate_hz);
    case device::DeviceKind::serial:
      break;
  }
  auto dev = device::make_haptic_device(spec, engine::kinematic_def_of(loop));
  dev->open();
  return dev;
}

}  // namespace

int run_view_command(const std::vector<std::string>& argv) {
  Args args("view", argv,
            {{"--device", "NAME",
              "pointer, sim, sim:MODEL.yaml, ideal or serial:PATH (default: "
              "the scene's)"},
             {"--size", "WxH", "window size (default 960x720)"},
             {"--duration", "S", "close after S seconds (default: when the window is closed)"},
             {"--out", "DIR", "screenshots and summary.json (default hapto-out/view)"},
             {"--record", "FILE", "record the run for replay (hapto replay)"},
             kForceFlag,
             {"--json", "", "print the summary as one JSON object on stdout"}},
            1);
  if (args.help()) {
    std::cout << args.usage(
        "hapto view [SCENE]: the scene on the real-time engine in a window (docs/view.md).\n"
        "Mouse: left orbit, middle pan, wheel zoom; with --device pointer the right button\n"
        "drags the tool and the wheel (right button held) moves it in depth. Keys: R camera,\n"
        "P proxy, F force arrow, C contacts, W wireframe, H HUD, Space pause physics,\n"
        "S screenshot, Q or Esc quit. Needs a display (DISPLAY or WAYLAND_DISPLAY).");
    return 0;
  }
  // no display: say why before anything is loaded
  if (auto why = view::no_display_reason()) {
    std::cerr << "hapto view: " << *why << "\n";
    return 2;
  }
  const SceneChoice choice = choose_scene_and_device(args);
  const bool have_scene = choice.have_scene;
  const std::string& scene_file = choice.scene_file;
  const engine::SceneModel& scene = choice.scene;
  const std::string& device_name = choice.device_name;
  const device::DeviceSpec& spec = choice.device_spec;
  int width = 960, height = 720;
  if (args.has("--size")) args.frame_size(width, height);
  const double duration = args.number("--duration", 0.0, 0.0, 86400.0);
  const std::string out = prepare_out_dir(args, "hapto-out/view",
                                          {"screenshot_*.png", "screenshot_*.json", "summary.json"},
                                          scene_inputs(scene, have_scene))
                              .string();
  if (args.has("--record")) {
    const std::string rec = args.text("--record");
    std::error_code ec;
    if (std::filesystem::is_regular_file(rec, ec) && !engine::is_recording_file(rec)) {
      throw UsageError("--record: '" + rec +
                       "' exists and is not a hapto recording (a recording replaces only an "
                       "earlier recording)");
    }
  }

  // the window first: without one there is nothing to run
  view::LiveViewDef vd;
  vd.width = width;
  vd.height = height;
  vd.title = "hapto view: " + scene_file + " (" + device_name + ")";
  vd.screenshot_dir = out;
  std::unique_ptr<view::LiveView> window;
  try {
    window = std::make_unique<view::LiveView>(scene, vd);
  } catch (const view::WindowUnavailable& e) {
    std::cerr << "hapto view: " << e.what() << "\n";
    return 2;
  }

  // the engine on the wall clock, frames to the window
  engine::EngineDef def = engine::engine_def_for(scene);
  def.frame_rate_hz = 60.0;
  auto device = open_view_device(scene, spec, def.haptic);
  auto* pointer = dynamic_cast<device::PointerDevice*>(device.get());
  engine::Engine engine(scene, *device, def);
  if (args.has("--record")) {
    try {
      engine.record(args.text("--record"), scene_file, device_name);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--record: ") + e.what());
    }
  }
  engine.set_frame_sink([&window](const engine::FrameInput& in) { window->frame(in); });
  // what the run felt, from every state the physics thread sees (read after stop())
  long long states = 0, contact_states = 0;
  double max_force = 0.0;
  engine.set_trace_sink([&](const engine::HapticState& s) {
    ++states;
    if (s.in_contact) ++contact_states;
    max_force = std::max(max_force, s.force_W.norm());
  });

  ViewSignals signals;
  engine.start();
  const double t0 = monotonic_seconds();
  const view::LiveViewResult shown = window->run(engine, pointer, [&] {
    return g_view_signal != 0 || (duration > 0.0 && monotonic_seconds() - t0 >= duration);
  });
  engine.stop();  // the force fades out, the recording is drained
  const double ran = monotonic_seconds() - t0;
  window.reset();  // the window closes with its context

  const engine::HapticLoop& loop = engine.haptic();
  const engine::LoopCounters& c = loop.counters();
  const std::string end = g_view_signal != 0 ? "signal" : shown.end;
  Json j;
  j.begin_object();
  j.value("scene", scene_file);
  j.value("device", device_name);
  j.value("mode", "realtime");
  j.value("duration_s", ran);
  j.value("ended_by", end);
  j.value("haptic_rate_hz", ran > 0.0 ? static_cast<double>(c.ticks) / ran : 0.0);
  j.value("ticks", static_cast<long long>(c.ticks));
  j.value("tick_us_p50", 1e6 * loop.compute_time().quantile(0.5));
  j.value("tick_us_p99", 1e6 * loop.compute_time().quantile(0.99));
  j.value("watchdog_events", static_cast<long long>(c.watchdog_events));
  j.value("missed_deadlines", static_cast<long long>(c.missed_deadlines));
  j.value("contact", contact_states > 0);
  j.value("contact_fraction",
          states > 0 ? static_cast<double>(contact_states) / static_cast<double>(states) : 0.0);
  j.value("max_force_n", max_force);
  j.value("physics_steps", static_cast<long long>(engine.counters().physics_steps));
  j.value("frames_drawn", shown.frames_drawn);
  j.value("frame_rate_hz", shown.frame_rate_hz);
  j.value("draw_ms_p50", shown.draw_ms_p50);
  j.value("renderer", shown.renderer);
  j.value("screenshots", shown.screenshots);
  if (!shown.last_screenshot.empty()) j.value("last_screenshot", shown.last_screenshot);
  if (engine.recorder()) j.value("recording", engine.recorder()->path());
  if (!engine.recording_error().empty()) j.value("recording_error", engine.recording_error());
  j.value("out_dir", out);
  j.end_object();
  const std::string summary_error = write_summary_json(out, j.str());
  if (args.has("--json")) {
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "hapto view: %s on %s, %.2f s (%s): %llu ticks, tick p99 %.1f us, %llu watchdog "
        "events; contact %s (%.0f %% of the time), max force %.2f N; %lld frames at %.1f fps "
        "on %s -> %s\n",
        scene_file.c_str(), device_name.c_str(), ran, end.c_str(),
        static_cast<unsigned long long>(c.ticks), 1e6 * loop.compute_time().quantile(0.99),
        static_cast<unsigned long long>(c.watchdog_events), contact_states > 0 ? "yes" : "no",
        states > 0 ? 100.0 * static_cast<double>(contact_states) / static_cast<double>(states)
                   : 0.0,
        max_force, shown.frames_drawn, shown.frame_rate_hz, shown.renderer.c_str(), out.c_str());
  }
  if (!engine.recording_error().empty()) {
    std::fprintf(stderr, "hapto view: %s\n", engine.recording_error().c_str());
  }
  if (!summary_error.empty()) {
    std::fprintf(stderr, "hapto view: %s\n", summary_error.c_str());
    return 4;
  }
  return 0;
}

}  // namespace hapto::cli
