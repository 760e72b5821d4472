// frame_capture.hpp: reading rendered frames back into images.
//
// FrameCapture reads asynchronously through a ring of 2-3 pixel buffer objects: push()
// starts copying the frame just drawn into a free buffer and returns the oldest frame whose
// copy was started earlier, so a frame's readback overlaps drawing the next one. frames
// come out in order, buffers - 1 pushes late; pop() drains the rest.
#pragma once

#include <memory>
#include <optional>

#include "hapto/core/image.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/render_target.hpp"

namespace hapto::render {

struct CaptureDef {
  int buffers = 2;  // pixel buffer objects in the ring, 2 or 3
};

class FrameCapture {
 public:
  FrameCapture(const EglContext& context, int width, int height, const CaptureDef& def = {});
  ~FrameCapture();
  FrameCapture(const FrameCapture&) = delete;
  FrameCapture& operator=(const FrameCapture&) = delete;

  // starts reading target's last frame; the oldest pending frame once the ring is full.
  // throws std::invalid_argument if target's size differs from the capture's.
  std::optional<image::Image> push(const RenderTarget& target);
  // the oldest pending frame (waits for its copy), or nullopt when none is pending
  std::optional<image::Image> pop();
  int pending() const;

 private:
  struct Ring;
  std::unique_ptr<Ring> ring_;
};

// a synchronous glReadPixels of target's last frame (no pixel buffer object)
image::Image read_frame(const EglContext& context, const RenderTarget& target);

}  // namespace hapto::render
