// window_output.cpp: blits onto framebuffer 0 and its readback.
#include "hapto/render/window_output.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "gl_api.hpp"

namespace hapto::render {

void present(const EglContext& context, const RenderTarget& target, int window_width,
             int window_height) {
  const detail::GlApi& gl = context.gl();
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, target.read_framebuffer());
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  gl.DrawBuffer(GL_BACK);
  const bool same = window_width == target.width() && window_height == target.height();
  gl.BlitFramebuffer(0, 0, target.width(), target.height(), 0, 0, window_width, window_height,
                     GL_COLOR_BUFFER_BIT, same ? GL_NEAREST : GL_LINEAR);
  detail::check_gl(gl, "present");
}

image::Image read_window(const EglContext& context, int width, int height) {
  const detail::GlApi& gl = context.gl();
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl.ReadBuffer(GL_BACK);
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  detail::check_gl(gl, "read_window");
  return image::rgb_from_rgba(width, height, rgba.data(), image::RowOrder::bottom_first);
}

WindowPatch::WindowPatch(const EglContext& context, int width, int height)
    : context_(context), width_(width), height_(height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("WindowPatch: need a positive size, got " + std::to_string(width) +
                                "x" + std::to_string(height));
  }
  const detail::GlApi& gl = context.gl();
  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl.GenFramebuffers(1, &fbo_);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl.FramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  if (gl.CheckFramebufferStatus(GL_READ_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("WindowPatch: the texture framebuffer is incomplete");
  }
  gl.BindTexture(GL_TEXTURE_2D, 0);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  detail::check_gl(gl, "WindowPatch");
}

WindowPatch::~WindowPatch() {
  if (!context_.is_current()) return;  // the context is gone with its objects
  const detail::GlApi& gl = context_.gl();
  gl.DeleteFramebuffers(1, &fbo_);
  gl.DeleteTextures(1, &texture_);
}

void WindowPatch::upload(const std::uint8_t* rgba) {
  const detail::GlApi& gl = context_.gl();
  // GL rows go bottom first: upload the top row last by flipping into a scratch copy
  std::vector<std::uint8_t> flipped(static_cast<std::size_t>(width_) * height_ * 4);
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y) {
    std::copy(rgba + row * static_cast<std::size_t>(height_ - 1 - y),
              rgba + row * static_cast<std::size_t>(height_ - y),
              flipped.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
  }
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE,
                   flipped.data());
  gl.BindTexture(GL_TEXTURE_2D, 0);
  detail::check_gl(gl, "WindowPatch::upload");
}

void WindowPatch::draw(int x, int y, int window_height) const {
  const detail::GlApi& gl = context_.gl();
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  gl.DrawBuffer(GL_BACK);
  const int y0 = window_height - y - height_;  // GL's origin is the bottom left
  gl.BlitFramebuffer(0, 0, width_, height_, x, y0, x + width_, y0 + height_, GL_COLOR_BUFFER_BIT,
                     GL_NEAREST);
  detail::check_gl(gl, "WindowPatch::draw");
}

}  // namespace hapto::render
