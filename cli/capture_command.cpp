// capture_command.cpp: run a scene in virtual time and write its frames as PNG files.
#include "cli/capture_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/frame_capture.hpp"
#include "hapto/render/frame_writer.hpp"
#include "hapto/render/renderer.hpp"
#include "hapto/render/video.hpp"
#include "hapto/view/scene_run.hpp"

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
        "hapto capture SCENE: runs the scene headless on the simulated device with its\n"
        "scripted hand, in virtual time, and writes numbered PNG frames (an MP4 too when\n"
        "ffmpeg is on the PATH).");
    return 0;
  }
  if (args.positional().empty()) throw UsageError("capture: which scene? (hapto capture SCENE)");
  const long long frames = args.integer("--frames", 60, 1, 100000);
  int width = 640, height = 480;
  args.frame_size(width, height);

  // the scene and its run
  const engine::SceneModel scene = engine::load_scene(args.positional()[0]);
  const double fps = args.number("--fps", scene.def.run.frame_rate_hz, 1.0, 1000.0);
  view::SceneRun run(scene);
  const render::RenderModel model(view::render_model_for(scene));
  const int camera = args.has("--camera") ? camera_of(model, args.text("--camera")) : 0;
  const std::string out = prepare_out_dir(args, "hapto-out/capture", {"frame_*.png", "frames.mp4"},
                                          scene_inputs(scene, true))
                              .string();

  // EGL, the renderer, readback through PBOs, PNG encoding on its own thread
  render::EglContext context;
  render::RendererDef rd;
  rd.width = width;
  rd.height = height;
  render::Renderer renderer(context, model, rd);
  render::FrameCapture capture(context, width, height);
  render::FrameWriterDef wd;
  wd.folder = out;
  render::FrameWriter writer(wd);

  double render_s = 0.0;
  for (long long f = 0; f < frames; ++f) {
    run.advance(1.0 / fps);
    const auto t0 = std::chrono::steady_clock::now();
    renderer.render(run.snapshot(camera));
    if (auto img = capture.push(renderer.target())) writer.push(std::move(*img));
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (auto img = capture.pop()) writer.push(std::move(*img));
  render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writer.finish();
  if (writer.error()) throw std::runtime_error(*writer.error());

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
  const double measured_fps = render_s > 0.0 ? static_cast<double>(frames) / render_s : 0.0;
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.value("frames_written", writer.frames_written());
    j.value("fps", measured_fps);
    j.value("width", width);
    j.value("height", height);
    j.value("renderer", context.info().gl_renderer);
    j.value("out_dir", out);
    if (!mp4.empty()) j.value("mp4", mp4);
    j.value("contact_ticks_at_end", run.loop().state().in_contact);
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf("%d frames %dx%d to %s, %.1f fps render + readback on %s\n",
                writer.frames_written(), width, height, out.c_str(), measured_fps,
                context.info().gl_renderer.c_str());
  }
  return 0;
}

}  // namespace hapto::cli
