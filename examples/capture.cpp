// capture.cpp: headless capture of a scene: the engine in virtual time hands its state
// to an off-screen renderer at the scene's frame rate; frames are written as PNG.
//
//   capture [SCENE] [FOLDER] [FRAMES]   (default: HAPTO_SCENE_DIR/default.yaml, frames/, 30)
//
// Works with no display and no GPU (EGL surfaceless on Mesa's llvmpipe); where no EGL
// display can be had it says why and the run still completes, without frames.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/view/scene_frames.hpp"

int main(int argc, char** argv) {
  using namespace hapto;
  const std::string path = argc > 1 ? argv[1] : HAPTO_SCENE_DIR "/default.yaml";
  const std::string folder = argc > 2 ? argv[2] : "frames";
  const int frames = argc > 3 ? std::atoi(argv[3]) : 30;
  try {
    const engine::SceneModel scene = engine::load_scene(path);
    // the simulated device with the scene's scripted hand, on virtual time
    const auto dev = engine::open_scene_sim_device(scene, device::default_device_model());
    engine::Engine eng(scene, *dev, engine::engine_def_for(scene));

    // the frame sink: render, read back (PBOs), encode PNGs on a writer thread
    view::SceneFramesDef fd;
    fd.folder = folder;
    fd.width = 320;
    fd.height = 240;
    view::SceneFrames sink(scene, fd);
    eng.set_frame_sink([&sink](const engine::FrameInput& in) { sink.frame(in); });
    eng.run_for((frames - 0.5) / scene.def.run.frame_rate_hz);  // frames at 0, 1/f, ...
    sink.finish();
    if (sink.error()) {
      std::fprintf(stderr, "capture: %s\n", sink.error()->c_str());
      return 1;
    }
    std::printf("%d frames of %s to %s/ on %s\n", sink.frames_written(), path.c_str(),
                folder.c_str(), sink.renderer_name().c_str());
    return sink.frames_written() == frames ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "capture: %s\n", e.what());
    return 2;
  }
}
