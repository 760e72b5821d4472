// view_command.cpp: `hapto view [SCENE]`: the scene on the real-time engine in a window.
//
// The engine runs its two threads on the wall clock as `hapto run --realtime` does; the
// window is drawn on this (the main) thread from what the physics/graphics thread hands the
// frame sink. Closing the window, the quit key, --duration or SIGINT/SIGTERM/SIGHUP all end
// the run the same way: Engine::stop() fades the force out, the recording is drained and
// closed, and the summary is written. No display: the reason, exit status 2. A take (the
// T key) records from the scene's start: the engine is stopped and a new one started
// recording into OUT/take_NNN.haptorec, which replays bit for bit; T again ends it while
// the run goes on.
#include "cli/view_command.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "cli/run_command.hpp"
#include "hapto/core/clock.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/device/sim/pointer_device.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/haptics/tick_stats.hpp"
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

// the device of the scene's hand `hand` (0: --device or the scene's first): a simulated
// one held by that hand's script on the wall clock, the pointer (the first hand only: one
// mouse moves one tool), or a real one
std::unique_ptr<device::HapticDevice> open_view_device(const engine::SceneModel& scene,
                                                       const device::DeviceSpec& spec,
                                                       const engine::HapticLoopDef& loop,
                                                       std::size_t hand = 0) {
  switch (spec.kind) {
    case device::DeviceKind::sim:
      return std::make_unique<device::KinematicDevice>(
          engine::open_scene_sim_device(scene, device::device_model_of(spec), false, hand),
          engine::kinematic_def_of(loop));
    case device::DeviceKind::ideal: {
      device::IdealDeviceDef def;
      def.virtual_time = false;
      return engine::open_scene_ideal_device(scene, def, hand);
    }
    case device::DeviceKind::pointer:
      if (hand > 0) {
        const engine::SourceLocation& at = scene.def.more_hands.at(hand - 1).device_at;
        throw InputError(at.file, at.line, at.column, at.field,
                         "'pointer' for device " + std::to_string(hand) +
                             ": one mouse moves one tool, only the first device may be the "
                             "pointer (hapto view --device pointer)");
      }
      return open_pointer(scene, loop.rate_hz);
    case device::DeviceKind::serial:
      break;
  }
  auto dev = device::make_haptic_device(spec, engine::kinematic_def_of(loop));
  dev->open();
  return dev;
}

// what a view's run did over its engines (one, and one more per take)
struct ViewTotals {
  std::uint64_t ticks = 0, watchdog_events = 0, missed_deadlines = 0, physics_steps = 0;
  std::unique_ptr<engine::DurationHistogram> compute =
      std::make_unique<engine::DurationHistogram>();
  long long states = 0, contact_states = 0, frames_drawn = 0;
  int engines = 0;
  double max_force_n = 0.0;
  std::vector<std::string> recordings;
  std::string recording_error;
  struct Hand {
    std::uint64_t ticks = 0;
    double max_force_n = 0.0;
  };
  std::vector<Hand> hands;  // each device's, over the engines

  // every state the physics thread sees (its trace sink)
  void felt(const engine::HapticState& s) {
    ++states;
    if (s.in_contact) ++contact_states;
    max_force_n = std::max(max_force_n, s.force_W.norm());
  }
  void shown(const view::LiveViewResult& r) { frames_drawn += r.frames_drawn; }
  // an engine after its stop()
  void ran(engine::Engine& e) {
    const engine::LoopCounters& c = e.haptic().counters();
    ticks += c.ticks;
    watchdog_events += c.watchdog_events;
    missed_deadlines += c.missed_deadlines;
    physics_steps += e.counters().physics_steps;
    compute->add(e.haptic().compute_time());
    ++engines;
    for (std::size_t i = 0; i < hands.size() && i < e.hand_count(); ++i) {
      hands[i].ticks += e.haptic(i).counters().ticks;
      hands[i].max_force_n = std::max(hands[i].max_force_n, e.haptic(i).max_force_n());
    }
    for (std::size_t i = 0; e.recorder(i); ++i) recordings.push_back(e.recorder(i)->path());
    if (!e.recording_error().empty()) recording_error = e.recording_error();
  }
  double contact_fraction() const {
    return states > 0 ? static_cast<double>(contact_states) / static_cast<double>(states) : 0.0;
  }
};

}  // namespace

