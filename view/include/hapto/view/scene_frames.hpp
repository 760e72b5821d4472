// scene_frames.hpp: the engine's frame sink: render a snapshot, read it back, write PNGs.
//
// Everything GL is created on the first frame, on the thread that calls it (the
// physics/graphics thread in real time), and released there by finish(). When no EGL
// display can be had the error is kept and frames stop; the engine, and the hand, go on.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hapto/engine/runtime/engine.hpp"
#include "hapto/render/render_model.hpp"

namespace hapto::view {

// the render snapshot of what the engine hands the frame sink: the tool, the proxy, the
// force and contact, and every moving body where the physics thread last put it
// (scene_object_of: the scene object of each render object, from render_model_for)
render::RenderSnapshot snapshot_of(const engine::FrameInput& in, const engine::SceneModel& scene,
                                   const std::vector<int>& scene_object_of, int camera);

struct SceneFramesDef {
  std::string folder;  // created on the first frame
  int width = 640, height = 480;
  int camera = 0;
  bool enabled = true;  // false (--no-frames): nothing is loaded for display, no texture read
};

class SceneFrames {
 public:
  SceneFrames(const engine::SceneModel& scene, SceneFramesDef def);
  ~SceneFrames();
  // the frame sink (render thread)
  void frame(const engine::FrameInput& in);
  // flush the readback and the writer, release GL (render thread; idempotent)
  void finish();
  int frames_written() const;
  // the render model (enabled only), e.g. to find a camera by name
  const render::RenderModel* model() const { return model_.get(); }
  // render from this camera of the model from the next frame on
  void set_camera(int camera) { def_.camera = camera; }
  // write into this folder (before the first frame)
  void set_folder(std::string folder) { def_.folder = std::move(folder); }
  // wall time spent rendering and reading frames back (render thread) [s]
  double render_seconds() const { return render_s_; }
  const std::optional<std::string>& error() const { return error_; }
  std::string renderer_name() const;

 private:
  struct Gl;
  const engine::SceneModel& scene_;
  SceneFramesDef def_;
  std::unique_ptr<render::RenderModel> model_;
  std::vector<int> scene_object_of_;  // per render object
  std::unique_ptr<Gl> gl_;
  std::optional<std::string> error_;
  std::string renderer_;
  int written_ = 0;
  double render_s_ = 0.0;
  bool finished_ = false;
};

}  // namespace hapto::view
