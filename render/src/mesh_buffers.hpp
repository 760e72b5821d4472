// mesh_buffers.hpp: one mesh's levels of detail in static GPU buffers (private).
//
// all levels share one interleaved vertex buffer (position, normal[, uv], floats) and one
// 32-bit index buffer; a level is a range of the index buffer. uploaded once.
#pragma once

#include <cstddef>
#include <vector>

#include "gl_api.hpp"
#include "hapto/render/render_model.hpp"

namespace hapto::render::detail {

class MeshBuffers {
 public:
  // levels must each have one normal per position; uvs on all levels or none. texture
  // may be empty (or null); it is used only with uvs.
  MeshBuffers(const GlApi& gl, const std::vector<Geometry>& levels, const Texture* texture);
  ~MeshBuffers();
  MeshBuffers(const MeshBuffers&) = delete;
  MeshBuffers& operator=(const MeshBuffers&) = delete;

  // binds the vertex array (and texture, on unit 0) and draws one level
  void draw(std::size_t level, GLenum mode = GL_TRIANGLES) const;
  std::size_t level_count() const { return levels_.size(); }
  std::size_t triangles(std::size_t level) const { return levels_[level].count / 3; }
  bool textured() const { return texture_ != 0; }
  // new positions and normals for level 0 (a deforming mesh), as many as it has vertices;
  // false (nothing changed) when the counts differ or the mesh has uvs
  bool update_level0(const std::vector<Eigen::Vector3f>& positions,
                     const std::vector<Eigen::Vector3f>& normals);

 private:
  struct Level {
    GLsizei count = 0;       // indices
    std::size_t offset = 0;  // bytes into the index buffer
  };
  const GlApi& gl_;
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, texture_ = 0;
  std::vector<Level> levels_;
  std::size_t level0_vertices_ = 0;
  bool with_uv_ = false;
  std::vector<float> scratch_;  // update_level0's interleaved vertices
};

}  // namespace hapto::render::detail
