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
  bool finished_ = false;
};

}  // namespace hapto::view
