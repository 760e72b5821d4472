// renderer.cpp: the frame: camera, culling, level of detail, shading, overlay.
#include "hapto/render/renderer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gl_api.hpp"
#include "hapto/render/primitives.hpp"
#include "mesh_buffers.hpp"
#include "shading.hpp"

namespace hapto::render {

// what a draw needs to know about a mesh beyond its buffers
struct Renderer::MeshInfo {
  Eigen::Vector3d bound_center = Eigen::Vector3d::Zero();
  double bound_radius = 0.0;
  std::vector<double> max_screen_pixels;
  bool closed = true;
  float specular = 0.25f, shininess = 32.0f;
};

// an object that passed culling, with its level and model matrix
struct Renderer::PendingDraw {
  std::size_t index = 0;  // into the object or fixture list
  std::size_t level = 0;
  double distance = 0.0;  // eye to bounding-sphere centre [m]
  Eigen::Affine3d model = Eigen::Affine3d::Identity();
};

namespace {

std::unique_ptr<detail::MeshBuffers> upload(const detail::GlApi& gl, const Geometry& g) {
  return std::make_unique<detail::MeshBuffers>(gl, std::vector<Geometry>{g}, nullptr);
}

// the six planes (a, b, c, d), normals inwards and unit, of a view-projection matrix
void frustum_planes(const Eigen::Matrix4d& m, Eigen::Vector4d planes[6]) {
  for (int axis = 0; axis < 3; ++axis) {
    planes[2 * axis] = (m.row(3) + m.row(axis)).transpose();
    planes[2 * axis + 1] = (m.row(3) - m.row(axis)).transpose();
  }
  for (int i = 0; i < 6; ++i) planes[i] /= planes[i].head<3>().norm();
}

// an affine map taking the unit z axis to the segment from a along d (length |d|), with
// the given radial scale
Eigen::Affine3d along(const Eigen::Vector3d& a, const Eigen::Vector3d& d, double radial) {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(a);
  m.rotate(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d));
  m.scale(Eigen::Vector3d(radial, radial, d.norm()));
  return m;
}

Eigen::Affine3d sphere_at(const Eigen::Vector3d& c, double radius) {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(c);
  m.scale(radius);
  return m;
}

}  // namespace

Renderer::Renderer(const EglContext& context, const RenderModel& model, const RendererDef& def)
    : context_(context),
      def_(def),
      objects_(model.objects()),
      fixtures_(model.fixtures()),
      cameras_(model.cameras()),
      lights_(model.lights()),
      background_(model.background()),
      ambient_(model.ambient()) {
  if (!context_.is_current()) {
    throw std::logic_error("Renderer: the EGL context is not current on this thread");
  }
  const OverlayDef& o = def.overlay;
  if (!(def.lod_scale > 0.0) || !(o.cursor_radius > 0.0) || !(o.proxy_radius > 0.0) ||
      !(o.force_scale >= 0.0) || !(o.arrow_radius > 0.0) || !(o.arrow_head_radius > 0.0) ||
      !(o.arrow_head_length > 0.0) || !(o.contact_radius > 0.0)) {
    throw std::invalid_argument("RendererDef: lod_scale and overlay sizes must be > 0");
  }
  const detail::GlApi& gl = context_.gl();
  target_ =
      std::make_unique<RenderTarget>(context_, RenderTargetDef{def.width, def.height, def.samples});
  program_ = std::make_unique<detail::ShadingProgram>(gl);

  // every mesh of the model, once, into static buffers
  for (const ModelMesh& m : model.meshes()) {
    meshes_.push_back(std::make_unique<detail::MeshBuffers>(gl, m.levels, &m.texture));
    mesh_info_.push_back(
        {m.bound_center, m.bound_radius, m.max_screen_pixels, m.closed, m.specular, m.shininess});
  }

  // unit shapes for the overlay; the link line runs from the origin to +z
  sphere_ = upload(gl, make_uv_sphere(1.0, 24, 12));
  cylinder_ = upload(gl, make_cylinder(1.0, 1.0, 16));
  cone_ = upload(gl, make_cone(1.0, 1.0, 16));
  Geometry line;
  line.positions = {Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ()};
  line.normals = {Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitZ()};
  line.indices = {0, 1};
  line_ = upload(gl, line);
  detail::check_gl(gl, "Renderer");
}

Renderer::~Renderer() = default;

const CameraDef& Renderer::camera(int index) const {
  if (index < 0 || index >= static_cast<int>(cameras_.size())) {
    throw std::invalid_argument("Renderer: camera " + std::to_string(index) + " outside the " +
                                std::to_string(cameras_.size()) + " cameras");
  }
  return cameras_[static_cast<std::size_t>(index)];
}

