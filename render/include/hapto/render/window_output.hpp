// window_output.hpp: putting frames on a window's own framebuffer (framebuffer 0 of the
// current context: what a window toolkit shows after its buffer swap), and reading it back.
//
// The renderer draws into its off-screen target as always; present() copies that onto the
// window (one blit, no readback), WindowPatch copies a small RGBA image on top (a HUD), and
// read_window() reads the window's back buffer, which is what the next swap shows. The
// render library still knows no window system: the toolkit makes the context and swaps.
#pragma once

#include <cstdint>

#include "hapto/core/image.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/render_target.hpp"

namespace hapto::render {

// copy target's last frame onto framebuffer 0 (window_width x window_height pixels),
// scaled if the sizes differ
void present(const EglContext& context, const RenderTarget& target, int window_width,
             int window_height);

// framebuffer 0's back buffer, top row first
image::Image read_window(const EglContext& context, int width, int height);

// an RGBA image (rows top first) blitted opaque onto framebuffer 0
class WindowPatch {
 public:
  WindowPatch(const EglContext& context, int width, int height);  // throws std::invalid_argument
  ~WindowPatch();
  WindowPatch(const WindowPatch&) = delete;
  WindowPatch& operator=(const WindowPatch&) = delete;

  // width * height * 4 bytes, rows top first
  void upload(const std::uint8_t* rgba);
  // at (x, y) pixels from the window's top left
  void draw(int x, int y, int window_height) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  const EglContext& context_;
  int width_, height_;
  unsigned texture_ = 0, fbo_ = 0;
};

}  // namespace hapto::render