int run_view_command(const std::vector<std::string>& argv) {
  Args args("view", argv,
            {{"--device", "NAME",
              "pointer, sim, sim:MODEL.yaml, ideal or serial:PATH (default: "
              "the scene's)"},
             {"--size", "WxH", "window size (default 960x720)"},
             {"--duration", "S", "close after S seconds (default: when the window is closed)"},
             {"--out", "DIR", "screenshots, takes and summary.json (default hapto-out/view)"},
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
        "S screenshot, T start/end a recorded take (DIR/take_NNN.haptorec, from the scene's\n"
        "start), Q or Esc quit. A scene of several devices (devices:) runs every one (the\n"
        "others held by their scripted hands; only the first may be the pointer). Needs a\n"
        "display (DISPLAY or WAYLAND_DISPLAY).");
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
  const std::string out =
      prepare_out_dir(args, "hapto-out/view",
                      {"screenshot_*.png", "screenshot_*.json", "take_*.haptorec", "summary.json"},
                      scene_inputs(scene, have_scene))
          .string();
  if (args.has("--record")) {
    // every hand's file (FILE and, with several devices, its siblings)
    for (std::size_t i = 0; i <= scene.def.more_hands.size(); ++i) {
      const std::string rec = engine::recording_hand_path(args.text("--record"), i);
      std::error_code ec;
      if (std::filesystem::is_regular_file(rec, ec) && !engine::is_recording_file(rec)) {
        throw UsageError("--record: '" + rec +
                         "' exists and is not a hapto recording (a recording replaces only an "
                         "earlier recording)");
      }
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

  // the engine on the wall clock, frames to the window; each take (the T key) is a new
  // engine from the scene's start, recorded (docs/view.md)
  engine::EngineDef def = engine::engine_def_for(scene);
  def.frame_rate_hz = 60.0;
  // every device of the scene (devices:): the first as --device or the scene says, the
  // others as their devices[i]
  std::vector<std::unique_ptr<device::HapticDevice>> devices;
  std::vector<device::HapticDevice*> device_ptrs;
  std::vector<std::string> device_names{device_name};
  devices.push_back(open_view_device(scene, spec, def.haptic));
  for (std::size_t i = 0; i < scene.def.more_hands.size(); ++i) {
    const engine::SceneHandDef& h = scene.def.more_hands[i];
    const device::DeviceSpec more = device::parse_device_spec(
        h.device, h.device_at.file, h.device_at.line, h.device_at.column, h.device_at.field);
    devices.push_back(open_view_device(scene, more, def.more_hands[i], i + 1));
    device_names.push_back(h.device);
  }
  for (const auto& d : devices) device_ptrs.push_back(d.get());
  auto* pointer = dynamic_cast<device::PointerDevice*>(devices.front().get());
  ViewTotals totals;
  totals.hands.resize(devices.size());
  const auto start_engine = [&](const std::string& record_path) {
    auto e = std::make_unique<engine::Engine>(scene, device_ptrs, def);
    if (!record_path.empty()) e->record(record_path, scene_file, device_names);
    e->set_frame_sink([&window](const engine::FrameInput& in) { window->frame(in); });
    e->set_trace_sink([&totals](const engine::HapticState& s) { totals.felt(s); });
    e->start();
    return e;
  };
  std::unique_ptr<engine::Engine> engine;
  try {
    engine = start_engine(args.has("--record") ? args.text("--record") : std::string());
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--record: ") + e.what());
  }

  ViewSignals signals;
  const double t0 = monotonic_seconds();
  view::LiveViewResult shown;
  for (int take = 1;; ++take) {
    const view::LiveViewResult part = window->run(*engine, pointer, [&] {
      return g_view_signal != 0 || (duration > 0.0 && monotonic_seconds() - t0 >= duration);
    });
    totals.shown(part);
    shown = part;
    if (part.end != "take key") break;
    if (engine->recording_now()) {
      engine->end_recording();  // the take ends; the run goes on
      continue;
    }
    // a take starts from the scene's start: the engine stops (the force fades out) and a
    // new one starts recording (the force fades in)
    engine->stop();
    totals.ran(*engine);
    char name[32];
    std::snprintf(name, sizeof name, "take_%03d.haptorec", take);
    const std::string path = (std::filesystem::path(out) / name).string();
    try {
      engine = start_engine(path);
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "hapto view: the take is not recorded: %s\n", e.what());
      engine = start_engine("");
    }
  }
  engine->stop();  // the force fades out, the recording is drained
  totals.ran(*engine);
  const double ran = monotonic_seconds() - t0;
  window.reset();  // the window closes with its context

  const std::string end = g_view_signal != 0 ? "signal" : shown.end;
  Json j;
  j.begin_object();
  j.value("scene", scene_file);
  j.value("device", device_name);
  j.value("mode", "realtime");
  j.value("duration_s", ran);
  j.value("ended_by", end);
  j.value("haptic_rate_hz", ran > 0.0 ? static_cast<double>(totals.ticks) / ran : 0.0);
  j.value("ticks", static_cast<long long>(totals.ticks));
  j.value("tick_us_p50", 1e6 * totals.compute->quantile(0.5));
  j.value("tick_us_p99", 1e6 * totals.compute->quantile(0.99));
  j.value("watchdog_events", static_cast<long long>(totals.watchdog_events));
  j.value("missed_deadlines", static_cast<long long>(totals.missed_deadlines));
  j.value("contact", totals.contact_states > 0);
  j.value("contact_fraction", totals.contact_fraction());
  j.value("max_force_n", totals.max_force_n);
  j.value("physics_steps", static_cast<long long>(totals.physics_steps));
  j.value("engines", totals.engines);
  j.value("frames_drawn", totals.frames_drawn);
  j.value("frame_rate_hz", ran > 0.0 ? static_cast<double>(totals.frames_drawn) / ran : 0.0);
  j.value("draw_ms_p50", shown.draw_ms_p50);
  j.value("renderer", shown.renderer);
  j.value("screenshots", shown.screenshots);
  if (!shown.last_screenshot.empty()) j.value("last_screenshot", shown.last_screenshot);
  if (!totals.recordings.empty()) j.value("recording", totals.recordings.front());
  j.begin_array("recordings");
  for (const std::string& r : totals.recordings) j.value(nullptr, r);
  j.end_array();
  if (!totals.recording_error.empty()) j.value("recording_error", totals.recording_error);
  // every device (the keys above are the first's)
  j.begin_array("devices");
  for (std::size_t i = 0; i < totals.hands.size(); ++i) {
    j.begin_object();
    j.value("name", device_names[i]);
    j.value("ticks", static_cast<long long>(totals.hands[i].ticks));
    j.value("max_force_n", totals.hands[i].max_force_n);
    j.end_object();
  }
  j.end_array();
  j.value("out_dir", out);
  j.end_object();
  const std::string summary_error = write_summary_json(out, j.str());
  if (args.has("--json")) {
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "hapto view: %s on %s, %.2f s (%s): %llu ticks, tick p99 %.1f us, %llu watchdog "
        "events; contact %s (%.0f %% of the time), max force %.2f N; %lld frames on %s; %zu "
        "recordings -> %s\n",
        scene_file.c_str(), device_name.c_str(), ran, end.c_str(),
        static_cast<unsigned long long>(totals.ticks), 1e6 * totals.compute->quantile(0.99),
        static_cast<unsigned long long>(totals.watchdog_events),
        totals.contact_states > 0 ? "yes" : "no", 100.0 * totals.contact_fraction(),
        totals.max_force_n, totals.frames_drawn, shown.renderer.c_str(), totals.recordings.size(),
        out.c_str());
  }
  if (!totals.recording_error.empty()) {
    std::fprintf(stderr, "hapto view: %s\n", totals.recording_error.c_str());
  }
  if (!summary_error.empty()) {
    std::fprintf(stderr, "hapto view: %s\n", summary_error.c_str());
    return 4;
  }
  return 0;
}

}  // namespace hapto::cli
