// mesh_buffers.cpp: interleaving vertices, uploading buffers and textures.
#include "mesh_buffers.hpp"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hapto::render::detail {
namespace {

GLuint upload_texture(const GlApi& gl, const Texture& t) {
  // rows go bottom first so that v = 0 is the image's bottom row
  const std::size_t row = static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.channels);
  std::vector<std::uint8_t> flipped(t.pixels.size());
  for (int y = 0; y < t.height; ++y) {
    const auto src = static_cast<std::size_t>(t.height - 1 - y) * row;
    std::copy_n(t.pixels.begin() + static_cast<std::ptrdiff_t>(src), row,
                flipped.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row));
  }
  GLuint tex = 0;
  gl.GenTextures(1, &tex);
  gl.BindTexture(GL_TEXTURE_2D, tex);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const GLenum format = t.channels == 4 ? GL_RGBA : GL_RGB;
  gl.TexImage2D(GL_TEXTURE_2D, 0, t.channels == 4 ? GL_RGBA8 : GL_RGB8, t.width, t.height, 0,
                format, GL_UNSIGNED_BYTE, flipped.data());
  gl.GenerateMipmap(GL_TEXTURE_2D);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return tex;
}

// a texture beyond this GL's GL_MAX_TEXTURE_SIZE fails with GL_INVALID_VALUE: refused before
// anything is created
void check_texture_size(const GlApi& gl, const Texture& t) {
  GLint max_size = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (t.width > max_size || t.height > max_size) {
    throw std::runtime_error("a texture of " + std::to_string(t.width) + " x " +
                             std::to_string(t.height) + " pixels: this GL draws at most " +
                             std::to_string(max_size) + " a side");
  }
}

const void* byte_offset(std::size_t bytes) { return reinterpret_cast<const void*>(bytes); }

}  // namespace

MeshBuffers::MeshBuffers(const GlApi& gl, const std::vector<Geometry>& levels,
                         const Texture* texture)
    : gl_(gl) {
  if (texture != nullptr && !texture->empty()) check_texture_size(gl, *texture);
  // interleave every level into one vertex array, offsetting each level's indices
  const bool with_uv = !levels.empty() && !levels[0].uvs.empty();
  with_uv_ = with_uv;
  const std::size_t floats = with_uv ? 8 : 6;
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
  for (const Geometry& g : levels) {
    const auto base = static_cast<std::uint32_t>(vertices.size() / floats);
    for (std::size_t i = 0; i < g.positions.size(); ++i) {
      vertices.insert(vertices.end(), {g.positions[i].x(), g.positions[i].y(), g.positions[i].z(),
                                       g.normals[i].x(), g.normals[i].y(), g.normals[i].z()});
      if (with_uv) vertices.insert(vertices.end(), {g.uvs[i].x(), g.uvs[i].y()});
    }
    if (levels_.empty()) level0_vertices_ = g.positions.size();
    levels_.push_back(
        {static_cast<GLsizei>(g.indices.size()), indices.size() * sizeof(std::uint32_t)});
    for (std::uint32_t i : g.indices) indices.push_back(base + i);
  }

  // static buffers, described once in the vertex array
  gl_.GenVertexArrays(1, &vao_);
  gl_.BindVertexArray(vao_);
  gl_.GenBuffers(1, &vbo_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                 vertices.data(), GL_STATIC_DRAW);
  gl_.GenBuffers(1, &ibo_);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
                 GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(floats * sizeof(float));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, byte_offset(0));
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, byte_offset(3 * sizeof(float)));
  if (with_uv) {
    gl_.EnableVertexAttribArray(2);
    gl_.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, byte_offset(6 * sizeof(float)));
  }
  gl_.BindVertexArray(0);

  if (with_uv && texture != nullptr && !texture->empty()) texture_ = upload_texture(gl_, *texture);
  check_gl(gl_, "uploading a mesh");
}

bool MeshBuffers::update_level0(const std::vector<Eigen::Vector3f>& positions,
                                const std::vector<Eigen::Vector3f>& normals) {
  if (with_uv_ || positions.size() != level0_vertices_ || normals.size() != level0_vertices_) {
    return false;
  }
  scratch_.clear();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    scratch_.insert(scratch_.end(), {positions[i].x(), positions[i].y(), positions[i].z(),
                                     normals[i].x(), normals[i].y(), normals[i].z()});
  }
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(scratch_.size() * sizeof(float)),
                    scratch_.data());
  return true;
}

MeshBuffers::~MeshBuffers() {
  if (texture_ != 0) gl_.DeleteTextures(1, &texture_);
  gl_.DeleteBuffers(1, &ibo_);
  gl_.DeleteBuffers(1, &vbo_);
  gl_.DeleteVertexArrays(1, &vao_);
}

void MeshBuffers::draw(std::size_t level, GLenum mode) const {
  assert(level < levels_.size());
  gl_.BindVertexArray(vao_);
  if (texture_ != 0) {
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, texture_);
  }
  gl_.DrawElements(mode, levels_[level].count, GL_UNSIGNED_INT, byte_offset(levels_[level].offset));
}

}  // namespace hapto::render::detail