void Renderer::render(const RenderSnapshot& snapshot) {
  if (!snapshot.object_poses.empty() && snapshot.object_poses.size() != objects_.size()) {
    throw std::invalid_argument("RenderSnapshot: " + std::to_string(snapshot.object_poses.size()) +
                                " object poses for " + std::to_string(objects_.size()) +
                                " objects");
  }
  if (!context_.is_current()) {
    throw std::logic_error("Renderer::render: the EGL context is not current on this thread");
  }
  const detail::GlApi& gl = context_.gl();
  const detail::ShadingProgram::Uniforms& u = program_->uniforms();
  for (const ObjectVertices& v : snapshot.object_vertices) {
    if (v.object < 0 || v.object >= static_cast<int>(objects_.size())) {
      throw std::invalid_argument("RenderSnapshot: object_vertices names object " +
                                  std::to_string(v.object) + " of " +
                                  std::to_string(objects_.size()));
    }
    const auto mesh = static_cast<std::size_t>(objects_[static_cast<std::size_t>(v.object)].mesh);
    if (!meshes_[mesh]->update_level0(v.positions, v.normals)) {
      throw std::invalid_argument("RenderSnapshot: object_vertices for object " +
                                  std::to_string(v.object) + " do not match its mesh");
    }
  }

  // the camera: matrices, frustum planes, and the scale from angular to pixel size
  const CameraDef& cam = snapshot.view_camera ? *snapshot.view_camera : camera(snapshot.camera);
  view_projection_ = projection_matrix(cam, double(def_.width) / def_.height) * view_matrix(cam);
  frustum_planes(view_projection_, frustum_);
  eye_ = cam.eye;
  pixels_per_radian_ = def_.height / (2.0 * std::tan(0.5 * cam.fov_y_deg * M_PI / 180.0));

  // clear, and fixed state for the frame
  target_->bind_for_drawing();
  gl.ClearColor(background_.r, background_.g, background_.b, background_.a);
  gl.ClearDepth(1.0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.FrontFace(GL_CCW);
  gl.CullFace(GL_BACK);
  program_->use();

  // lights in world space: towards-light direction (w = 0) or position (w = 1)
  float positions[4 * kMaxLights] = {}, colours[3 * kMaxLights] = {};
  for (std::size_t i = 0; i < lights_.size(); ++i) {
    const LightDef& l = lights_[i];
    const bool point = l.kind == LightKind::point;
    const Eigen::Vector3d p = point ? l.position : Eigen::Vector3d(-l.direction.normalized());
    for (int k = 0; k < 3; ++k) positions[4 * i + static_cast<std::size_t>(k)] = float(p[k]);
    positions[4 * i + 3] = point ? 1.0f : 0.0f;
    const auto s = float(l.intensity);
    colours[3 * i] = l.color.r * s;
    colours[3 * i + 1] = l.color.g * s;
    colours[3 * i + 2] = l.color.b * s;
  }
  gl.Uniform1i(u.light_count, static_cast<GLint>(lights_.size()));
  gl.Uniform4fv(u.light_position, kMaxLights, positions);
  gl.Uniform3fv(u.light_color, kMaxLights, colours);
  const float eye[3] = {float(eye_.x()), float(eye_.y()), float(eye_.z())};
  const float ambient[3] = {ambient_.r, ambient_.g, ambient_.b};
  gl.Uniform3fv(u.eye, 1, eye);
  gl.Uniform3fv(u.ambient, 1, ambient);

  // the scene, then what the device shows on top of it
  stats_.objects_drawn = stats_.objects_culled = 0;
  stats_.triangles = 0;
  stats_.object_levels.assign(objects_.size(), -1);
  if (snapshot.wireframe) gl.PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
  draw_scene(objects_, snapshot.object_poses.empty() ? nullptr : &snapshot.object_poses, true);
  draw_scene(fixtures_, nullptr, false);
  if (snapshot.wireframe) gl.PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  draw_overlay(snapshot);

  gl.BindVertexArray(0);
  target_->resolve();
  detail::check_gl(gl, "Renderer::render");
}

void Renderer::draw_scene(const std::vector<ModelObject>& list,
                          const std::vector<Eigen::Isometry3d>* poses, bool record_levels) {
  // choose what to draw and at which level
  assert(poses == nullptr || poses->size() == list.size());
  draws_.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ModelObject& object = list[i];
    const MeshInfo& info = mesh_info_[static_cast<std::size_t>(object.mesh)];
    const Eigen::Isometry3d& pose = poses != nullptr ? (*poses)[i] : object.pose;

    // the bounding sphere in the world; skip it when it is outside any frustum plane
    const Eigen::Vector3d centre = pose * info.bound_center.cwiseProduct(object.scale);
    const double radius = info.bound_radius * object.scale.maxCoeff();
    bool outside = false;
    for (int p = 0; p < 6 && def_.frustum_culling; ++p) {
      outside = outside || frustum_[p].head<3>().dot(centre) + frustum_[p].w() < -radius;
    }
    if (outside) {
      ++stats_.objects_culled;
      continue;
    }

    // the coarsest level whose size limit is above the projected diameter in pixels
    std::size_t level = 0;
    const double distance = (centre - eye_).norm();
    if (def_.lod && distance > radius) {
      const double pixels = def_.lod_scale * 2.0 * radius / distance * pixels_per_radian_;
      for (std::size_t k = 1; k < info.max_screen_pixels.size(); ++k) {
        if (pixels < info.max_screen_pixels[k]) level = k;
      }
    }
    Eigen::Affine3d model = Eigen::Affine3d(pose);
    model.scale(object.scale);
    draws_.push_back({i, level, distance, model});
  }

  // objects front to back, so that depth tests reject hidden fragments early (walls and
  // primitives keep their order: a wall's centre says little about its distance)
  if (record_levels) {
    std::sort(draws_.begin(), draws_.end(),
              [](const PendingDraw& a, const PendingDraw& b) { return a.distance < b.distance; });
  }
  for (const PendingDraw& d : draws_) {
    const ModelObject& object = list[d.index];
    const auto mesh = static_cast<std::size_t>(object.mesh);
    draw(*meshes_[mesh], d.level, d.model, object.color, mesh_info_[mesh], false, GL_TRIANGLES);
    ++stats_.objects_drawn;
    stats_.triangles += meshes_[mesh]->triangles(d.level);
    if (record_levels) stats_.object_levels[d.index] = static_cast<int>(d.level);
  }
}

