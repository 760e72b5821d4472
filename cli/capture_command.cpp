// capture_command.cpp: run a scene in virtual time and write its frames as PNG files.
#include "cli/capture_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "cli/run_command.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/render/video.hpp"
#include "hapto/view/scene_frames.hpp"

namespace hapto::cli {

namespace {

// the index of the scene's camera NAME; UsageError naming --camera and the cameras there are
int camera_of(const render::RenderModel& model, const std::string& name) {
  std::string names;
  for (std::size_t i = 0; i < model.cameras().size(); ++i) {
    if (model.cameras()[i].name == name) return static_cast<int>(i);
    names += (i > 0 ? ", '" : "'") + model.cameras()[i].name + "'";
  }
  throw UsageError("--camera: the scene has no camera '" + name + "' (it has " + names + ")");
}

// where the dynamic bodies started, to tell how far they went
struct BodyTravel {
  std::vector<Eigen::Vector3d> start;
  double max_travel_m(const engine::Engine& engine) const {
    double most = 0.0;
    const engine::PhysicsWorld* physics = engine.physics();
    for (std::size_t b = 0; physics && b < start.size(); ++b) {
      const Eigen::Vector3d p = physics->pose(static_cast<int>(b)).X_WB.translation();
      most = std::max(most, (p - start[b]).norm());
    }
    return most;
  }
};

BodyTravel watch_bodies(const engine::Engine& engine) {
  BodyTravel t;
  if (const engine::PhysicsWorld* physics = engine.physics()) {
    for (std::size_t b = 0; b < physics->bodies().size(); ++b) {
      t.start.push_back(physics->pose(static_cast<int>(b)).X_WB.translation());
    }
  }
  return t;
}

}  // namespace

int run_capture_command(const std::vector<std::string>& argv) {
  Args args("capture", argv,
            {{"--frames", "N", "frames to write (default 60)"},
             {"--fps", "F", "frames per second of scene time (default: the scene's)"},
             {"--size", "WxH", "image size (default 640x480)"},
             {"--out", "DIR", "output folder (default hapto-out/capture)"},
             {"--camera", "NAME", "one of the scene's cameras (default: the first)"},
             kForceFlag,
             {"--json", "", "print one JSON object on stdout"}},
            1);
  if (args.help()) {
    std::cout << args.usage(
        "hapto capture SCENE: runs the scene headless on the dual-rate engine as `hapto run`\n"
        "does (the simulated device with its scripted hand, Bullet physics, virtual time)\n"
        "and writes numbered PNG frames (an MP4 too when ffmpeg is on the PATH). A scene of\n"
        "several devices (devices:) runs every one, each drawn as its own tool.");
    return 0;
  }
  if (args.positional().empty()) throw UsageError("capture: which scene? (hapto capture SCENE)");
  const long long frames = args.integer("--frames", 60, 1, 100000);
  int width = 640, height = 480;
  args.frame_size(width, height);

  // the scene on the engine in virtual time, physics on, as `hapto run` runs it
  const engine::SceneModel scene = engine::load_scene(args.positional()[0]);
  const double fps = args.number("--fps", scene.def.run.frame_rate_hz, 1.0, 1000.0);
  engine::EngineDef def = engine::engine_def_for(scene);
  def.frame_rate_hz = fps;
  // every device of the scene (devices:), each held by its own scripted hand
  std::vector<std::unique_ptr<device::KinematicDevice>> devices;
  std::vector<device::HapticDevice*> device_ptrs;
  std::vector<std::string> device_names;
  for (std::size_t i = 0; i <= scene.def.more_hands.size(); ++i) {
    const std::string& name = i == 0 ? scene.def.device : scene.def.more_hands[i - 1].device;
    const engine::SourceLocation& at =
        i == 0 ? scene.def.device_at : scene.def.more_hands[i - 1].device_at;
    std::optional<device::DeviceModel> device_model = engine::simulated_device_model(name);
    if (!device_model) {
      throw InputError(at.file, at.line, at.column, at.field,
                       "a headless run needs the simulated device, not '" + name + "'");
    }
    devices.push_back(std::make_unique<device::KinematicDevice>(
        engine::open_scene_sim_device(scene, std::move(*device_model), true, i),
        engine::kinematic_def_of(i == 0 ? def.haptic : def.more_hands[i - 1])));
    device_ptrs.push_back(devices.back().get());
    device_names.push_back(name);
  }
  engine::Engine engine(scene, device_ptrs, def);

  // the frame sink: render, read back (PBOs), encode PNGs on a writer thread
  view::SceneFramesDef fd;
  fd.width = width;
  fd.height = height;
  view::SceneFrames sink(scene, fd);
  if (args.has("--camera")) sink.set_camera(camera_of(*sink.model(), args.text("--camera")));
  const std::string out = prepare_out_dir(args, "hapto-out/capture", {"frame_*.png", "frames.mp4"},
                                          scene_inputs(scene, true))
                              .string();
  sink.set_folder(out);
  engine.set_frame_sink([&sink](const engine::FrameInput& in) { sink.frame(in); });
  const BodyTravel travel = watch_bodies(engine);
  engine.run_for((static_cast<double>(frames) - 0.5) / fps);  // frames at 0, 1/fps, ...
  sink.finish();
  if (sink.error()) throw std::runtime_error(*sink.error());

  // an MP4 when ffmpeg is there (optional)
  std::string mp4;
  if (render::ffmpeg_available()) {
    render::Mp4Def md;
    md.folder = out;
    md.fps = fps;
    md.output = (std::filesystem::path(out) / "frames.mp4").string();
    try {
      render::encode_mp4(md);
      mp4 = md.output;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "capture: no MP4: %s\n", e.what());
    }
  }
  const double measured_fps =
      sink.render_seconds() > 0.0 ? static_cast<double>(frames) / sink.render_seconds() : 0.0;
  const double body_travel_m = travel.max_travel_m(engine);
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.value("frames_written", sink.frames_written());
    j.value("fps", measured_fps);
    j.value("width", width);
    j.value("height", height);
    j.value("renderer", sink.renderer_name());
    j.value("out_dir", out);
    if (!mp4.empty()) j.value("mp4", mp4);
    j.value("contact_ticks_at_end", engine.haptic().state().in_contact);
    j.value("physics_steps", static_cast<long long>(engine.counters().physics_steps));
    j.value("dynamic_bodies",
            static_cast<long long>(engine.physics() ? engine.physics()->bodies().size() : 0));
    j.value("max_body_travel_m", body_travel_m);
    // every device, each drawn as a tool in the frames (the first's keys are above)
    write_devices_json(j, engine, device_names);
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "%d frames %dx%d to %s, %.1f fps render + readback on %s; %zu device%s, %llu physics "
        "steps, bodies moved up to %.3f m\n",
        sink.frames_written(), width, height, out.c_str(), measured_fps,
        sink.renderer_name().c_str(), engine.hand_count(), engine.hand_count() > 1 ? "s" : "",
        static_cast<unsigned long long>(engine.counters().physics_steps), body_travel_m);
  }
  return 0;
}

}  // namespace hapto::cli
