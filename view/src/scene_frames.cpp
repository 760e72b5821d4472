// scene_frames.cpp: snapshots of the engine's state, rendered off-screen.
#include "hapto/view/scene_frames.hpp"

#include <chrono>
#include <filesystem>

#include "hapto/render/egl_context.hpp"
#include "hapto/render/frame_capture.hpp"
#include "hapto/render/frame_writer.hpp"
#include "hapto/render/renderer.hpp"
#include "hapto/view/scene_render.hpp"

namespace hapto::view {

render::RenderSnapshot snapshot_of(const engine::FrameInput& in, const engine::SceneModel& scene,
                                   const std::vector<int>& scene_object_of, int camera) {
  render::RenderSnapshot s;
  s.tool_position = in.haptic.tool_W;
  s.proxy_position = in.haptic.proxy_W;
  s.force = in.haptic.force_W;
  if (in.haptic.in_contact) s.contacts.push_back(in.haptic.proxy_W);
  for (std::size_t i = 1; in.hands && i < in.hands->size(); ++i) {  // the other hands
    const engine::HapticState& h = (*in.hands)[i];
    s.more_tools.push_back({h.tool_W, h.proxy_W, h.force_W});
    if (h.in_contact) s.contacts.push_back(h.proxy_W);
  }
  s.camera = camera;
  if (in.poses && in.physics) {
    // bodies where the physics thread last put them
    s.object_poses.reserve(scene_object_of.size());
    const auto& bodies = in.physics->bodies();
    for (int o : scene_object_of) {
      Eigen::Isometry3d X = scene.def.objects[static_cast<std::size_t>(o)].X_WO;
      for (std::size_t b = 0; b < bodies.size() && b < static_cast<std::size_t>(in.poses->count);
           ++b) {
        if (bodies[b].scene_object == o) X = in.poses->body[b].X_WB * bodies[b].X_BO;
      }
      s.object_poses.push_back(X);
    }
  }
  if (in.soft) {
    // each soft body's surface on its nodes now, back in its object's frame
    for (std::size_t r = 0; r < scene_object_of.size(); ++r) {
      for (std::size_t b = 0; b < in.soft->size(); ++b) {
        const engine::SoftObjectModel& m = in.soft->model(b);
        if (m.scene_object != scene_object_of[r]) continue;
        engine::TriangleMesh moved = m.surface;
        const Eigen::Isometry3d X_OW = m.X_WO.inverse();
        const std::vector<Eigen::Vector3d> p = in.soft->surface_W(b);
        for (std::size_t v = 0; v < p.size(); ++v) moved.vertices[v] = (X_OW * p[v]).cast<float>();
        engine::compute_vertex_normals(moved);
        s.object_vertices.push_back(
            {static_cast<int>(r), std::move(moved.vertices), std::move(moved.vertex_normals)});
      }
    }
  }
  return s;
}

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
    const auto t0 = std::chrono::steady_clock::now();
    gl_->renderer.render(snapshot_of(in, scene_, scene_object_of_, def_.camera));
    if (auto img = gl_->capture.push(gl_->renderer.target())) gl_->writer.push(std::move(*img));
    render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
    const auto t0 = std::chrono::steady_clock::now();
    while (auto img = gl_->capture.pop()) gl_->writer.push(std::move(*img));
    render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
