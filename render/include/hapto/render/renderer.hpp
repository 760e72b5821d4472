// renderer.hpp: draws a RenderModel with a RenderSnapshot into an off-screen target.
//
// per frame: clear; objects then fixtures (frustum-culled by bounding sphere, level of
// detail by projected size, Blinn-Phong); then the overlay: device cursor, proxy, the line
// between them, the force arrow and contact markers. meshes are uploaded once, at
// construction; a frame only sets uniforms and draws.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "hapto/render/egl_context.hpp"
#include "hapto/render/render_model.hpp"
#include "hapto/render/render_target.hpp"

namespace hapto::render {

struct OverlayDef {
  double cursor_radius = 0.004;  // [m]
  double proxy_radius = 0.004;   // [m]
  Color cursor_color{0.95f, 0.75f, 0.10f, 1.0f};
  Color proxy_color{0.15f, 0.45f, 1.00f, 1.0f};
  Color link_color{1.0f, 1.0f, 1.0f, 1.0f};  // the line from cursor to proxy (unlit)
  double force_scale = 0.01;                 // arrow length per force [m/N]
  double min_force = 1e-3;                   // [N]; weaker forces draw no arrow
  double arrow_radius = 0.0015;              // shaft [m]
  double arrow_head_radius = 0.0035;         // [m]
  double arrow_head_length = 0.01;           // [m], at most half the arrow
  Color force_color{0.90f, 0.15f, 0.15f, 1.0f};
  double contact_radius = 0.0025;  // [m]
  Color contact_color{0.10f, 0.85f, 0.30f, 1.0f};
  bool through_objects = false;  // overlay drawn over the scene, ignoring its depth
};

struct RendererDef {
  int width = 640, height = 480;  // pixels
  int samples = 0;                // multisampling, 0 = off
  bool frustum_culling = true;
  bool lod = true;         // use MeshDef::lods by projected size
  double lod_scale = 1.0;  // projected sizes are multiplied by this before choosing
  OverlayDef overlay{};
};

// what the last render() drew
struct FrameStats {
  int objects_drawn = 0, objects_culled = 0;  // objects and fixtures
  std::size_t triangles = 0;                  // scene triangles submitted (not the overlay)
  std::vector<int> object_levels{};           // per model object: level drawn, -1 if culled
};

namespace detail {
class MeshBuffers;
class ShadingProgram;
}  // namespace detail

class Renderer {
 public:
  // uploads every mesh of model (the renderer keeps no reference to model afterwards).
  // the context must be current; throws std::invalid_argument for a bad def.
  Renderer(const EglContext& context, const RenderModel& model, const RendererDef& def = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // draws one frame into target(); throws std::invalid_argument if the snapshot's pose
  // count or camera index does not fit the model
  void render(const RenderSnapshot& snapshot);

  const RenderTarget& target() const { return *target_; }
  const FrameStats& last_frame() const { return stats_; }
  const CameraDef& camera(int index) const;
  int width() const { return def_.width; }
  int height() const { return def_.height; }

 private:
  struct MeshInfo;
  struct PendingDraw;
  void draw_scene(const std::vector<ModelObject>& list, const std::vector<Eigen::Isometry3d>* poses,
                  bool record_levels);
  void draw_overlay(const RenderSnapshot& snapshot);
  void draw_tool(const ToolMarks& tool, const RenderSnapshot& snapshot);  // cursor, proxy, force
  void draw(const detail::MeshBuffers& mesh, std::size_t level, const Eigen::Affine3d& model,
            const Color& color, const MeshInfo& info, bool unlit, unsigned mode);

  const EglContext& context_;
  RendererDef def_;
  std::unique_ptr<RenderTarget> target_;
  std::unique_ptr<detail::ShadingProgram> program_;
  std::vector<std::unique_ptr<detail::MeshBuffers>> meshes_;
  std::vector<MeshInfo> mesh_info_;
  std::vector<ModelObject> objects_, fixtures_;
  std::vector<CameraDef> cameras_;
  std::vector<LightDef> lights_;
  Color background_, ambient_;
  std::unique_ptr<detail::MeshBuffers> sphere_, cylinder_, cone_, line_;  // overlay shapes

  // per frame
  FrameStats stats_;
  std::vector<PendingDraw> draws_;  // kept between frames to avoid reallocating
  Eigen::Matrix4d view_projection_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d frustum_[6];
  Eigen::Vector3d eye_ = Eigen::Vector3d::Zero();
  double pixels_per_radian_ = 1.0;  // height / (2 tan(fov_y / 2)): projected size scale
};

}  // namespace hapto::render