void Renderer::draw_tool(const ToolMarks& t, const RenderSnapshot& s) {
  const OverlayDef& o = def_.overlay;
  const MeshInfo solid;  // closed, default highlight
  // cursor and proxy as small spheres, a line between them
  if (s.show_cursor)
    draw(*sphere_, 0, sphere_at(t.tool_position, o.cursor_radius), o.cursor_color, solid, false,
         GL_TRIANGLES);
  if (s.show_proxy)
    draw(*sphere_, 0, sphere_at(t.proxy_position, o.proxy_radius), o.proxy_color, solid, false,
         GL_TRIANGLES);
  const Eigen::Vector3d link = t.proxy_position - t.tool_position;
  if (s.show_cursor && s.show_proxy && link.norm() > 1e-9) {
    draw(*line_, 0, along(t.tool_position, link, 1.0), o.link_color, solid, true, GL_LINES);
  }
  // the force as an arrow from the tool: a shaft and a cone head
  const double length = t.force.norm() * o.force_scale;
  if (s.show_force && t.force.norm() >= o.min_force && length > 0.0) {
    const Eigen::Vector3d dir = t.force.normalized();
    const double head = std::min(o.arrow_head_length, 0.5 * length);
    const Eigen::Vector3d shaft_end = t.tool_position + dir * (length - head);
    draw(*cylinder_, 0, along(t.tool_position, dir * (length - head), o.arrow_radius),
         o.force_color, solid, false, GL_TRIANGLES);
    draw(*cone_, 0, along(shaft_end, dir * head, o.arrow_head_radius), o.force_color, solid, false,
         GL_TRIANGLES);
  }
}

void Renderer::draw_overlay(const RenderSnapshot& s) {
  const OverlayDef& o = def_.overlay;
  const MeshInfo solid;  // closed, default highlight
  if (o.through_objects) context_.gl().Clear(GL_DEPTH_BUFFER_BIT);

  // each hand's tool: the first's, then the others'
  draw_tool({s.tool_position, s.proxy_position, s.force}, s);
  for (const ToolMarks& t : s.more_tools) draw_tool(t, s);

  // contact points
  if (s.show_contacts) {
    for (const Eigen::Vector3d& c : s.contacts) {
      draw(*sphere_, 0, sphere_at(c, o.contact_radius), o.contact_color, solid, false,
           GL_TRIANGLES);
    }
  }
}

void Renderer::draw(const detail::MeshBuffers& mesh, std::size_t level,
                    const Eigen::Affine3d& model, const Color& color, const MeshInfo& info,
                    bool unlit, unsigned mode) {
  const detail::GlApi& gl = context_.gl();
  const detail::ShadingProgram::Uniforms& u = program_->uniforms();

  // matrices in double, handed over in float
  const Eigen::Matrix4f mvp = (view_projection_ * model.matrix()).cast<float>();
  const Eigen::Matrix4f world = model.matrix().cast<float>();
  const Eigen::Matrix3f normal = model.linear().inverse().transpose().cast<float>();
  gl.UniformMatrix4fv(u.mvp, 1, GL_FALSE, mvp.data());
  gl.UniformMatrix4fv(u.model, 1, GL_FALSE, world.data());
  gl.UniformMatrix3fv(u.normal_matrix, 1, GL_FALSE, normal.data());

  // material
  const float rgba[4] = {color.r, color.g, color.b, color.a};
  gl.Uniform4fv(u.color, 1, rgba);
  gl.Uniform1i(u.textured, mesh.textured() ? 1 : 0);
  gl.Uniform1i(u.unlit, unlit ? 1 : 0);
  gl.Uniform1f(u.specular, info.specular);
  gl.Uniform1f(u.shininess, info.shininess);

  // closed meshes show no back faces
  if (info.closed)
    gl.Enable(GL_CULL_FACE);
  else
    gl.Disable(GL_CULL_FACE);
  mesh.draw(level, mode);
}

}  // namespace hapto::render
