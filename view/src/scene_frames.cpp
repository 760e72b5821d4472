// scene_frames.cpp: snapshots of the engine's state, rendered off-screen.
#include "hapto/view/scene_frames.hpp"

#include <filesystem>

#include "hapto/render/egl_context.hpp"
#include "hapto/render/frame_capture.hpp"
#include "hapto/render/frame_writer.hpp"
#include "hapto/render/renderer.hpp"
#include "hapto/view/scene_run.hpp"

namespace hapto::view {

struct SceneFrames::Gl {
  render::EglContext context;
  render::Renderer renderer;
  render::FrameCapture capture;
  render::FrameWriter writer;
  Gl(const render::RenderModel& model, const SceneFramesDef& def, const render::RendererDef& rd,
     const render::FrameWriterDef& wd)
      : context(),
        renderer(context, model, rd),
        capture(context, def.width, def.height),
        writer(wd) {}
};

SceneFrames::SceneFrames(const engine::SceneModel& scene, SceneFramesDef def)
    : scene_(scene), def_(std::move(def)) {
  if (def_.enabled) {
    model_ = std::make_unique<render::RenderModel>(render_model_for(scene_, &scene_object_of_));
  }
}

SceneFrames::~SceneFrames() = default;

void SceneFrames::frame(const engine::FrameInput& in) {
  if (error_ || finished_ || !model_) return;
  try {
    // GL on this thread, on the first frame
    if (!gl_) {
      std::filesystem::create_directories(def_.folder);
      render::RendererDef rd;
      rd.width = def_.width;
      rd.height = def_.height;
      render::FrameWriterDef wd;
      wd.folder = def_.folder;
      gl_ = std::make_unique<Gl>(*model_, def_, rd, wd);
      renderer_ = gl_->context.info().gl_renderer;
    }
    // the snapshot: bodies where the physics thread last put them
    render::RenderSnapshot s;
    s.tool_position = in.haptic.tool_W;
    s.proxy_position = in.haptic.proxy_W;
    s.force = in.haptic.force_W;
    if (in.haptic.in_contact) s.contacts.push_back(in.haptic.proxy_W);
    s.camera = def_.camera;
    if (in.poses && in.physics) {
      s.object_poses.reserve(scene_object_of_.size());
      for (int o : scene_object_of_) {
        Eigen::Isometry3d X = scene_.def.objects[static_cast<std::size_t>(o)].X_WO;
        const auto& bodies = in.physics->bodies();
        for (std::size_t b = 0; b < bodies.size() && b < static_cast<std::size_t>(in.poses->count);
             ++b) {
          if (bodies[b].scene_object == o) X = in.poses->body[b].X_WB * bodies[b].X_BO;
        }
        s.object_poses.push_back(X);
      }
    }
    gl_->renderer.render(s);
    if (auto img = gl_->capture.push(gl_->renderer.target())) gl_->writer.push(std::move(*img));
  } catch (const std::exception& e) {
    error_ = std::string("frames stopped: ") + e.what();
    gl_.reset();
  }
}

void SceneFrames::finish() {
  if (finished_) return;
  finished_ = true;
  if (!gl_) return;
  try {
    while (auto img = gl_->capture.pop()) gl_->writer.push(std::move(*img));
    gl_->writer.finish();
    written_ = gl_->writer.frames_written();
    if (auto e = gl_->writer.error()) error_ = *e;
  } catch (const std::exception& e) {
    error_ = std::string("frames: ") + e.what();
  }
  gl_.reset();
}

int SceneFrames::frames_written() const { return gl_ ? gl_->writer.frames_written() : written_; }

std::string SceneFrames::renderer_name() const { return renderer_; }

}  // namespace hapto::view
